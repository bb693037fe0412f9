#include "canyon/gnc/fcs/hover_thrust_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace canyon::gnc {

HoverThrustEstimatorState initial_hover_thrust_state(double nominal_hover_thrust,
                                                     const HoverThrustEstimatorParams& p) {
  return {std::clamp(nominal_hover_thrust, p.min_hover_thrust, p.max_hover_thrust),
          p.initial_std * p.initial_std, 0.0};
}

HoverThrustStep update_hover_thrust(const HoverThrustEstimatorState& x, const HoverThrustMeasurement& z,
                                    const HoverThrustEstimatorParams& p, double dt_s) {
  HoverThrustStep out;
  out.state = x;
  HoverThrustEstimatorState& s = out.state;
  // Predict: random walk.
  s.variance += p.process_noise_per_sqrt_s * p.process_noise_per_sqrt_s * dt_s;

  const double g = p.gravity_mps2;
  const double r2 = p.accel_noise_mps2 * p.accel_noise_mps2;
  auto innovate = [&] {
    const double h = s.hover_thrust;
    const double jacobian = -g * z.collective / (h * h);
    out.innovation_mps2 = z.accel_up_mps2 - g * (z.collective / h - 1.0);
    out.innovation_variance = jacobian * jacobian * s.variance + r2;
    out.test_ratio = out.innovation_mps2 * out.innovation_mps2 /
                     (p.gate_sigma * p.gate_sigma * out.innovation_variance);
    return jacobian;
  };
  double jacobian = innovate();
  out.status = HoverThrustUpdate::kAccepted;
  if (out.test_ratio > 1.0) {
    s.rejected_s += dt_s;
    if (s.rejected_s < p.recovery_s) {
      out.status = HoverThrustUpdate::kRejected;
      return out;
    }
    // Persistently refused: the hover thrust itself moved. Forget the confidence.
    s.variance = std::max(s.variance, p.initial_std * p.initial_std);
    jacobian = innovate();
    out.status = HoverThrustUpdate::kRecovered;
  }
  s.rejected_s = 0.0;
  const double gain = s.variance * jacobian / out.innovation_variance;
  s.hover_thrust = std::clamp(s.hover_thrust + gain * out.innovation_mps2, p.min_hover_thrust, p.max_hover_thrust);
  s.variance = std::max((1.0 - gain * jacobian) * s.variance, 0.0);
  return out;
}

}  // namespace canyon::gnc
