/// Flight management system: mission validation (errors at load, with file and line) and
/// the engine's semantics, on inline scenarios.

#include <gtest/gtest.h>

#include <fstream>

#include "canyon/runtime/module_factory.hpp"
#include "canyon/sim/simulation.hpp"
#include "../support/yaml_text.hpp"

namespace canyon {
namespace {

using test::indent;

// A minimal S1000 scenario with an inline mission; `states` is spliced in. The truth
// facade's ground altitude (20 m: the origin's) sets the sensed AGL.
std::string scenario_with_mission(const std::string& states, const std::string& extra = "",
                                  double ground_altitude_msl_m = 20.0) {
  return R"(
include:
  - scenarios/fragments/desktop_sim.yaml
  - scenarios/fragments/s1000_vehicle.yaml
  - scenarios/fragments/s1000_flight_system.yaml
  - scenarios/fragments/s1000_fms.yaml
scenario: {name: fms_test, duration_s: 60.0}
vehicles:
  uav1: {template: s1000, position_enu_m: [0.0, 0.0, 0.5]}
templates:
  s1000:
    modules:
      sensors: {params: {ground_altitude_msl_m: )" + std::to_string(ground_altitude_msl_m) + R"(}}
      fms:
        params:
          mission:
            name: inline
            counters: [laps]
            states:
)" + indent(states, 4) + extra;
}

std::unique_ptr<sim::Simulation> build(const std::string& yaml) {
  static runtime::ModuleFactory factory = [] {
    runtime::ModuleFactory f;
    sim::register_builtin_modules(f);
    return f;
  }();
  sim::RunOptions options;
  options.write_outputs = false;
  return sim::Simulation::from_string(yaml, "inline_fms.yaml", options, factory);
}

std::string error_of(const std::string& yaml) {
  try {
    auto s = build(yaml);
    s->step();  // expressions are compiled at initialisation
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Fms, UnknownStateIsRejectedWithLineAndSuggestion) {
  const std::string err = error_of(scenario_with_mission(R"(
          takeoff: {command: takeoff, altitude_agl_m: 10.0, next: hovr}
          hover: {command: hold, duration_s: 5.0, next: done}
          done: {command: done}
)"));
  EXPECT_NE(err.find("inline_fms.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find("unknown state 'hovr'"), std::string::npos) << err;
  EXPECT_NE(err.find("did you mean 'hover'"), std::string::npos) << err;
}

TEST(Fms, UnreachableStateIsRejected) {
  const std::string err = error_of(scenario_with_mission(R"(
          takeoff: {command: takeoff, altitude_agl_m: 10.0, next: done}
          orphan: {command: hold, duration_s: 5.0, next: done}
          done: {command: done}
)"));
  EXPECT_NE(err.find("'orphan' is unreachable"), std::string::npos) << err;
  EXPECT_NE(err.find("inline_fms.yaml:"), std::string::npos) << err;
}

TEST(Fms, TransitionOnAMissingVariableIsRejected) {
  const std::string err = error_of(scenario_with_mission(R"(
          climb:
            modes: {thr: THRMODE_VSPD_CMD}
            targets: {vertical_speed_mps: 1.0}
            transitions:
              - {to: done, when: "uav1.sensors.sensors.altitude_agl_mm > 5"}
          done: {command: done}
)"));
  EXPECT_NE(err.find("unknown variable 'uav1.sensors.sensors.altitude_agl_mm'"), std::string::npos) << err;
  EXPECT_NE(err.find("did you mean 'uav1.sensors.sensors.altitude_agl_m'"), std::string::npos) << err;
}

TEST(Fms, BadUnitsAndBadModesAreRejected) {
  std::string err = error_of(scenario_with_mission(R"(
          go: {command: goto, waypoint_enu_m: [10.0, 0.0, 10.0], speed_kph: 18, next: done}
          done: {command: done}
)"));
  EXPECT_NE(err.find("speed_kph"), std::string::npos) << err;
  EXPECT_NE(err.find("speed_mps"), std::string::npos) << err;  // the suggestion
  err = error_of(scenario_with_mission(R"(
          a:
            modes: {lat: LATMODE_TRACKTO}
            transitions: [{to: done, when: "time_in_state_s > 1"}]
          done: {command: done}
)"));
  EXPECT_NE(err.find("LATMODE_TRACKTO"), std::string::npos) << err;
}

TEST(Fms, CustomStatesCountersAndRepeat) {
  // Climb in steps of 2 m, three times (a repeat loop over a custom state), then done.
  auto s = build(scenario_with_mission(R"(
          takeoff: {command: takeoff, altitude_agl_m: 5.0, next: step}
          step:
            on_enter: {increment: laps}
            modes: {thr: THRMODE_ALT_AGL_HOLD}
            targets: {altitude_m: "5.0 + 2.0 * laps"}
            transitions: [{to: again, when: "time_in_state_s > 4"}]
          again: {command: repeat, count: 3, body: step, next: done}
          done: {command: done}
)"));
  ASSERT_EQ(s->run(), sim::RunStatus::kCompleted);
  const auto& reg = s->scheduler().registry();
  EXPECT_EQ(reg.find("uav1.fms.status.complete")->read(), 1.0);
  // `step` was entered three times (the repeat allows three passes): 7, 9, 11 m.
  EXPECT_EQ(reg.find("uav1.fms.counter.laps")->read(), 3.0);
  EXPECT_EQ(reg.find("uav1.fms.counter.again.count")->read(), 3.0);
  EXPECT_NEAR(reg.find("uav1.truth.position_enu_m.z")->read(), 11.0, 0.6);
}

TEST(Fms, LandingIsDetectedWithAnAltitudeMetresOffAndTheVehicleStaysDown) {
  // The sensed AGL reads 3.5 m high (the ground altitude given to the facade is 3.5 m
  // low), as an estimated altitude may: "AGL below a threshold" would never fire. The land
  // detector sees the descent stop on the skids. Then the sensed AGL drifts down by 3.5 m
  // (as an estimate on the ground may): `done` keeps the vehicle down instead of climbing
  // back to the AGL it sensed at touchdown.
  auto s = build(scenario_with_mission(R"(
          takeoff: {command: takeoff, altitude_agl_m: 9.0, next: land}
          land: {command: land, next: done}
          done: {command: done}
)", "", 16.5));
  auto& reg = s->scheduler().registry();
  double done_at_s = -1.0;
  while (s->scheduler().tick() < s->end_tick()) {
    s->step();
    if (done_at_s < 0.0 && reg.find("uav1.fms.status.complete")->read() == 1.0) {
      done_at_s = s->scheduler().time_s();
      // Standing on the skids: CG 0.29 m above the ground, sensed AGL about 3.8 m.
      EXPECT_NEAR(reg.find("uav1.truth.position_enu_m.z")->read(), 0.29, 0.05);
      EXPECT_GT(reg.find("uav1.sensors.sensors.altitude_agl_m")->read(), 3.0);
      reg.write("uav1.sensors.ground_altitude_msl_m", 20.0);
    }
  }
  ASSERT_GT(done_at_s, 0.0) << "the landing was never detected";
  EXPECT_LT(done_at_s, 50.0);
  EXPECT_NEAR(reg.find("uav1.truth.position_enu_m.z")->read(), 0.29, 0.05) << "climbed after landing";
}

}  // namespace
}  // namespace canyon
