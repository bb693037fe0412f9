/// The shipped S1000 missions flown ON THE ESTIMATE: IMU (ICM-20602 preset), barometer,
/// magnetometer, GNSS and the INS/GNSS EKF in the loop (fragments/s1000_navigation.yaml).
/// Each figure is the truth-based figure of flight_performance_test.cpp relaxed by the
/// amount measured with the same seed (docs/estimation.md, "Flying on the estimate", has the
/// table). Truth-path figures include the navigation error: the GNSS receiver's default
/// error budget is correlated over minutes to hours, so the fix (and the estimate that
/// follows it) is off by a nearly constant ~5 m in this seed. The estimator's own checks
/// (wiring, GNSS used, error bounded by the fixes' error, consistent velocity and attitude)
/// make these tests fail if the estimator or its wiring break.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "flight_trace.hpp"

namespace canyon {
namespace {

namespace fs = std::filesystem;
using flight_test::fly;
using flight_test::settling_time;
using flight_test::Trace;

double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return v.empty() ? NAN : std::sqrt(s / static_cast<double>(v.size()));
}

// hover.yaml and waypoint_loop.yaml stay on the truth (other scenarios are built on them:
// default.yaml, wind/gust_and_turbulence.yaml); on the estimate they are one include away.
constexpr const char* kHoverOnEstimate = R"(
include: [scenarios/hover.yaml, scenarios/fragments/s1000_navigation.yaml]
)";
constexpr const char* kLoopOnEstimate = R"(
include: [scenarios/waypoint_loop.yaml, scenarios/fragments/s1000_navigation.yaml]
templates: {s1000: {connections: {fms.sensors: nav.sensors}}}
)";

/// Which module and output feed `module.input`.
std::string source_of(sim::Simulation& s, const std::string& module, const std::string& input) {
  const runtime::Module* m = s.scheduler().find_module(module);
  if (m == nullptr) return "<no module " + module + ">";
  for (const auto& in : m->inputs()) {
    if (in->name() == input) {
      return in->connected() ? in->source()->owner().name() + "." + in->source()->name() : "<unconnected>";
    }
  }
  return "<no input " + input + ">";
}

TEST(EstimatedFlight, TheFcsAndFmsReadTheEkfFacade) {
  for (const char* file : {kLoopOnEstimate, "scenarios/waypoint_loop_wind.yaml", "scenarios/wall_follow.yaml",
                           "scenarios/wall_follow_wind.yaml"}) {
    auto s = flight_test::build(file);
    EXPECT_EQ(source_of(*s, "uav1.fcs", "sensors"), "uav1.nav.sensors") << file;
    EXPECT_EQ(source_of(*s, "uav1.fms", "sensors"), "uav1.nav.sensors") << file;
    EXPECT_EQ(source_of(*s, "uav1.nav", "imu"), "uav1.imu.measurement") << file;
    EXPECT_EQ(source_of(*s, "uav1.nav", "gnss"), "uav1.gps.fix") << file;
  }
  for (const char* file : {kHoverOnEstimate, "scenarios/fcs/altitude_step.yaml", "scenarios/fcs/heading_step.yaml",
                           "scenarios/fcs/ground_speed_step.yaml", "scenarios/fcs/step_responses.yaml"}) {
    auto s = flight_test::build(file);
    EXPECT_EQ(source_of(*s, "uav1.fcs", "sensors"), "uav1.nav.sensors") << file;
  }
  // The truth fragment switches both back.
  auto t = flight_test::build("include: [scenarios/waypoint_loop_wind.yaml, scenarios/fragments/truth_navigation.yaml]\n");
  EXPECT_EQ(source_of(*t, "uav1.fcs", "sensors"), "uav1.sensors.sensors");
  EXPECT_EQ(source_of(*t, "uav1.fms", "sensors"), "uav1.sensors.sensors");
}

