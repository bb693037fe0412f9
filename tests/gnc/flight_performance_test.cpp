/// Closed-loop performance of the S1000 with the FCS and FMS, flown from the shipped
/// scenario files ON THE TRUTH (the FCS and FMS read the truth facade uav1.sensors.sensors,
/// fragments/truth_navigation.yaml), against the figures the flight-control issue asks for:
///   altitude hold error < 0.2 m RMS after settling;
///   90 deg heading step settles (+-2 deg) in < 5 s with < 10 % overshoot;
///   10 m altitude step settles (2 %, 0.2 m) in < 8 s with < 10 % overshoot;
///   track-to cross-track error < 0.5 m RMS at 5 m/s on straight legs; the loop completes;
///   with a 5 m/s steady wind the missions still complete, cross-track < 1.5 m RMS.
/// The shipped scenarios fly on the EKF's estimate; estimated_flight_test.cpp checks them
/// so, with the tolerances relaxed by measured amounts (docs/estimation.md).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "flight_trace.hpp"

namespace canyon {
namespace {

using flight_test::on_truth;
using flight_test::settling_time;
using flight_test::Trace;

Trace fly(const std::string& yaml, const std::vector<std::string>& variables, int every_ticks = 10) {
  return flight_test::fly(yaml, variables, every_ticks);
}

TEST(FlightPerformance, HoverAltitudeHoldRms) {
  const Trace tr = fly(on_truth("scenarios/hover.yaml", false), {"uav1.truth.position_enu_m.z"});
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    if (tr.t[i] < 10.0) continue;  // after settling
    sum += std::pow(tr.columns[0][i] - 30.0, 2);
    ++n;
  }
  const double rms = std::sqrt(sum / n);
  RecordProperty("altitude_rms_m", std::to_string(rms));
  std::printf("hover altitude RMS after 10 s: %.4f m\n", rms);
  EXPECT_LT(rms, 0.2);
}

TEST(FlightPerformance, AltitudeStepTenMetres) {
  const Trace tr = fly(on_truth("scenarios/fcs/altitude_step.yaml", false), {"uav1.truth.position_enu_m.z"});
  const auto& z = tr.columns[0];
  const double peak = *std::max_element(z.begin(), z.end());
  const double overshoot = (peak - 40.0) / 10.0;
  const double settle = settling_time(tr, z, 40.0, 0.2, 5.0);
  std::printf("altitude step: settles in %.2f s, overshoot %.2f %%\n", settle, 100 * overshoot);
  EXPECT_LT(settle, 8.0);
  EXPECT_LT(overshoot, 0.10);
  EXPECT_GT(peak, 39.8);  // it did climb
}

TEST(FlightPerformance, HeadingStepNinetyDegrees) {
  const Trace tr = fly(on_truth("scenarios/fcs/heading_step.yaml", false), {"uav1.truth.heading_rad"});
  std::vector<double> deg;
  for (double h : tr.columns[0]) {
    double d = h * 180.0 / M_PI;
    deg.push_back(d > 180.0 ? d - 360.0 : d);
  }
  const double peak = *std::max_element(deg.begin(), deg.end());
  const double settle = settling_time(tr, deg, 90.0, 2.0, 5.0);
  std::printf("heading step: settles in %.2f s, overshoot %.2f %%\n", settle, 100 * (peak - 90.0) / 90.0);
  EXPECT_LT(settle, 5.0);
  EXPECT_LT((peak - 90.0) / 90.0, 0.10);
}

TEST(FlightPerformance, GroundSpeedStep) {
  const Trace tr = fly(on_truth("scenarios/fcs/ground_speed_step.yaml", false),
                       {"uav1.truth.velocity_enu_mps.y", "uav1.truth.velocity_enu_mps.x"});
  const double settle_fwd = settling_time(tr, tr.columns[0], 5.0, 0.25, 5.0);
  std::printf("forward speed step 0 -> 5 m/s settles (5 %%) in %.2f s\n", settle_fwd);
  EXPECT_LT(settle_fwd, 10.0);
  EXPECT_NEAR(tr.columns[1].back(), 3.0, 0.1);  // lateral 3 m/s to the right = east at heading north
}

/// Cross-track RMS on the straight part of each leg (20 m after the previous waypoint up
/// to the acceptance circle of the next), and whether the mission completed.
void check_loop(const std::string& scenario, double max_rms) {
  const Trace tr = fly(on_truth(scenario, true), {"uav1.fms.status.state", "uav1.truth.position_enu_m.x", "uav1.truth.position_enu_m.y",
                                  "uav1.fms.status.prev_wp_enu_m.x", "uav1.fms.status.prev_wp_enu_m.y",
                                  "uav1.fms.status.next_wp_enu_m.x", "uav1.fms.status.next_wp_enu_m.y",
                                  "uav1.fcs.status.cross_track_error_m", "uav1.fms.status.complete"});
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    const int state = static_cast<int>(tr.columns[0][i]);
    if (state < 1 || state > 4) continue;  // the four goto legs
    const double px = tr.columns[1][i], py = tr.columns[2][i];
    const double da = std::hypot(px - tr.columns[3][i], py - tr.columns[4][i]);
    const double db = std::hypot(px - tr.columns[5][i], py - tr.columns[6][i]);
    if (da < 20.0 || db < 5.0) continue;
    sum += tr.columns[7][i] * tr.columns[7][i];
    ++n;
  }
  ASSERT_GT(n, 500);
  const double rms = std::sqrt(sum / n);
  std::printf("%s: straight-leg cross-track RMS %.3f m over %d samples\n", scenario.c_str(), rms, n);
  EXPECT_LT(rms, max_rms);
  EXPECT_EQ(tr.columns[8].back(), 1.0) << "mission did not complete";
}

