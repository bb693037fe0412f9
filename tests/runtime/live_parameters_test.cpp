// Live parameters: what a registry write does once the run has started, by the
// parameter's ParameterUpdate (refused, read in place, or followed by the module's hook).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/input_error.hpp"

#include <memory>
#include <string>
#include <vector>

#include "canyon/core/error.hpp"
#include "canyon/runtime/module.hpp"
#include "canyon/runtime/scheduler.hpp"

namespace canyon::runtime {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

using canyon::test::input_error_message;

/// y = gain * u + 2 * kp (+ nothing from `limit`, read only at initialise into limit_used).
class Tunable final : public Module {
 public:
  explicit Tunable(std::string name)
      : Module(std::move(name)),
        u_(declare_input<double>("u", "1", "input", 1.0)),
        y_(declare_output<double>("y", "1", "gain * u + 2 kp")) {
    declare_parameter({"limit", "1", "read at initialise", 0.0, 100.0}, &limit_);
    declare_parameter({"gain", "1", "read in place every step", 0.0, 100.0, ParameterUpdate::kLive}, &gain_);
    declare_parameter({"gains.roll.kp", "1", "derived into offset_", 0.0, 100.0, ParameterUpdate::kReconfigure},
                      &kp_);
  }
  std::string_view type_name() const override { return "tunable"; }
  void initialize(const InitContext&) override {
    limit_used = limit_;
    offset_ = 2.0 * kp_;
  }
  void step(const StepContext&) override { y_.value() = gain_ * u_.get() + offset_; }

  std::vector<std::string> hook_calls;
  double limit_used = 0.0;
  double offset() const { return offset_; }

 protected:
  void on_parameter_written(std::string_view name) override {
    if (kp_ == 13.0) throw InputError("module '" + this->name() + "': kp 13 is refused");
    hook_calls.emplace_back(name);
    offset_ = 2.0 * kp_;
  }

 private:
  Input<double>& u_;
  Output<double>& y_;
  double limit_ = 5.0, gain_ = 1.0, kp_ = 1.0;
  double offset_ = 0.0;
};

struct Fixture {
  Scheduler s{1000};
  Tunable* m = nullptr;
  Tunable* downstream = nullptr;
  Fixture() {
    s.add_rate_group("g", 1000);
    m = static_cast<Tunable*>(&s.add_module(std::make_unique<Tunable>("uav1.ctl"), "g"));
    downstream = static_cast<Tunable*>(&s.add_module(std::make_unique<Tunable>("down"), "g"));
    s.connect("uav1.ctl.y", "down.u");
    s.register_variables();
  }
  double y() const { return s.registry().find("uav1.ctl.y")->read(); }
};

TEST(LiveParameters, InitOnlyParameterIsWritableBeforeTheRunAndRefusedAfterWithItsName) {
  Fixture f;
  f.s.registry().write("uav1.ctl.limit", 7.0);  // --set / set: happen here
  f.s.initialize(1, 1);
  EXPECT_EQ(f.m->limit_used, 7.0);
  EXPECT_TRUE(f.s.registry().running());

  const std::string msg = input_error_message([&] { f.s.registry().write("uav1.ctl.limit", 9.0); });
  EXPECT_THAT(msg, HasSubstr("'uav1.ctl.limit'"));
  EXPECT_THAT(msg, HasSubstr("only at initialisation"));
  EXPECT_THAT(msg, HasSubstr("--set"));
  EXPECT_THAT(msg, HasSubstr("set:"));
  EXPECT_EQ(f.s.registry().find("uav1.ctl.limit")->read(), 7.0) << "a refused write stored nothing";
}

TEST(LiveParameters, ReconfigureCallsTheHookWithTheNameRelativeToTheModule) {
  Fixture f;
  f.s.registry().write("uav1.ctl.gains.roll.kp", 2.0);  // before the run: stored, no hook
  EXPECT_THAT(f.m->hook_calls, IsEmpty());
  f.s.initialize(1, 1);
  f.s.step();
  EXPECT_EQ(f.y(), 1.0 * 1.0 + 4.0);

  f.s.registry().write("uav1.ctl.gains.roll.kp", 3.0);
  EXPECT_THAT(f.m->hook_calls, ElementsAre("gains.roll.kp"));
  EXPECT_THAT(f.downstream->hook_calls, IsEmpty()) << "only the owner is told";
  EXPECT_EQ(f.m->offset(), 6.0);
  f.s.step();
  EXPECT_EQ(f.y(), 1.0 + 6.0);
}

TEST(LiveParameters, HookThatRefusesTheValueLeavesTheOldOneStored) {
  Fixture f;
  f.s.initialize(1, 1);
  const std::string msg = input_error_message([&] { f.s.registry().write("uav1.ctl.gains.roll.kp", 13.0); });
  EXPECT_THAT(msg, HasSubstr("kp 13 is refused"));
  EXPECT_EQ(f.s.registry().find("uav1.ctl.gains.roll.kp")->read(), 1.0);
  EXPECT_EQ(f.m->offset(), 2.0);
}

TEST(LiveParameters, LiveParameterChangesWhatTheNextStepReads) {
  Fixture f;
  f.s.initialize(1, 1);
  f.s.step();
  EXPECT_EQ(f.y(), 1.0 + 2.0);
  f.s.registry().write("uav1.ctl.gain", 4.0);
  EXPECT_THAT(f.m->hook_calls, IsEmpty()) << "kLive has no hook";
  f.s.step();
  EXPECT_EQ(f.y(), 4.0 + 2.0);
}

// Negative control: without the write, the same steps give the unchanged output; and
// the run's start changes nothing for ports (unconnected inputs stay writable, outputs
// and connected inputs stay read-only).
TEST(LiveParameters, WithoutWritesTheOutputStaysAndPortsKeepTheirRules) {
  Fixture f;
  f.s.initialize(1, 1);
  f.s.step();
  f.s.step();
  EXPECT_EQ(f.y(), 1.0 + 2.0);
  EXPECT_THAT(f.m->hook_calls, IsEmpty());

  f.s.registry().write("uav1.ctl.u", 0.5);  // unconnected input: live
  f.s.step();
  EXPECT_EQ(f.y(), 0.5 + 2.0);
  EXPECT_THAT(input_error_message([&] { f.s.registry().write("uav1.ctl.y", 1.0); }), HasSubstr("cannot be set"));
  EXPECT_THAT(input_error_message([&] { f.s.registry().write("down.u", 1.0); }), HasSubstr("cannot be set"));
}

}  // namespace
}  // namespace canyon::runtime