/// Estimator checks over the samples with `in_flight`: horizontal EKF error RMS within the
/// GNSS fixes' own horizontal error RMS plus `margin_m` (the filter cannot remove a
/// correlated fix error, but must not add to it), GNSS used, velocity and attitude errors.
struct NavFigures {
  double horizontal_rms_m, vertical_rms_m, velocity_rms_mps, attitude_rms_deg, gnss_rms_m, gnss_used,
      gnss_vertical_rms_m;
};

const std::vector<std::string> kNavVars = {"uav1.nav.error.position_enu_m.x", "uav1.nav.error.position_enu_m.y",
                                           "uav1.nav.error.position_enu_m.z", "uav1.nav.error.velocity_enu_mps.x",
                                           "uav1.nav.error.velocity_enu_mps.y", "uav1.nav.error.velocity_enu_mps.z",
                                           "uav1.nav.error.attitude_enu_rad.x", "uav1.nav.error.attitude_enu_rad.y",
                                           "uav1.nav.error.attitude_enu_rad.z", "uav1.gps.horizontal_error_m",
                                           "uav1.nav.estimate.gnss_used", "uav1.nav.error.valid",
                                           "uav1.gps.vertical_error_m"};

NavFigures nav_figures(const Trace& tr, std::size_t first, const std::vector<bool>& in_flight) {
  std::vector<double> h, v, vel, att, gnss, used, gnss_v;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    if (!in_flight[i] || tr.columns[first + 11][i] == 0.0) continue;
    const auto c = [&](std::size_t k) { return tr.columns[first + k][i]; };
    h.push_back(std::hypot(c(0), c(1)));
    v.push_back(c(2));
    vel.push_back(std::sqrt(c(3) * c(3) + c(4) * c(4) + c(5) * c(5)));
    att.push_back(std::sqrt(c(6) * c(6) + c(7) * c(7) + c(8) * c(8)) * 180.0 / M_PI);
    gnss.push_back(c(9));
    used.push_back(c(10));
    gnss_v.push_back(c(12));
  }
  double used_fraction = 0.0;
  for (double u : used) used_fraction += u;
  return {rms(h), rms(v), rms(vel), rms(att), rms(gnss), used.empty() ? 0.0 : used_fraction / used.size(), rms(gnss_v)};
}

void check_nav(const NavFigures& n, const char* what, double max_velocity_mps, double max_attitude_deg) {
  std::printf("%s: EKF horizontal %.2f m (GNSS fixes %.2f m), vertical %.2f m, velocity %.3f m/s, attitude %.2f deg, "
              "GNSS used %.1f %%\n",
              what, n.horizontal_rms_m, n.gnss_rms_m, n.vertical_rms_m, n.velocity_rms_mps, n.attitude_rms_deg,
              100 * n.gnss_used);
  EXPECT_GT(n.gnss_rms_m, 0.5) << "the GNSS error is the dominant, expected error source";
  EXPECT_LT(n.horizontal_rms_m, n.gnss_rms_m + 0.5) << "the EKF must not be worse than the fixes it fuses";
  // Baro-aided height: the barometer's bias is learnt from GNSS, so over a flight the
  // absolute height is as good as the fixes' vertical error, which is correlated over
  // minutes (seeds 1-6 of the hover: 0.2-1.9 m). Not worse than the fixes it fuses.
  EXPECT_LT(std::abs(n.vertical_rms_m), n.gnss_vertical_rms_m + 0.5) << "GNSS vertical " << n.gnss_vertical_rms_m;
  EXPECT_LT(n.velocity_rms_mps, max_velocity_mps);
  EXPECT_LT(n.attitude_rms_deg, max_attitude_deg);
  EXPECT_GT(n.gnss_used, 0.95) << "GNSS fixes must pass the innovation gate";
}


