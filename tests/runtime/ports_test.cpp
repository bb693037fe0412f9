// Modules, typed ports and parameters: wiring by name, live binding inside a rate group,
// double-buffered (published) values across rate groups, and the errors of bad wiring.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/input_error.hpp"

#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "canyon/core/error.hpp"
#include "canyon/core/frames.hpp"
#include "canyon/runtime/module.hpp"
#include "canyon/runtime/scheduler.hpp"

namespace canyon::runtime {
namespace {

using ::testing::HasSubstr;

using canyon::test::input_error_message;

/// Writes the current tick to `value` (initially -1, before any step).
class TickSource final : public Module {
 public:
  explicit TickSource(std::string name)
      : Module(std::move(name)), out_(declare_output<int>("value", "1", "tick of the last step")) {
    out_.value() = -1;
  }
  std::string_view type_name() const override { return "tick_source"; }
  void step(const StepContext& ctx) override { out_.value() = static_cast<int>(ctx.tick); }

 private:
  Output<int>& out_;
};

/// Records what its input reads at every step, with the tick.
class Recorder final : public Module {
 public:
  explicit Recorder(std::string name)
      : Module(std::move(name)), in_(declare_input<int>("value", "1", "recorded input", 1234)) {}
  std::string_view type_name() const override { return "recorder"; }
  void step(const StepContext& ctx) override {
    ticks.push_back(ctx.tick);
    seen.push_back(in_.get());
  }
  std::vector<std::int64_t> ticks;
  std::vector<int> seen;

 private:
  Input<int>& in_;
};

/// A module with a parameter, a double output and a double input.
class Gain final : public Module {
 public:
  Gain(std::string name, double gain)
      : Module(std::move(name)),
        gain_(gain),
        in_(declare_input<double>("u", "m", "input signal", 0.5)),
        out_(declare_output<double>("y", "m", "gain times input")) {
    declare_parameter({"gain", "1", "multiplier", 0.0, 10.0}, &gain_);
  }
  std::string_view type_name() const override { return "gain"; }
  void step(const StepContext&) override { out_.value() = gain_ * in_.get(); }
  double gain() const { return gain_; }
  double y() const { return out_.value(); }

