/// The hover-thrust estimator alone, on synthetic flights: a vehicle of known mass and a
/// throttle-to-thrust map constructed here, so the hover throttle the filter must find is
/// known independently (m g / thrust-per-throttle), not from the filter's own model.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "canyon/gnc/fcs/hover_thrust_estimator.hpp"

namespace canyon::gnc {
namespace {

constexpr double kG = 9.80665;

/// A vehicle whose collective throttle u in [0, 1] gives thrust T = kMaxThrustN * u (the map),
/// flying a climb / descend profile of throttles around hover; the accelerometer-derived
/// vertical acceleration has white noise of `noise_mps2`.
struct SyntheticFlight {
  double mass_kg = 9.0;
  double noise_mps2 = 0.5;
  static constexpr double kMaxThrustN = 160.0;
  double hover_throttle() const { return mass_kg * kG / kMaxThrustN; }  // the oracle
  double accel_up(double throttle) const { return kMaxThrustN * throttle / mass_kg - kG; }
};

HoverThrustEstimatorState fly(const SyntheticFlight& f, double prior, double seconds, const HoverThrustEstimatorParams& p,
                              int* rejected = nullptr, double outlier_mps2 = 0.0) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, f.noise_mps2);
  HoverThrustEstimatorState x = initial_hover_thrust_state(prior, p);
  const double dt = 0.01;
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    const double t = k * dt;
    // Throttle about hover: +-8 % square wave of period 4 s (climb, descend).
    const double u = f.hover_throttle() * (1.0 + 0.08 * (std::fmod(t, 4.0) < 2.0 ? 1.0 : -1.0));
    double a = f.accel_up(u) + noise(rng);
    if (outlier_mps2 != 0.0 && k % 100 == 50) a += outlier_mps2;  // a bump once a second
    const HoverThrustStep step = update_hover_thrust(x, {u, a}, p, dt);
    if (rejected != nullptr && step.status == HoverThrustUpdate::kRejected) ++*rejected;
    x = step.state;
  }
  return x;
}

HoverThrustEstimatorParams params() {
  HoverThrustEstimatorParams p;
  p.initial_std = 0.2;  // in throttle: the prior may be 40 % off
  p.process_noise_per_sqrt_s = 0.005;
  p.accel_noise_mps2 = 0.5;
  p.min_hover_thrust = 0.05;
  p.max_hover_thrust = 1.0;
  return p;
}

TEST(HoverThrustEstimator, ConvergesToTheHoverThrottleOfTheThrustMap) {
  for (const double mass : {6.0, 9.0, 13.0}) {
    SyntheticFlight f;
    f.mass_kg = mass;
    const double prior = 9.0 * kG / SyntheticFlight::kMaxThrustN;  // believes 9 kg
    const HoverThrustEstimatorState x = fly(f, prior, 20.0, params());
    EXPECT_NEAR(x.hover_thrust, f.hover_throttle(), 0.01 * f.hover_throttle()) << mass << " kg";
    EXPECT_LT(std::sqrt(x.variance), 0.01) << "confident after 20 s";
    EXPECT_LT(std::abs(x.hover_thrust - f.hover_throttle()), 3.0 * std::sqrt(x.variance) + 1e-3)
        << "error within the filter's own 3 sigma";
  }
}

TEST(HoverThrustEstimator, GatesOutOutliersWithoutLosingTheEstimate) {
  SyntheticFlight f;
  f.mass_kg = 12.0;
  int rejected = 0;
  const HoverThrustEstimatorState x = fly(f, 9.0 * kG / SyntheticFlight::kMaxThrustN, 20.0, params(), &rejected, 30.0);
  EXPECT_GE(rejected, 15) << "the 30 m/s^2 bumps were refused";
  EXPECT_NEAR(x.hover_thrust, f.hover_throttle(), 0.01 * f.hover_throttle());
}

TEST(HoverThrustEstimator, RecoversWhenTheHoverThrustJumps) {
  // Converged on 12 kg, then 4 kg drop off: the innovations are gated out at first
  // (confident filter), and after recovery_s the variance is raised and it follows.
  SyntheticFlight heavy;
  heavy.mass_kg = 12.0;
  HoverThrustEstimatorParams p = params();
  HoverThrustEstimatorState x = fly(heavy, heavy.hover_throttle(), 10.0, p);
  SyntheticFlight light;
  light.mass_kg = 8.0;
  const double u = heavy.hover_throttle();  // the controller still commands the old hover
  bool recovered = false;
  for (int k = 0; k < 300; ++k) {
    const HoverThrustStep step = update_hover_thrust(x, {u, light.accel_up(u)}, p, 0.01);
    recovered |= step.status == HoverThrustUpdate::kRecovered;
    x = step.state;
  }
  EXPECT_TRUE(recovered);
  EXPECT_NEAR(x.hover_thrust, light.hover_throttle(), 0.02 * light.hover_throttle());
}

// Negative controls: with no information (hovering exactly at the prior) the estimate stays
// at the prior and only its variance moves; a wrong oracle would not be met.
TEST(HoverThrustEstimator, NegativeControlPriorKeptWithoutInformationAndWrongMassNotMet) {
  SyntheticFlight f;
  f.mass_kg = 9.0;
  f.noise_mps2 = 0.0;
  HoverThrustEstimatorParams p = params();
  HoverThrustEstimatorState x = initial_hover_thrust_state(f.hover_throttle(), p);
  for (int k = 0; k < 1000; ++k) {
    x = update_hover_thrust(x, {f.hover_throttle(), 0.0}, p, 0.01).state;
  }
  EXPECT_DOUBLE_EQ(x.hover_thrust, f.hover_throttle());

  SyntheticFlight g;
  g.mass_kg = 13.0;
  const HoverThrustEstimatorState y = fly(g, 9.0 * kG / SyntheticFlight::kMaxThrustN, 20.0, p);
  EXPECT_GT(std::abs(y.hover_thrust - 9.0 * kG / SyntheticFlight::kMaxThrustN), 0.2)
      << "the estimate left a prior that was 44 % light";
}

}  // namespace
}  // namespace canyon::gnc