TEST(EstimatedFlight, HoverHoldsAltitude) {
  std::vector<std::string> vars = {"uav1.truth.position_enu_m.z", "uav1.nav.sensors.altitude_agl_m"};
  vars.insert(vars.end(), kNavVars.begin(), kNavVars.end());
  const Trace tr = fly(kHoverOnEstimate, vars);
  std::vector<double> truth_err, est_err;
  std::vector<bool> window;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    window.push_back(tr.t[i] >= 10.0);
    if (!window.back()) continue;
    truth_err.push_back(tr.columns[0][i] - 30.0);
    est_err.push_back(tr.columns[1][i] - 30.0);
  }
  // Truth (flight_performance_test): < 0.2 m, measured 0.0006 m. On the estimate the
  // controller holds the estimated altitude nearly as tightly (measured 0.022 m); the truth
  // is off by the vertical navigation error (1.39 m RMS with seed 1; 0.2-1.9 m over seeds
  // 1-6): bound the GNSS fixes' vertical RMS + 0.6 m.
  std::printf("hover on the estimate: truth altitude RMS %.3f m, estimated altitude RMS %.3f m\n", rms(truth_err),
              rms(est_err));
  const NavFigures n = nav_figures(tr, 2, window);
  EXPECT_LT(rms(est_err), 0.2);
  // The truth is off by the vertical navigation error, which is the fixes' (check_nav).
  EXPECT_LT(rms(truth_err), n.gnss_vertical_rms_m + 0.6);
  check_nav(n, "hover", 0.1, 3.0);
}

TEST(EstimatedFlight, AltitudeStepTenMetres) {
  const Trace tr = fly("scenarios/fcs/altitude_step.yaml", {"uav1.truth.position_enu_m.z", "uav1.nav.sensors.altitude_agl_m"});
  const auto& z = tr.columns[1];  // the step response of what the controller sees
  const double peak = *std::max_element(z.begin(), z.end());
  const double settle = settling_time(tr, z, 40.0, 0.2, 5.0);
  const double climb = tr.columns[0].back() - tr.columns[0][tr.t.size() / 5];  // truth, t = 5 s to the end
  std::printf("altitude step on the estimate: settles in %.2f s, overshoot %.2f %%, truth climbed %.2f m\n", settle,
              10 * (peak - 40.0), climb);
  // Truth figures < 8 s, < 10 % (measured 6.17 s, 1.69 %): the estimated response meets
  // them unrelaxed (measured 6.10 s, 1.52 %); the true climb is 10 m within the baro-aided
  // height drift (measured 9.74 m: bound +-0.5 m).
  EXPECT_LT(settle, 8.0);
  EXPECT_LT((peak - 40.0) / 10.0, 0.10);
  EXPECT_NEAR(climb, 10.0, 0.5);
}

TEST(EstimatedFlight, HeadingStepNinetyDegrees) {
  const Trace tr = fly("scenarios/fcs/heading_step.yaml", {"uav1.truth.heading_rad", "uav1.nav.sensors.heading_rad"});
  const auto truth = flight_test::heading_deg(tr.columns[0]);
  const auto est = flight_test::heading_deg(tr.columns[1]);
  const double peak = *std::max_element(est.begin(), est.end());
  const double settle = settling_time(tr, est, 90.0, 2.0, 5.0);
  std::printf("heading step on the estimate: settles in %.2f s, overshoot %.2f %%, truth ends at %.2f deg\n", settle,
              100 * (peak - 90.0) / 90.0, truth.back());
  EXPECT_LT(settle, 5.0);
  EXPECT_LT((peak - 90.0) / 90.0, 0.10);
  // Truth 3.51 s, 0 %; estimate 3.26 s, 0.25 %. The true heading is off by the yaw error
  // (magnetometer-aided; measured: ends at 88.99 deg): bound +-3 deg.
  EXPECT_NEAR(truth.back(), 90.0, 3.0);
}

TEST(EstimatedFlight, GroundSpeedStep) {
  const Trace tr = fly("scenarios/fcs/ground_speed_step.yaml",
                       {"uav1.truth.velocity_enu_mps.y", "uav1.truth.velocity_enu_mps.x"});
  const double settle_fwd = settling_time(tr, tr.columns[0], 5.0, 0.25, 5.0);
  std::printf("forward speed step on the estimate settles (5 %%) in %.2f s, lateral %.3f m/s\n", settle_fwd,
              tr.columns[1].back());
  EXPECT_LT(settle_fwd, 10.0);
  // Truth 2.31 s; estimate 2.29 s. Lateral: truth bound 0.1 m/s; measured 2.947 m/s on the
  // estimate (velocity error plus the 1 deg yaw error): bound 0.15 m/s.
  EXPECT_NEAR(tr.columns[1].back(), 3.0, 0.15);
}