 private:
  double gain_;
  Input<double>& in_;
  Output<double>& out_;
};

TEST(Ports, ModuleDeclaresNamedTypedPorts) {
  Gain g("g", 2.0);
  ASSERT_NE(g.find_input("u"), nullptr);
  ASSERT_NE(g.find_output("y"), nullptr);
  EXPECT_EQ(g.find_input("y"), nullptr);
  EXPECT_EQ(g.find_output("u"), nullptr);
  EXPECT_EQ(g.find_input("u")->unit(), "m");
  EXPECT_EQ(g.find_input("u")->type(), std::type_index(typeid(double)));
  EXPECT_FALSE(g.find_input("u")->connected());
  EXPECT_EQ(&g.find_output("y")->owner(), &g);
  ASSERT_EQ(g.parameters().size(), 1u);
  EXPECT_EQ(g.parameters()[0].spec->name, "gain");
}

TEST(Ports, ParameterOutsideItsRangeIsRejectedAtDeclaration) {
  const std::string msg = input_error_message([] { Gain g("g", 11.0); });
  EXPECT_THAT(msg, HasSubstr("module 'g'"));
  EXPECT_THAT(msg, HasSubstr("'gain'"));
}

TEST(Ports, VariablesOfAModuleAreRegisteredUnderItsName) {
  Scheduler s(1000);
  s.add_rate_group("fast", 1000);
  auto* src = static_cast<Gain*>(&s.add_module(std::make_unique<Gain>("a", 2.0), "fast"));
  auto* dst = static_cast<Gain*>(&s.add_module(std::make_unique<Gain>("b", 3.0), "fast"));
  s.connect("a.y", "b.u");
  s.register_variables();
  const Registry& reg = s.registry();

  const Variable* gain = reg.find("a.gain");
  ASSERT_NE(gain, nullptr);
  EXPECT_EQ(gain->kind(), VariableKind::kParameter);
  EXPECT_TRUE(gain->writable());
  EXPECT_EQ(gain->min(), 0.0);
  EXPECT_EQ(gain->max(), 10.0);
  // Unconnected input: owns its value (the fallback) and is settable.
  const Variable* a_u = reg.find("a.u");
  ASSERT_NE(a_u, nullptr);
  EXPECT_EQ(a_u->kind(), VariableKind::kInput);
  EXPECT_TRUE(a_u->writable());
  EXPECT_EQ(a_u->read(), 0.5);
  // Connected input: mirrors its source, read-only.
  const Variable* b_u = reg.find("b.u");
  ASSERT_NE(b_u, nullptr);
  EXPECT_FALSE(b_u->writable());
  EXPECT_THROW(s.registry().write("b.u", 1.0), InputError);
  EXPECT_FALSE(reg.find("a.y")->writable());

  s.registry().write("a.gain", 4.0);
  s.registry().write("a.u", 1.5);
  EXPECT_EQ(src->gain(), 4.0);
  s.initialize(1, 1);
  s.step();
  EXPECT_EQ(src->y(), 6.0);
  EXPECT_EQ(dst->y(), 18.0);  // same group: b sees a's output of this tick
  EXPECT_EQ(reg.find("b.u")->read(), 6.0);
}

TEST(Ports, SameGroupConsumerSeesThisTicksValue) {
  Scheduler s(1000);
  s.add_rate_group("g", 1000);
  s.add_module(std::make_unique<TickSource>("src"), "g");
  auto& rec = static_cast<Recorder&>(s.add_module(std::make_unique<Recorder>("rec"), "g"));
  s.connect("src.value", "rec.value");
  s.initialize(1, 1);
  s.step_until(50);
  ASSERT_EQ(rec.seen.size(), 50u);
  for (std::size_t k = 0; k < rec.seen.size(); ++k) EXPECT_EQ(rec.seen[k], static_cast<int>(k));
}

TEST(Ports, CrossGroupConsumerSeesLastTicksPublishedValue) {
  for (int workers : {1, 2}) {
    SCOPED_TRACE(workers);
    Scheduler s(1000);
    s.add_rate_group("producer", 1000);
    s.add_rate_group("consumer", 1000);
    s.add_module(std::make_unique<TickSource>("src"), "producer");
    auto& rec = static_cast<Recorder&>(s.add_module(std::make_unique<Recorder>("rec"), "consumer"));
    s.connect("src.value", "rec.value");
    s.initialize(1, workers);
    s.step_until(50);
    ASSERT_EQ(rec.seen.size(), 50u);
    EXPECT_EQ(rec.seen[0], -1);  // the value published at initialisation
    for (std::size_t k = 1; k < rec.seen.size(); ++k) {
      EXPECT_EQ(rec.seen[k], static_cast<int>(k) - 1) << "tick " << k;
    }
  }
}

TEST(Ports, CrossGroupValueIsPublishedOnlyWhenTheProducerRan) {
  // Producer at 100 Hz (every 10 ticks), consumer every tick: the consumer holds the value
  // of the producer's latest step before the current tick.
  Scheduler s(1000);
  s.add_rate_group("slow", 100);
  s.add_rate_group("fast", 1000);
  s.add_module(std::make_unique<TickSource>("src"), "slow");
  auto& rec = static_cast<Recorder&>(s.add_module(std::make_unique<Recorder>("rec"), "fast"));
  s.connect("src.value", "rec.value");
  s.initialize(1, 2);
  s.step_until(100);
  ASSERT_EQ(rec.seen.size(), 100u);
  EXPECT_EQ(rec.seen[0], -1);
  for (int k = 1; k < 100; ++k)
    EXPECT_EQ(rec.seen[static_cast<std::size_t>(k)], 10 * ((k - 1) / 10)) << k;
}

TEST(Ports, UnconnectedInputReadsItsFallbackOrTheValueSetThroughTheRegistry) {
  Scheduler s(1000);
  s.add_rate_group("g", 1000);
  auto& rec = static_cast<Recorder&>(s.add_module(std::make_unique<Recorder>("rec"), "g"));
  s.register_variables();
  s.initialize(1, 1);
  s.step();
  s.registry().write("rec.value", 7.0);
  s.step();
  EXPECT_EQ(rec.seen, (std::vector<int>{1234, 7}));
}

/// A module with Eigen-typed ports declared the short way (no fallback for the input).
class VectorPorts final : public Module {
 public:
  VectorPorts()
      : Module("vec"),
        in_(declare_input<Vec3>("wind_enu_mps", "m/s", "")),
        out_(declare_output<Vec3>("force_N", "N", "")) {}
  std::string_view type_name() const override { return "vector_ports"; }
  void step(const StepContext&) override {}
  const Vec3& in() const { return in_.get(); }
  const Vec3& out() const { return out_.value(); }

