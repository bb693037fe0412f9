// The sensor modules in a whole scenario (S1000 hover, inline YAML): each in its own rate
// group, reading the plant's truth; same seed => identical samples, and two IMUs with the
// same preset but different names draw from different streams.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "canyon/core/frames.hpp"
#include "canyon/sim/simulation.hpp"

namespace canyon {
namespace {

runtime::ModuleFactory& factory() {
  static runtime::ModuleFactory f = [] {
    runtime::ModuleFactory made;
    sim::register_builtin_modules(made);
    return made;
  }();
  return f;
}

constexpr const char* kScenario = R"(
include:
  - fragments/desktop_sim.yaml
  - fragments/s1000_vehicle.yaml
  - fragments/s1000_flight_system.yaml
scenario: {name: sensors_hover, duration_s: 2.0}
rate_groups:
  imu: {rate_hz: 200}
  slow: {rate_hz: 50, offset_ticks: 1}
vehicles:
  uav1: {template: s1000, position_enu_m: [0.0, 0.0, 30.0]}
templates:
  s1000:
    modules:
      panel:
        type: autopilot_panel
        rate_group: flight
        params:
          modes: {lat: LATMODE_GNDSPDHOLD, lon: LONMODE_GNDSPDHOLD, hdg: HDGMODE_HDG_CMD, thr: THRMODE_ALT_AGL_HOLD}
          targets: {heading_deg: 0.0, altitude_m: 30.0, forward_speed_mps: 0.0, lateral_speed_mps: 0.0}
      imu:
        type: imu
        rate_group: imu
        params: {preset: data/sensors/imu/icm20602.yaml, position_flu_m: [0.1, 0.0, 0.05]}
      imu2:
        type: imu
        rate_group: imu
        params: {preset: data/sensors/imu/icm20602.yaml}
      baro:
        type: barometer
        rate_group: slow
        params: {preset: data/sensors/baro/ms5611.yaml}
      mag:
        type: magnetometer
        rate_group: slow
        params: {noise_sigma_uT: 0.3}
      battery:
        type: battery_monitor
        rate_group: slow
        params: {voltage: {noise_sigma_V: 0.01}, current: {noise_sigma_A: 0.1}}
      esc:
        type: motor_telemetry
        rate_group: flight
        params: {motors: 8, speed: {noise_sigma_rpm: 5}}
    connections:
      fcs.autopilot: panel.autopilot
      imu.truth: self.truth
      imu2.truth: self.truth
      baro.truth: self.truth
      mag.truth: self.truth
      battery.truth: self.truth
      esc.truth: self.truth
)";

std::unique_ptr<sim::Simulation> build(std::optional<std::uint64_t> seed = std::nullopt,
                                       std::vector<std::string> sets = {}) {
  sim::RunOptions options;
  options.write_outputs = false;
  options.seed = seed;
  options.sets = std::move(sets);
  return sim::Simulation::from_string(kScenario, "scenarios/inline_sensors.yaml", options,
                                      factory());
}

double read(sim::Simulation& s, const std::string& path) {
  const runtime::Variable* v = s.scheduler().registry().find(path);
  if (v == nullptr) {
    ADD_FAILURE() << "no variable " << path;
    return NAN;
  }
  return v->read();
}

const std::vector<std::string> kOutputs = {"uav1.imu.measurement.specific_force_mps2.z",
                                           "uav1.imu.measurement.angular_rate_radps.x",
                                           "uav1.imu2.measurement.specific_force_mps2.z",
                                           "uav1.baro.measurement.pressure_altitude_m",
                                           "uav1.mag.measurement.field_T.z",
                                           "uav1.battery.measurement.current_A",
                                           "uav1.esc.measurement.speed_radps[0]"};

std::vector<double> record(std::uint64_t seed) {
  auto s = build(seed);
  std::vector<double> v;
  for (int k = 0; k < 2000; ++k) {
    s->step();
    if (k % 20 == 19) {
      for (const auto& path : kOutputs) v.push_back(read(*s, path));
    }
  }
  return v;
}

TEST(SensorScenario, SensorsFollowTheHoveringVehicle) {
  auto s = build();
  for (int k = 0; k < 2000; ++k) s->step();
  for (const char* m : {"uav1.imu", "uav1.imu2", "uav1.baro", "uav1.mag", "uav1.battery", "uav1.esc"}) {
    EXPECT_EQ(read(*s, std::string(m) + ".measurement.valid"), 1.0) << m;
  }
  // Hover: the accelerometer reads about +g along body z (the ICM-20602's turn-on bias is
  // 25 mg 1-sigma, noise 100 ug/sqrt(Hz): 0.1 g is over 4 sigma).
  EXPECT_NEAR(read(*s, "uav1.imu.measurement.specific_force_mps2.z"), 9.81, 1.0);
  // The barometer's pressure altitude: 30 m plus the MS5611's 1.5 mbar turn-on offset
  // (1 sigma, 12.5 m at sea level): within 4 sigma.
  EXPECT_NEAR(read(*s, "uav1.baro.measurement.pressure_altitude_m"),
              read(*s, "uav1.truth.altitude_msl_m"), 50.0);
  EXPECT_GT(read(*s, "uav1.battery.measurement.current_A"), 1.0);
  EXPECT_NEAR(read(*s, "uav1.esc.measurement.speed_radps[0]"),
              read(*s, "uav1.truth.rotor_speed_radps[0]"), 5.0);
  // The magnetometer's default field (IGRF-13 dipole at the scenario origin) is tens of uT.
  const double bz = read(*s, "uav1.mag.measurement.field_T.z");
  EXPECT_GT(std::abs(bz), 10e-6);
  EXPECT_LT(std::abs(bz), 70e-6);
}

// truth.angular_acceleration_flu_radps2 (the IMU's lever-arm input) is the derivative of
// the published body rate: the plant's 10 ms steps agree with the trapezoidal difference
// (w_k+1 - w_k) / dt = (a_k + a_k+1) / 2 + O(dt^2), here while the controller damps an
// initial tumble.
TEST(SensorScenario, TruthAngularAccelerationIsTheRateDerivative) {
  auto s = build(std::nullopt, {"vehicles.uav1.modules.self.params.initial.body_rate_dps=[20.0, -10.0, 30.0]"});
  const char* axis[] = {"x", "y", "z"};
  double max_a = 0.0, max_err = 0.0;
  s->step();
  Vec3 w0, a0;
  for (int i = 0; i < 3; ++i) {
    w0[i] = read(*s, std::string("uav1.truth.body_rate_flu_radps.") + axis[i]);
    a0[i] = read(*s, std::string("uav1.truth.angular_acceleration_flu_radps2.") + axis[i]);
  }
  for (int step = 0; step < 50; ++step) {
    for (int k = 0; k < 10; ++k) s->step();  // one 100 Hz plant step
    Vec3 w1, a1;
    for (int i = 0; i < 3; ++i) {
      w1[i] = read(*s, std::string("uav1.truth.body_rate_flu_radps.") + axis[i]);
      a1[i] = read(*s, std::string("uav1.truth.angular_acceleration_flu_radps2.") + axis[i]);
    }
    // The published a is evaluated with the inputs held over the step just taken, so it
    // jumps where the commands jump (the first steps, as the controller takes over).
    if (step >= 3)
      max_err = std::max(max_err, ((w1 - w0) / 0.01 - 0.5 * (a0 + a1)).cwiseAbs().maxCoeff());
    max_a = std::max(max_a, a1.cwiseAbs().maxCoeff());
    w0 = w1;
    a0 = a1;
  }
  EXPECT_GT(max_a, 0.1);  // the controller does work
  EXPECT_LT(max_err, 0.02 * max_a) << "max |a| " << max_a;
  RecordProperty("max_angular_acceleration", std::to_string(max_a));
  RecordProperty("max_trapezoid_error", std::to_string(max_err));
}

TEST(SensorScenario, SameSeedSameSamplesNamesSeparateStreams) {
  const auto a = record(3), b = record(3);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
  // imu and imu2 share a preset and a lever arm along x only (no z change at zero rates)
  // but not a stream.
  int same = 0, samples = 0;
  for (std::size_t i = 0; i < a.size(); i += kOutputs.size()) {
    same += a[i] == a[i + 2] ? 1 : 0;
    ++samples;
  }
  EXPECT_LT(same, samples / 10);
  const auto c = record(4);
  EXPECT_NE(a, c);
}

}  // namespace
}  // namespace canyon