/// Cross-track on the straight part of each leg, of the estimate (what the FCS flies,
/// fcs.status) and of the truth (the truth position against the leg), mission complete.
void check_loop(const char* name, const std::string& scenario, double max_est_rms, double max_truth_rms, double max_velocity_mps,
                double max_attitude_deg) {
  std::vector<std::string> vars = {"uav1.fms.status.state",           "uav1.truth.position_enu_m.x",
                                   "uav1.truth.position_enu_m.y", "uav1.fms.status.prev_wp_enu_m.x",
                                   "uav1.fms.status.prev_wp_enu_m.y",  "uav1.fms.status.next_wp_enu_m.x",
                                   "uav1.fms.status.next_wp_enu_m.y",  "uav1.fcs.status.cross_track_error_m",
                                   "uav1.fms.status.complete",         "uav1.nav.estimate.position_enu_m.x",
                                   "uav1.nav.estimate.position_enu_m.y"};
  vars.insert(vars.end(), kNavVars.begin(), kNavVars.end());
  const Trace tr = fly(scenario, vars);
  std::vector<double> est, truth;
  std::vector<bool> in_flight;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    const int state = static_cast<int>(tr.columns[0][i]);
    in_flight.push_back(state <= 5);  // takeoff, legs, settle: before the landing
    if (state < 1 || state > 4) continue;
    const Eigen::Vector2d a(tr.columns[3][i], tr.columns[4][i]), b(tr.columns[5][i], tr.columns[6][i]);
    const Eigen::Vector2d p_est(tr.columns[9][i], tr.columns[10][i]), p_true(tr.columns[1][i], tr.columns[2][i]);
    if ((p_est - a).norm() < 20.0 || (p_est - b).norm() < 5.0) continue;
    const Eigen::Vector2d u = (b - a).normalized();
    const auto cross = [&](const Eigen::Vector2d& p) { return u.x() * (p - a).y() - u.y() * (p - a).x(); };
    est.push_back(tr.columns[7][i]);
    truth.push_back(cross(p_true));
  }
  ASSERT_GT(est.size(), 500u);
  std::printf("%s on the estimate: cross-track RMS estimate %.3f m, truth %.3f m over %zu samples\n", name,
              rms(est), rms(truth), est.size());
  EXPECT_LT(rms(est), max_est_rms);
  EXPECT_LT(rms(truth), max_truth_rms);
  EXPECT_EQ(tr.columns[8].back(), 1.0) << "mission did not complete";
  check_nav(nav_figures(tr, 11, in_flight), name, max_velocity_mps, max_attitude_deg);
}

// Calm: on truth 0.253 m (< 0.5 m). On the estimate the estimate's cross-track jitters with
// the fixes (measured 0.56 m with the shipped GNSS budget, seed 1); the truth is off by the
// GNSS error across the legs. Velocity and attitude errors over seeds 1-6 of this flight:
// 0.05-0.30 m/s and 0.7-1.9 deg RMS (the fixes' minutes-long correlated errors and the IMU's
// unmodelled scale factors; see the navigation issue): bounds 0.35 m/s and 3 deg.
TEST(EstimatedFlight, WaypointLoopCalm) { check_loop("waypoint loop", kLoopOnEstimate, 0.75, 5.0, 0.35, 3.0); }
// Wind: on truth 0.561 m (< 1.5 m); bounds 1.5 m and 5 m, velocity and attitude as calm.
TEST(EstimatedFlight, WaypointLoopFiveMetresPerSecondWind) {
  check_loop("scenarios/waypoint_loop_wind.yaml", "scenarios/waypoint_loop_wind.yaml", 1.5, 5.0, 0.35, 3.0);
}