TEST(FlightPerformance, WaypointLoopCalm) { check_loop("scenarios/waypoint_loop.yaml", 0.5); }
TEST(FlightPerformance, WaypointLoopFiveMetresPerSecondWind) { check_loop("scenarios/waypoint_loop_wind.yaml", 1.5); }

void check_wall_follow(const std::string& scenario) {
  const Trace tr = fly(on_truth(scenario, true), {"uav1.fms.status.complete", "uav1.fms.counter.blocks", "uav1.wall.measurement.range_m",
                                  "uav1.wall.measurement.valid", "uav1.fms.status.state"});
  EXPECT_EQ(tr.columns[0].back(), 1.0);
  EXPECT_EQ(tr.columns[1].back(), 3.0);
  // While following (state 2) and settled (range within 1 m), hold the 6 m set distance.
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    if (static_cast<int>(tr.columns[4][i]) != 2 || tr.columns[3][i] == 0.0) continue;
    if (std::abs(tr.columns[2][i] - 6.0) > 1.0) continue;
    sum += std::pow(tr.columns[2][i] - 6.0, 2);
    ++n;
  }
  ASSERT_GT(n, 300);
  const double rms = std::sqrt(sum / n);
  std::printf("%s: wall distance RMS %.3f m\n", scenario.c_str(), rms);
  EXPECT_LT(rms, 0.3);
}

TEST(FlightPerformance, WallFollowingThreeBlocks) { check_wall_follow("scenarios/wall_follow.yaml"); }
TEST(FlightPerformance, WallFollowingInCrosswind) { check_wall_follow("scenarios/wall_follow_wind.yaml"); }

}  // namespace
}  // namespace canyon

namespace canyon {
namespace {

/// Every shipped vehicle with its flight-system file: heading, altitude and speed steps.
class VehicleStepResponses : public ::testing::TestWithParam<const char*> {};

TEST_P(VehicleStepResponses, MeetTheFlightControlFigures) {
  const Trace tr = fly(on_truth(GetParam(), false), {"uav1.truth.heading_rad", "uav1.truth.position_enu_m.z",
                                    "uav1.fcs.status.forward_speed_mps"});
  std::vector<double> heading;
  for (double h : tr.columns[0]) {
    const double d = h * 180.0 / M_PI;
    heading.push_back(d > 180.0 ? d - 360.0 : d);
  }
  auto window = [&](const std::vector<double>& y, double t0, double t1) {
    Trace w;
    std::vector<double> out;
    for (std::size_t i = 0; i < tr.t.size(); ++i) {
      if (tr.t[i] >= t0 && tr.t[i] < t1) {
        w.t.push_back(tr.t[i]);
        out.push_back(y[i]);
      }
    }
    return std::make_pair(w, out);
  };
  const auto [th, h] = window(heading, 5.0, 15.0);
  const auto [tz, z] = window(tr.columns[1], 15.0, 30.0);
  const auto [tv, v] = window(tr.columns[2], 30.0, 45.0);
  const double hdg_settle = settling_time(th, h, 90.0, 2.0, 5.0);
  const double alt_settle = settling_time(tz, z, 40.0, 0.2, 15.0);
  const double speed_settle = settling_time(tv, v, 5.0, 0.25, 30.0);
  std::printf("%s: heading %.2f s (+%.2f %%), altitude %.2f s (+%.2f %%), speed %.2f s\n", GetParam(), hdg_settle,
              100 * (*std::max_element(h.begin(), h.end()) - 90) / 90, alt_settle,
              100 * (*std::max_element(z.begin(), z.end()) - 40) / 10, speed_settle);
  EXPECT_LT(hdg_settle, 5.0);
  EXPECT_LT(*std::max_element(h.begin(), h.end()), 99.0);
  EXPECT_LT(alt_settle, 8.0);
  EXPECT_LT(*std::max_element(z.begin(), z.end()), 41.0);
  EXPECT_LT(speed_settle, 10.0);
}

INSTANTIATE_TEST_SUITE_P(ShippedVehicles, VehicleStepResponses,
                         ::testing::Values("scenarios/fcs/step_responses.yaml", "scenarios/quad/step_responses.yaml",
                                           "scenarios/hexa/step_responses.yaml"));

}  // namespace
}  // namespace canyon
