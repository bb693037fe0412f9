#pragma once
/// Hover-thrust estimator: a one-state Kalman filter on the collective that holds the
/// vehicle in hover, from the commanded collective and the measured vertical acceleration
/// (in the spirit of PX4's mc_hover_thrust_estimator; own formulation below). It lets the
/// flight control system fly a vehicle whose true mass it does not know (payload set on
/// the plant only, or dropped in flight): the collective feed-forward uses the estimate.
///
/// Units: the collective `u` and the hover thrust `h` share one unit, any unit in which
/// thrust is proportional to the command (the FCS uses the collective's vertical
/// component divided by its nominal weight, so `h` is 1 at the nominal mass and 1.55 with
/// 55 % more; a test uses the throttle of a linear throttle-to-thrust map).
///
/// Inputs (per step):  u      vertical collective command, [unit]
///                     a_up   measured vertical (up) acceleration, m/s^2, inertial
///                     dt     time since the last step, s
/// Output / state:     h      hover thrust estimate, [unit]; P its variance, [unit]^2;
///                     rejected_s, how long innovations have been gated out in a row
/// Parameters:         HoverThrustEstimatorParams (noises, gate, recovery, bounds)
///
/// Model:   h_k = h_{k-1} + w,  w ~ N(0, q^2 dt)                     (random walk)
///          a_up = g (u / h - 1) + v,  v ~ N(0, r^2)                 (thrust ∝ u, mass m = h g / k)
/// Linearized measurement: H = d a_up / d h = -g u / h^2.
/// Update:  y = a_up - g (u/h - 1);  S = H^2 P + r^2;  K = P H / S;
///          h += K y;  P = (1 - K H) P   (accepted when y^2 <= gate^2 S).
/// Recovery: innovations gated out for longer than `recovery_s` mean the hover thrust
///   jumped (a payload dropped): P is raised back to the initial variance, so the next
///   measurements pull the estimate to the new value instead of being refused forever.
/// Run it only in flight: on the ground the measured acceleration is zero whatever the
/// collective (the ground carries the weight), which would drag the estimate down.

#include <cstdint>

namespace canyon::gnc {

struct HoverThrustEstimatorParams {
  double gravity_mps2 = 9.80665;
  double initial_std = 0.3;                 ///< std of the first estimate, [unit]
  double process_noise_per_sqrt_s = 0.02;   ///< q: random-walk std growth, [unit]/sqrt(s)
  double accel_noise_mps2 = 1.0;            ///< r: std of the measured acceleration, m/s^2
  double gate_sigma = 3.0;                  ///< innovation gate, in innovation std
  double recovery_s = 1.0;                  ///< gated out this long in a row -> P reset
  double min_hover_thrust = 0.1;            ///< bounds of the estimate, [unit] (> 0)
  double max_hover_thrust = 10.0;
};

struct HoverThrustEstimatorState {
  double hover_thrust = 1.0;  ///< h, [unit]
  double variance = 0.09;     ///< P, [unit]^2
  double rejected_s = 0.0;    ///< time innovations have been gated out in a row, s
};

struct HoverThrustMeasurement {
  double collective = 0.0;      ///< u: vertical collective command, [unit]
  double accel_up_mps2 = 0.0;   ///< a_up: measured vertical acceleration, m/s^2
};

enum class HoverThrustUpdate : std::uint8_t {
  kAccepted,   ///< the measurement was fused
  kRejected,   ///< gated out (|y| > gate sigma)
  kRecovered,  ///< gated out for recovery_s: variance raised, then fused
};

struct HoverThrustStep {
  HoverThrustEstimatorState state;
  HoverThrustUpdate status = HoverThrustUpdate::kAccepted;
  double innovation_mps2 = 0.0;           ///< y
  double innovation_variance = 0.0;       ///< S, (m/s^2)^2
  double test_ratio = 0.0;                ///< y^2 / (gate^2 S); > 1 is gated out
};

/// The state to start from: the nominal hover thrust with the initial variance.
[[nodiscard]] HoverThrustEstimatorState initial_hover_thrust_state(double nominal_hover_thrust,
                                                                   const HoverThrustEstimatorParams& p);

/// One predict + update step (model above). Precondition: dt_s > 0, p's bounds > 0.
[[nodiscard]] HoverThrustStep update_hover_thrust(const HoverThrustEstimatorState& x,
                                                  const HoverThrustMeasurement& z,
                                                  const HoverThrustEstimatorParams& p, double dt_s);

}  // namespace canyon::gnc