/// Wall following needs no GNSS across the street (the range sensor holds the distance),
/// only the velocity and attitude estimates.
void check_wall_follow(const std::string& scenario, double max_rms) {
  std::vector<std::string> vars = {"uav1.fms.status.complete", "uav1.fms.counter.blocks", "uav1.wall.measurement.range_m",
                                   "uav1.wall.measurement.valid", "uav1.fms.status.state"};
  vars.insert(vars.end(), kNavVars.begin(), kNavVars.end());
  const Trace tr = fly(scenario, vars);
  EXPECT_EQ(tr.columns[0].back(), 1.0);
  EXPECT_EQ(tr.columns[1].back(), 3.0);
  std::vector<double> err;
  std::vector<bool> in_flight;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    const int state = static_cast<int>(tr.columns[4][i]);
    in_flight.push_back(state <= 4);  // up to the stop hold, before the landing
    if (state != 2 || tr.columns[3][i] == 0.0) continue;
    if (std::abs(tr.columns[2][i] - 6.0) > 1.0) continue;
    err.push_back(tr.columns[2][i] - 6.0);
  }
  ASSERT_GT(err.size(), 300u);
  std::printf("%s on the estimate: wall distance RMS %.3f m\n", scenario.c_str(), rms(err));
  EXPECT_LT(rms(err), max_rms);
  // Attitude: the hover's 3 deg (the IMU's unmodelled scale-factor and cross-axis errors;
  // the wall-following flight measured 0.6-2.4 deg RMS over seeds 1-6).
  check_nav(nav_figures(tr, 5, in_flight), scenario.c_str(), 0.25, 3.0);
}

// On truth 0.080 / 0.083 m (< 0.3 m); on the estimate 0.107 / 0.091 m: the 0.3 m bound holds.
TEST(EstimatedFlight, WallFollowingThreeBlocks) { check_wall_follow("scenarios/wall_follow.yaml", 0.3); }
TEST(EstimatedFlight, WallFollowingInCrosswind) { check_wall_follow("scenarios/wall_follow_wind.yaml", 0.3); }

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(EstimatedFlight, SameSeedGivesByteIdenticalLogsWithOneAndTwoWorkers) {
  const fs::path dir = fs::temp_directory_path() / ("canyon_estimated_flight_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  auto run = [&](const std::string& sub, int workers, std::optional<std::uint64_t> seed) {
    sim::RunOptions o;
    o.out_dir = dir / sub;
    o.workers = workers;
    o.seed = seed;
    o.duration_s = 40.0;  // takeoff and the first leg with its corner
    auto s = flight_test::build(kLoopOnEstimate, o);
    EXPECT_EQ(s->run(), sim::RunStatus::kCompleted);
    return read_text(dir / sub / "uav1" / "navigation.csv") + read_text(dir / sub / "uav1" / "flight.csv") +
           read_text(dir / sub / "uav1" / "gnss.csv");
  };
  const std::string one = run("one", 1, std::nullopt);
  ASSERT_GT(one.size(), 100000u);
  EXPECT_EQ(run("two", 2, std::nullopt), one);
  EXPECT_NE(run("seed2", 2, 2), one) << "the seed must reach the sensors";

  // The summary carries the EKF's metrics.
  const nlohmann::json summary = nlohmann::json::parse(read_text(dir / "one" / "summary.json"));
  for (const char* key : {"uav1.nav.rms_position_error_m", "uav1.nav.rms_velocity_error_mps", "uav1.nav.rms_attitude_error_deg",
                          "uav1.nav.mean_nees_position", "uav1.nav.mean_nees_velocity", "uav1.nav.mean_nees_attitude",
                          "uav1.nav.rejected_updates", "uav1.nav.max_gnss_outage_s", "uav1.gps.gnss_horizontal_error_rms_m"}) {
    EXPECT_TRUE(summary["metrics"].contains(key)) << key;
  }
  EXPECT_LT(summary["metrics"]["uav1.nav.max_gnss_outage_s"].get<double>(), 0.5);  // a fix every 0.2 s accepted
  fs::remove_all(dir);
}

}  // namespace
}  // namespace canyon