 private:
  Input<Vec3>& in_;
  Output<Vec3>& out_;
};

/// Fills a stretch of stack with 0xFF bytes (a NaN pattern), so that a value left
/// uninitialised by the next call is NaN instead of whatever happened to be there.
[[gnu::noinline]] void dirty_stack() {
  volatile unsigned char junk[32768];
  for (auto& b : junk) b = 0xFF;
}

[[gnu::noinline]] std::unique_ptr<VectorPorts> make_vector_ports() {
  return std::make_unique<VectorPorts>();
}

// BUG (src/canyon/runtime/module.hpp): ports of Eigen types start uninitialised.
// declare_input's default fallback `T fallback = T{}` and Output's `T value_{}` /
// `T published_{}` value-initialise, but Eigen's default constructor leaves the
// coefficients uninitialised. multicopter_plant declares `wind_enu_mps` this way and
// documents it as "zero when unconnected": an unconnected wind input holds stack garbage,
// so the same scenario intermittently blows up ("non-finite state at t = 0.01 s (step 1)")
// or gives different numbers from run to run (valgrind: "Conditional jump or move depends
// on uninitialised value(s)" in models::air_data, value "created by a stack allocation"
// in MulticopterPlant::MulticopterPlant). These two tests fail until Eigen-typed ports
// start at zero (e.g. a zero_value<T>() helper used for both defaults).
TEST(Ports, UnconnectedVectorInputWithoutFallbackReadsZero) {
  for (int attempt = 0; attempt < 3; ++attempt) {
    dirty_stack();
    auto m = make_vector_ports();
    EXPECT_EQ(m->in(), Vec3::Zero()) << "attempt " << attempt << ": " << m->in().transpose();
  }
}

TEST(Ports, VectorOutputStartsAtZero) {
  VectorPorts owner;
  alignas(Output<Vec3>) unsigned char storage[sizeof(Output<Vec3>)];
  std::memset(storage, 0xFF, sizeof storage);
  asm volatile("" : : "r"(storage) : "memory");  // keep the fill: it is what we test against
  auto* out = new (storage) Output<Vec3>(owner, "v", "m", "");
  EXPECT_EQ(out->value(), Vec3::Zero()) << out->value().transpose();
  EXPECT_EQ(*static_cast<const Vec3*>(out->published_ptr()), Vec3::Zero());
  out->~Output<Vec3>();
}

TEST(Ports, TypeMismatchIsAnInputErrorNamingBothEnds) {
  Scheduler s(1000);
  s.add_rate_group("g", 1000);
  s.add_module(std::make_unique<Gain>("gain1", 1.0), "g");
  s.add_module(std::make_unique<Recorder>("rec"), "g");
  const std::string msg = input_error_message([&] { s.connect("gain1.y", "rec.value"); });
  EXPECT_THAT(msg, HasSubstr("gain1.y"));
  EXPECT_THAT(msg, HasSubstr("rec.value"));
  EXPECT_THAT(msg, HasSubstr("different"));
  EXPECT_FALSE(s.find_module("rec")->find_input("value")->connected());
}

TEST(Ports, ConnectingAnInputTwiceIsAnInputError) {
  Scheduler s(1000);
  s.add_rate_group("g", 1000);
  s.add_module(std::make_unique<TickSource>("a"), "g");
  s.add_module(std::make_unique<TickSource>("b"), "g");
  s.add_module(std::make_unique<Recorder>("rec"), "g");
  s.connect("a.value", "rec.value");
  const std::string msg = input_error_message([&] { s.connect("b.value", "rec.value"); });
  EXPECT_THAT(msg, HasSubstr("rec.value"));
  EXPECT_THAT(msg, HasSubstr("already connected"));
  // The first connection stands.
  EXPECT_EQ(&s.find_module("rec")->find_input("value")->source()->owner(), s.find_module("a"));
}

TEST(Ports, UnknownModulesAndPortsAreInputErrors) {
  Scheduler s(1000);
  s.add_rate_group("g", 1000);
  s.add_module(std::make_unique<TickSource>("src"), "g");
  s.add_module(std::make_unique<Recorder>("rec"), "g");
  EXPECT_THAT(input_error_message([&] { s.connect("nosuch.value", "rec.value"); }),
              HasSubstr("unknown module 'nosuch'"));
  EXPECT_THAT(input_error_message([&] { s.connect("src.value", "nosuch.value"); }),
              HasSubstr("unknown module 'nosuch'"));
  const std::string out_msg = input_error_message([&] { s.connect("src.valu", "rec.value"); });
  EXPECT_THAT(out_msg, HasSubstr("'src'"));
  EXPECT_THAT(out_msg, HasSubstr("no output 'valu'"));
  const std::string in_msg = input_error_message([&] { s.connect("src.value", "rec.vlue"); });
  EXPECT_THAT(in_msg, HasSubstr("no input 'vlue'"));
  EXPECT_THAT(input_error_message([&] { s.connect("srcvalue", "rec.value"); }),
              HasSubstr("module.port"));
  EXPECT_THROW(s.connect("src.", "rec.value"), InputError);
}

}  // namespace
}  // namespace canyon::runtime
