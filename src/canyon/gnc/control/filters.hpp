#pragma once
/// Discrete filters and limiters for the flight control system (seed Fig. 9: command
/// limiter -> second-order reference filter -> PID -> output limiter; stick paths with
/// first-order filters). Plain value types: state inside, no allocation, exact
/// discretizations where they exist.

#include <algorithm>
#include <cmath>

namespace canyon::gnc {

/// First-order low-pass y' = (x - y)/tau, discretized exactly for a held input.
class FirstOrderFilter {
 public:
  FirstOrderFilter() = default;
  FirstOrderFilter(double time_constant_s, double dt_s) { configure(time_constant_s, dt_s); }
  void configure(double time_constant_s, double dt_s) {
    alpha_ = time_constant_s > 0.0 ? 1.0 - std::exp(-dt_s / time_constant_s) : 1.0;
  }
  void reset(double value) { y_ = value; }
  double update(double x) {
    y_ += alpha_ * (x - y_);
    return y_;
  }
  double value() const { return y_; }

 private:
  double alpha_ = 1.0;
  double y_ = 0.0;
};

/// Rate limiter: the output moves toward the input by at most rate * dt per step.
class RateLimiter {
 public:
  RateLimiter() = default;
  RateLimiter(double max_rate_per_s, double dt_s) : step_(max_rate_per_s * dt_s) {}
  /// Changes the rate, keeping the output (a live retune).
  void set_rate(double max_rate_per_s, double dt_s) { step_ = max_rate_per_s * dt_s; }
  void reset(double value) { y_ = value; }
  double update(double x) {
    y_ += std::clamp(x - y_, -step_, step_);
    return y_;
  }
  double value() const { return y_; }

 private:
  double step_ = 1e300;
  double y_ = 0.0;
};

/// Second-order reference model (seed Fig. 9 "Ref Filter (2nd order)"): turns a step
/// command into a smooth reference with value, rate and acceleration, with natural
/// frequency wn, damping zeta and optional rate and acceleration limits. Integrated with
/// semi-implicit Euler at the control rate (stable for wn dt < 2).
class ReferenceFilter2 {
 public:
  struct Params {
    double natural_frequency_radps = 2.0;
    double damping = 1.0;
    double max_rate = 1e300;   ///< per second
    double max_accel = 1e300;  ///< per second^2
  };
  ReferenceFilter2() = default;
  ReferenceFilter2(const Params& p, double dt_s) : p_(p), dt_(dt_s) {}
  void configure(const Params& p, double dt_s) {
    p_ = p;
    dt_ = dt_s;
  }
  void reset(double value, double rate = 0.0) {
    x_ = value;
    v_ = rate;
    a_ = 0.0;
  }
  /// Advances one step toward `command`; `wrap` > 0 makes the error periodic (angles).
  double update(double command, double wrap = 0.0) {
    double error = command - x_;
    if (wrap > 0.0) error = std::remainder(error, wrap);
    const double wn = p_.natural_frequency_radps;
    a_ = std::clamp(wn * wn * error - 2.0 * p_.damping * wn * v_, -p_.max_accel, p_.max_accel);
    v_ = std::clamp(v_ + a_ * dt_, -p_.max_rate, p_.max_rate);
    x_ += v_ * dt_;
    if (wrap > 0.0) x_ = std::remainder(x_, wrap);
    return x_;
  }
  double value() const { return x_; }
  double rate() const { return v_; }
  double accel() const { return a_; }

 private:
  Params p_;
  double dt_ = 0.01;
  double x_ = 0.0, v_ = 0.0, a_ = 0.0;
};

/// PID with derivative on measurement (no kick on setpoint steps), optional feed-forward,
/// output limits and conditional-integration anti-windup (the integrator holds while the
/// output is saturated in the direction the error would push it).
class Pid {
 public:
  struct Params {
    double kp = 0.0, ki = 0.0, kd = 0.0;
    double output_min = -1e300, output_max = 1e300;
    double integrator_limit = 1e300;        ///< |ki * integral| bound
    double derivative_filter_tau_s = 0.0;   ///< low-pass on the derivative term
  };
  Pid() = default;
  Pid(const Params& p, double dt_s) { configure(p, dt_s); }
  void configure(const Params& p, double dt_s) {
    p_ = p;
    dt_ = dt_s;
    d_filter_.configure(p.derivative_filter_tau_s, dt_s);
  }
  /// New gains and limits between steps (a live retune): the integrator keeps its
  /// output ki * integral (bumpless when ki changes), clamped to the new limit; the
  /// derivative history carries over.
  void retune(const Params& p) {
    const double held = integral_output();
    p_ = p;
    d_filter_.configure(p.derivative_filter_tau_s, dt_);
    const double bounded = std::clamp(held, -p_.integrator_limit, p_.integrator_limit);
    integral_ = p_.ki != 0.0 ? bounded / p_.ki : 0.0;
  }
  void reset(double integral_output = 0.0) {
    integral_ = p_.ki != 0.0 ? integral_output / p_.ki : 0.0;
    first_ = true;
  }
  /// error = reference - measurement; `measurement_rate` when the caller has it (e.g. a
  /// gyro for an attitude loop), else the derivative is differenced from the measurement.
  double update(double error, double measurement, double feed_forward = 0.0,
                const double* measurement_rate = nullptr) {
    double rate = 0.0;
    if (measurement_rate != nullptr) {
      rate = *measurement_rate;
    } else if (!first_) {
      rate = (measurement - last_measurement_) / dt_;
    }
    first_ = false;
    last_measurement_ = measurement;
    const double d = -p_.kd * d_filter_.update(rate);
    const double unsaturated = p_.kp * error + p_.ki * integral_ + d + feed_forward;
    const double out = std::clamp(unsaturated, p_.output_min, p_.output_max);
    // Integrate only when that does not drive further into saturation.
    const bool saturated_high = unsaturated > p_.output_max && error > 0.0;
    const bool saturated_low = unsaturated < p_.output_min && error < 0.0;
    if (p_.ki != 0.0 && !saturated_high && !saturated_low) {
      integral_ += error * dt_;
      const double bound = p_.integrator_limit / std::abs(p_.ki);
      integral_ = std::clamp(integral_, -bound, bound);
    }
    last_output_ = out;
    return out;
  }
  double integral_output() const { return p_.ki * integral_; }
  double output() const { return last_output_; }
  const Params& params() const { return p_; }

 private:
  Params p_;
  double dt_ = 0.01;
  double integral_ = 0.0;
  double last_measurement_ = 0.0;
  double last_output_ = 0.0;
  bool first_ = true;
  FirstOrderFilter d_filter_;
};

}  // namespace canyon::gnc
