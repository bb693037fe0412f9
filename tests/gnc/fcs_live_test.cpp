/// The FCS with live parameters and a mass it does not know: gains written through the
/// registry between steps change the flight from that step on; the hover-thrust estimate
/// holds altitude at -30 % and +55 % of the nominal mass; a vehicle too heavy for the
/// nominal feed-forward still takes off. Inline scenarios, modules named explicitly.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/input_error.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "canyon/runtime/module_factory.hpp"
#include "canyon/sim/simulation.hpp"

namespace canyon {
namespace {

using ::testing::HasSubstr;

// S1000: airframe 6.36 kg + 1.0 kg payload in the vehicle file = 7.36 kg nominal.
constexpr double kNominalKg = 7.36;

std::string hover_scenario(double start_z_m, double plant_payload_kg, double fcs_payload_kg,
                           bool estimate = true, double duration_s = 40.0) {
  return R"(
scenario: {name: fcs_live, duration_s: )" + std::to_string(duration_s) + R"(, seed: 3}
rate_groups: {flight: {rate_hz: 100}}
modules:
  uav1:
    type: multicopter_plant
    rate_group: flight
    params:
      vehicle_file: data/vehicles/dji_s1000.yaml
      initial: {position_enu_m: [0.0, 0.0, )" + std::to_string(start_z_m) + R"(], rotor_speed: )" +
         (start_z_m > 1.0 ? "hover" : "0") + R"(}
  sensors1: {type: truth_sensor_facade, rate_group: flight}
  fcs:
    type: flight_control_system
    rate_group: flight
    params:
      vehicle_file: data/vehicles/dji_s1000.yaml
      payload_kg: )" + std::to_string(fcs_payload_kg) + R"(
      hover_thrust: {enabled: )" + (estimate ? "true" : "false") + R"(}
  panel:
    type: autopilot_panel
    rate_group: flight
    params:
      modes: {lat: LATMODE_GNDSPDHOLD, lon: LONMODE_GNDSPDHOLD, hdg: HDGMODE_HDG_CMD, thr: THRMODE_ALT_AGL_HOLD}
      targets: {heading_deg: 0.0, altitude_m: 10.0, forward_speed_mps: 0.0, lateral_speed_mps: 0.0}
connections:
  sensors1.truth: uav1.truth
  fcs.sensors: sensors1.sensors
  fcs.autopilot: panel.autopilot
  uav1.actuators: fcs.actuators
set: {uav1.payload_kg: )" + std::to_string(plant_payload_kg) + R"(}
)";
}

std::unique_ptr<sim::Simulation> build(const std::string& yaml) {
  static runtime::ModuleFactory factory = [] {
    runtime::ModuleFactory f;
    sim::register_builtin_modules(f);
    return f;
  }();
  sim::RunOptions o;
  o.write_outputs = false;
  return sim::Simulation::from_string(yaml, "fcs_live_test.yaml", o, factory);
}

double read(sim::Simulation& s, const std::string& path) { return s.scheduler().registry().find(path)->read(); }

/// Altitudes (truth, every step) of a flight; `at_s`/`write` applied between steps.
std::vector<double> altitudes(sim::Simulation& s, double until_s, double at_s = -1.0,
                              const std::function<void()>& write = {}) {
  std::vector<double> z;
  bool written = false;
  while (s.scheduler().time_s() < until_s - 1e-9) {
    if (!written && at_s >= 0.0 && s.scheduler().time_s() >= at_s - 1e-9) {
      write();
      written = true;
    }
    s.step();
    z.push_back(read(s, "uav1.truth.position_enu_m.z"));
  }
  return z;
}

TEST(FcsLive, GainWrittenMidRunChangesTheResponseFromThatStep) {
  // 1 kg more on the plant than the FCS knows: a sag the altitude loop recovers from.
  for (const char* gain : {"fcs.gains.altitude.kp"}) {
    auto a = build(hover_scenario(10.0, 2.0, 1.0, true, 8.0));
    auto b = build(hover_scenario(10.0, 2.0, 1.0, true, 8.0));
    const double write_at_s = 1.0;
    const std::vector<double> za = altitudes(*a, 8.0);
    const double value = 6.0;  // 3x the S1000 tuning
    const std::vector<double> zb =
        altitudes(*b, 8.0, write_at_s, [&] { b->scheduler().registry().write(gain, value); });
    ASSERT_EQ(za.size(), zb.size());
    const auto k_write = static_cast<std::size_t>(std::lround(write_at_s * 100.0));
    for (std::size_t k = 0; k < k_write; ++k) ASSERT_EQ(za[k], zb[k]) << gain << " step " << k << " before the write";
    double max_diff = 0.0;
    for (std::size_t k = k_write; k < za.size(); ++k) max_diff = std::max(max_diff, std::abs(za[k] - zb[k]));
    EXPECT_GT(max_diff, 1e-2) << gain << ": a 3x altitude kp visibly changes the recovery";
    std::printf("FcsLive: %s written at %.1f s: max altitude difference after it %.2e m\n", gain, write_at_s, max_diff);
  }
}

TEST(FcsLive, NegativeControlIdenticalRunsWithoutAWriteStayIdentical) {
  auto a = build(hover_scenario(10.0, 2.0, 1.0, true, 4.0));
  auto b = build(hover_scenario(10.0, 2.0, 1.0, true, 4.0));
  EXPECT_EQ(altitudes(*a, 4.0), altitudes(*b, 4.0));
}

TEST(FcsLive, InitOnlyFcsParameterIsRefusedMidRunWithTheMessage) {
  auto s = build(hover_scenario(10.0, 1.0, 1.0, true, 2.0));
  s->scheduler().registry().write("fcs.max_rotor_thrust_N", 30.0);  // before the run: fine
  s->step();
  const std::string msg =
      canyon::test::input_error_message([&] { s->scheduler().registry().write("fcs.max_rotor_thrust_N", 35.0); });
  EXPECT_THAT(msg, HasSubstr("'fcs.max_rotor_thrust_N'"));
  EXPECT_THAT(msg, HasSubstr("only at initialisation"));
  s->scheduler().registry().write("fcs.payload_kg", 2.0);  // kReconfigure: accepted
  EXPECT_DOUBLE_EQ(read(*s, "fcs.mass.hover_thrust"), 1.0) << "a new nominal restarts the estimate";
}

struct HoverFigures {
  double max_error_after_10s_m = 0.0;  ///< |z - 10| over 10..40 s
  double max_error_m = 0.0;            ///< over the whole flight
  double hover_estimate = 0.0;         ///< at the end
};

HoverFigures hover(double true_over_nominal, bool estimate) {
  // true = nominal * ratio: a heavier plant by payload on the plant, a lighter one by a
  // heavier belief in the FCS.
  const double plant_payload = true_over_nominal >= 1.0 ? 1.0 + kNominalKg * (true_over_nominal - 1.0) : 1.0;
  const double fcs_payload = true_over_nominal >= 1.0 ? 1.0 : 1.0 + kNominalKg * (1.0 / true_over_nominal - 1.0);
  auto s = build(hover_scenario(10.0, plant_payload, fcs_payload, estimate));
  HoverFigures f;
  while (s->scheduler().time_s() < 40.0 - 1e-9) {
    s->step();
    const double err = std::abs(read(*s, "uav1.truth.position_enu_m.z") - 10.0);
    f.max_error_m = std::max(f.max_error_m, err);
    if (s->scheduler().time_s() >= 10.0) f.max_error_after_10s_m = std::max(f.max_error_after_10s_m, err);
  }
  f.hover_estimate = read(*s, "fcs.mass.hover_thrust");
  return f;
}

// Bounds: after 10 s (the estimator has converged and the integrators unwound) the hover
// must be as good as the nominal hover spec of docs/fcs.md (0.2 m). The transient bound
// (1.5 m at +55 %) is what a 55 % weight step does to the altitude loop within the
// estimator's first second; at the nominal mass there is no transient (< 0.05 m).
TEST(FcsLive, HoverHoldsAltitudeAtNominalMinus30AndPlus55PercentMass) {
  for (const double ratio : {1.0, 0.7, 1.55}) {
    const HoverFigures f = hover(ratio, true);
    std::printf("FcsLive: true/nominal mass %.2f: max |dz| %.3f m overall, %.4f m after 10 s, hover estimate %.3f\n",
                ratio, f.max_error_m, f.max_error_after_10s_m, f.hover_estimate);
    EXPECT_LT(f.max_error_after_10s_m, 0.2) << ratio;
    EXPECT_LT(f.max_error_m, ratio == 1.0 ? 0.05 : 1.5) << ratio;
    EXPECT_NEAR(f.hover_estimate, ratio, 0.05 * ratio) << "the estimate finds the true mass";
  }
}

TEST(FcsLive, NegativeControlWithoutTheEstimateThe55PercentHeavierVehicleCannotHold) {
  const HoverFigures f = hover(1.55, false);
  std::printf("FcsLive: without the estimate, +55 %%: max |dz| %.3f m after 10 s\n", f.max_error_after_10s_m);
  EXPECT_GT(f.max_error_after_10s_m, 1.0);
}

TEST(FcsLive, HeavyVehicleTakesOffFromTheGround) {
  auto s = build(hover_scenario(0.5, 1.0 + 0.55 * kNominalKg, 1.0, true, 30.0));
  s->step();
  EXPECT_EQ(read(*s, "fcs.mass.landed"), 1.0);
  while (s->scheduler().time_s() < 30.0 - 1e-9) s->step();
  EXPECT_EQ(read(*s, "fcs.mass.landed"), 0.0);
  EXPECT_NEAR(read(*s, "uav1.truth.position_enu_m.z"), 10.0, 0.2);
  EXPECT_NEAR(read(*s, "fcs.mass.hover_thrust"), 1.55, 0.08);
}

}  // namespace
}  // namespace canyon
