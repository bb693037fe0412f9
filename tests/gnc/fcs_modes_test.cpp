/// Every FCS mode does what its name says, engagement and bypass behave as in the seed's
/// control panel, and preselect/select only changes the flight at select. Flown on the
/// S1000 with inline scenarios (autopilot panel -> FCS -> plant).

#include <gtest/gtest.h>

#include <cmath>

#include "canyon/gnc/fcs/flight_control.hpp"
#include "canyon/runtime/module_factory.hpp"
#include "canyon/sim/simulation.hpp"
#include "../support/yaml_text.hpp"

namespace canyon {
namespace {

using test::indent;

std::string panel_scenario(const std::string& panel_params, double duration_s = 12.0) {
  return R"(
include:
  - scenarios/fragments/desktop_sim.yaml
  - scenarios/fragments/s1000_vehicle.yaml
  - scenarios/fragments/s1000_flight_system.yaml
scenario: {name: modes, duration_s: )" + std::to_string(duration_s) + R"(}
vehicles:
  uav1: {template: s1000, position_enu_m: [0.0, 0.0, 30.0]}
templates:
  s1000:
    modules:
      ext:
        type: motor_command_profile
        rate_group: flight
        params: {motors: 8, profile: [[0.0, 0.3]]}
      panel:
        type: autopilot_panel
        rate_group: flight
        params:
)" + indent(panel_params, 4) + R"(
    connections:
      fcs.autopilot: panel.autopilot
      fcs.bypass_motors: ext.commands
)";
}

struct Flight {
  std::unique_ptr<sim::Simulation> sim;
  double read(const std::string& path) const { return sim->scheduler().registry().find(path)->read(); }
  void run_to(double t) {
    while (sim->scheduler().time_s() < t - 1e-9) sim->step();
  }
};

Flight fly(const std::string& yaml) {
  static runtime::ModuleFactory factory = [] {
    runtime::ModuleFactory f;
    sim::register_builtin_modules(f);
    return f;
  }();
  sim::RunOptions o;
  o.write_outputs = false;
  return {sim::Simulation::from_string(yaml, "modes_test.yaml", o, factory)};
}

const std::string kHoldModes =
    "      modes: {lat: LATMODE_GNDSPDHOLD, lon: LONMODE_GNDSPDHOLD, hdg: HDGMODE_HDG_CMD, thr: THRMODE_ALT_AGL_HOLD}\n";

TEST(FcsModes, RollAndPitchCommandModesHoldTheCommandedAttitude) {
  Flight f = fly(panel_scenario(
      "      modes: {lat: LATMODE_ROLLCMD, lon: LONMODE_PITCHCMD, hdg: HDGMODE_HDG_ZERO, thr: THRMODE_ALT_AGL_HOLD}\n"
      "      targets: {roll_deg: 10.0, pitch_deg: -5.0, altitude_m: 30.0}\n", 6.0));
  f.run_to(3.0);
  EXPECT_NEAR(f.read("uav1.truth.roll_rad") * 180 / M_PI, 10.0, 0.3);
  EXPECT_NEAR(f.read("uav1.truth.pitch_rad") * 180 / M_PI, -5.0, 0.3);
  // Roll right accelerates right (east at heading north), nose down accelerates forward.
  EXPECT_GT(f.read("uav1.truth.velocity_enu_mps.x"), 1.0);
  EXPECT_GT(f.read("uav1.truth.velocity_enu_mps.y"), 0.5);
  EXPECT_NEAR(f.read("uav1.truth.position_enu_m.z"), 30.0, 0.3);  // thrust tilt-compensated
}

TEST(FcsModes, RollZeroLevelsTheWings) {
  Flight f = fly(panel_scenario(
      "      modes: {lat: LATMODE_ROLLZERO, lon: LONMODE_PITCHCMD, hdg: HDGMODE_HDG_ZERO, thr: THRMODE_ALT_AGL_HOLD}\n"
      "      targets: {pitch_deg: 0.0, altitude_m: 30.0}\n", 4.0));
  f.run_to(4.0);
  EXPECT_NEAR(f.read("uav1.truth.roll_rad"), 0.0, 1e-3);
}

TEST(FcsModes, StickModesMapSticksToRatesAngleAndCollective) {
  // Disengaged autopilot: every channel in its stick mode. Right aileron rolls right at the
  // stick rate; right rudder yaws right.
  Flight f = fly(panel_scenario(
      "      engaged: false\n"
      "      targets: {sticks_aert: [0.2, 0.0, 0.3, 0.0]}\n", 2.0));
  f.run_to(0.6);
  EXPECT_EQ(f.read("uav1.fcs.status.lat_mode"), 0.0);
  EXPECT_EQ(f.read("uav1.fcs.status.thr_mode"), 0.0);
  EXPECT_GT(f.read("uav1.truth.roll_rad"), 0.05);
  EXPECT_GT(-f.read("uav1.truth.body_rate_flu_radps.z"), 0.1);  // yaw right = -z in FLU
  // ROLLSTICKCMD: stick -> roll angle (full stick = 0.5 rad by default), engaged.
  Flight g = fly(panel_scenario(
      "      modes: {lat: LATMODE_ROLLSTICKCMD, lon: LONMODE_PITCHCMD, hdg: HDGMODE_HDG_ZERO, thr: THRMODE_ALT_AGL_HOLD}\n"
      "      targets: {sticks_aert: [0.4, 0.0, 0.0, 0.0], pitch_deg: 0.0, altitude_m: 30.0}\n", 3.0));
  g.run_to(3.0);
  EXPECT_NEAR(g.read("uav1.truth.roll_rad"), 0.2, 0.01);
}

TEST(FcsModes, VerticalSpeedModeAndSafeHoldFloor) {
  Flight f = fly(panel_scenario(
      kHoldModes.substr(0, kHoldModes.find("THRMODE")) + "THRMODE_VSPD_CMD}\n"
      "      targets: {heading_deg: 0.0, vertical_speed_mps: -2.0}\n", 20.0));
  f.run_to(6.0);
  EXPECT_NEAR(f.read("uav1.truth.velocity_enu_mps.z"), -2.0, 0.05);
  f.run_to(20.0);
  // The safe-hold floor (2 m AGL in the S1000 flight system) stops the descent.
  EXPECT_NEAR(f.read("uav1.truth.position_enu_m.z"), 2.0, 0.1);
  EXPECT_NEAR(f.read("uav1.truth.velocity_enu_mps.z"), 0.0, 0.05);
}

TEST(FcsModes, AltitudeMslHold) {
  Flight f = fly(panel_scenario(
      kHoldModes.substr(0, kHoldModes.find("THRMODE")) + "THRMODE_ALT_MSL_HOLD}\n"
      "      targets: {heading_deg: 0.0, altitude_m: 55.0}\n", 12.0));  // origin 20 m MSL + 35 m
  f.run_to(12.0);
  EXPECT_NEAR(f.read("uav1.truth.altitude_msl_m"), 55.0, 0.2);
}

TEST(FcsModes, StickHeadingSlewsTheHeadingCommand) {
  Flight f = fly(panel_scenario(
      "      modes: {lat: LATMODE_GNDSPDHOLD, lon: LONMODE_GNDSPDHOLD, hdg: HDGMODE_STICK_HDG_CMD, thr: THRMODE_ALT_AGL_HOLD}\n"
      "      targets: {altitude_m: 30.0, sticks_aert: [0.0, 0.0, 0.5, 0.0]}\n"
      "      schedule: [{time_s: 2.0, targets: {sticks_aert: [0.0, 0.0, 0.0, 0.0]}}]\n", 10.0));
  f.run_to(10.0);
  // 2 s at half stick x 1 rad/s full-stick rate = 1 rad of heading command, then held.
  EXPECT_NEAR(f.read("uav1.fcs.status.heading_cmd_rad"), 1.0, 0.05);
  EXPECT_NEAR(f.read("uav1.truth.heading_rad"), 1.0, 0.05);
}

TEST(FcsModes, BypassPassesExternalMotorCommandsStraightThrough) {
  Flight f = fly(panel_scenario(kHoldModes + "      targets: {heading_deg: 0.0, altitude_m: 30.0}\n"
                                             "      schedule: [{time_s: 1.0, bypass: true}]\n", 2.0));
  f.run_to(0.5);
  EXPECT_NE(f.read("uav1.rotor0.throttle"), 0.3);
  f.run_to(1.5);
  for (int i = 0; i < 8; ++i) EXPECT_DOUBLE_EQ(f.read("uav1.rotor" + std::to_string(i) + ".throttle"), 0.3);
  EXPECT_EQ(f.read("uav1.fcs.status.bypass_engaged"), 1.0);
}

TEST(FcsModes, PreselectDoesNotFlyUntilSelect) {
  Flight f = fly(panel_scenario(kHoldModes + "      targets: {heading_deg: 0.0, altitude_m: 30.0}\n"
                                             "      schedule:\n"
                                             "        - {time_s: 1.0, preselect: {heading_deg: 45.0, altitude_m: 35.0}}\n"
                                             "        - {time_s: 4.0, select: [heading_deg]}\n", 12.0));
  f.run_to(3.9);
  EXPECT_NEAR(f.read("uav1.panel.preselect.heading_cmd_rad"), M_PI / 4, 1e-12);
  EXPECT_NEAR(f.read("uav1.panel.autopilot.heading_cmd_rad"), 0.0, 1e-12);
  EXPECT_NEAR(std::remainder(f.read("uav1.truth.heading_rad"), 2 * M_PI), 0.0, 1e-3);
  f.run_to(12.0);
  EXPECT_NEAR(f.read("uav1.truth.heading_rad"), M_PI / 4, 0.02);
  EXPECT_NEAR(f.read("uav1.truth.position_enu_m.z"), 30.0, 0.1);  // altitude was preselected only
}

TEST(FcsModes, TrackToCorrectsTowardTheTrack) {
  // Start 5 m east of a northbound track: the cross-track error is to the right and shrinks.
  Flight f = fly(panel_scenario(
      "      modes: {lat: LATMODE_TRACKTOWP, lon: LONMODE_GNDSPDHOLD, hdg: HDGMODE_HDG_CMD, thr: THRMODE_ALT_AGL_HOLD}\n"
      "      targets: {heading_deg: 0.0, altitude_m: 30.0, prev_wp_enu_m: [-5.0, 0.0, 30.0],\n"
      "                next_wp_enu_m: [-5.0, 200.0, 30.0], next_wp_speed_mps: 5.0}\n", 20.0));
  f.run_to(0.1);
  EXPECT_NEAR(f.read("uav1.fcs.status.cross_track_error_m"), 5.0, 0.05);
  EXPECT_LT(f.read("uav1.fcs.status.lateral_speed_cmd_mps"), 0.0);  // go left
  f.run_to(20.0);
  EXPECT_NEAR(f.read("uav1.fcs.status.cross_track_error_m"), 0.0, 0.2);
  EXPECT_NEAR(f.read("uav1.truth.velocity_enu_mps.y"), 5.0, 0.2);
}

}  // namespace
}  // namespace canyon
