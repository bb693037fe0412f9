#include "canyon/gnc/fcs/flight_control.hpp"

#include <cmath>

#include "canyon/core/frames.hpp"

namespace canyon::gnc {

namespace {

constexpr double kTwoPi = 2.0 * M_PI;

Pid::Params pid_params(const AxisGains& g, double out_limit) {
  Pid::Params p;
  p.kp = g.kp;
  p.ki = g.ki;
  p.kd = g.kd;
  p.output_min = -out_limit;
  p.output_max = out_limit;
  p.integrator_limit = g.integrator_limit;
  return p;
}

ReferenceFilter2::Params ref_params(const AxisGains& g, double max_rate = 1e300, double max_accel = 1e300) {
  return {g.ref_natural_frequency_radps, g.ref_damping, max_rate, max_accel};
}

double heading_error(double target, double current) { return std::remainder(target - current, kTwoPi); }

double stick(const msg::AutopilotCommands& ap, int i) { return std::clamp(ap.pilot_sticks_aert[static_cast<std::size_t>(i)], -1.0, 1.0); }

}  // namespace

const std::vector<std::string>& lat_mode_names() {
  static const std::vector<std::string> k = {"LATMODE_STICKCMD", "LATMODE_ROLLZERO", "LATMODE_ROLLSTICKCMD",
                                             "LATMODE_ROLLCMD",  "LATMODE_GNDSPDHOLD", "LATMODE_TRACKTOWP"};
  return k;
}
const std::vector<std::string>& lon_mode_names() {
  static const std::vector<std::string> k = {"LONMODE_STICKCMD", "LONMODE_PITCHCMD", "LONMODE_GNDSPDHOLD"};
  return k;
}
const std::vector<std::string>& hdg_mode_names() {
  static const std::vector<std::string> k = {"HDGMODE_STICK_N_CMD", "HDGMODE_HDG_ZERO", "HDGMODE_STICK_HDG_CMD",
                                             "HDGMODE_HDG_CMD"};
  return k;
}
const std::vector<std::string>& thr_mode_names() {
  static const std::vector<std::string> k = {"THRMODE_STICK_THR_CMD", "THRMODE_VSPD_CMD", "THRMODE_ALT_AGL_HOLD",
                                             "THRMODE_ALT_MSL_HOLD"};
  return k;
}

FlightControlSystem::FlightControlSystem(FcsParams params, double dt_s)
    : p_(std::move(params)),
      dt_(dt_s),
      allocator_(p_.rotors, p_.cq0 / p_.ct0, p_.min_rotor_thrust_N, p_.max_rotor_thrust_N) {
  roll_pid_.configure({}, dt_);
  pitch_pid_.configure({}, dt_);
  yaw_pid_.configure({}, dt_);
  roll_rate_pid_.configure({}, dt_);
  pitch_rate_pid_.configure({}, dt_);
  yaw_rate_pid_.configure({}, dt_);
  altitude_pid_.configure({}, dt_);
  vspeed_pid_.configure({}, dt_);
  fwd_speed_pid_.configure({}, dt_);
  lat_speed_pid_.configure({}, dt_);
  for (auto& l : throttle_limiter_) l = RateLimiter(p_.throttle_rate_limit_per_s, dt_);
  configure_loops();
  hover_ = initial_hover_thrust_state(1.0, p_.hover_thrust);
  mass_.hover_thrust = hover_.hover_thrust;
  mass_.hover_thrust_std = std::sqrt(hover_.variance);
}

void FlightControlSystem::configure_loops() {
  const double a = p_.max_moment_accel_radps2;
  roll_ref_.configure(ref_params(p_.roll, p_.max_roll_rate_radps), dt_);
  pitch_ref_.configure(ref_params(p_.pitch, p_.max_pitch_rate_radps), dt_);
  heading_ref_.configure(ref_params(p_.yaw, std::min(p_.heading_ref_max_rate_radps, p_.max_yaw_rate_radps)), dt_);
  altitude_ref_.configure(ref_params(p_.altitude, std::max(p_.max_climb_mps, p_.max_descent_mps),
                                     p_.max_vertical_accel_mps2),
                          dt_);
  // retune keeps each integrator's output, so a gain change mid-flight is bumpless.
  roll_pid_.retune(pid_params(p_.roll, a));
  pitch_pid_.retune(pid_params(p_.pitch, a));
  yaw_pid_.retune(pid_params(p_.yaw, p_.max_yaw_accel_radps2));
  roll_rate_pid_.retune(pid_params(p_.roll_rate, a));
  pitch_rate_pid_.retune(pid_params(p_.pitch_rate, a));
  yaw_rate_pid_.retune(pid_params(p_.yaw_rate, p_.max_yaw_accel_radps2));
  altitude_pid_.retune(pid_params(p_.altitude, p_.max_vertical_accel_mps2));
  vspeed_pid_.retune(pid_params(p_.vertical_speed, p_.max_vertical_accel_mps2));
  fwd_speed_pid_.retune(pid_params(p_.ground_speed, p_.max_horizontal_accel_mps2));
  lat_speed_pid_.retune(pid_params(p_.ground_speed, p_.max_horizontal_accel_mps2));
  for (auto& f : stick_filter_) f.configure(p_.stick_filter_tau_s, dt_);
  for (auto& l : throttle_limiter_) l.set_rate(p_.throttle_rate_limit_per_s, dt_);
  for (auto& f : throttle_filter_) f.configure(p_.throttle_filter_tau_s, dt_);
  accel_filter_.configure(p_.hover_accel_filter_tau_s, dt_);
  collective_filter_.configure(p_.hover_accel_filter_tau_s, dt_);
}

void FlightControlSystem::retune(const FcsParams& params) {
  const bool new_nominal_mass = params.mass_kg != p_.mass_kg;
  // Vehicle geometry and the thrust range shaped the allocator: keep them.
  std::vector<RotorGeometry> rotors = std::move(p_.rotors);
  const double min_thrust = p_.min_rotor_thrust_N, max_thrust = p_.max_rotor_thrust_N;
  p_ = params;
  p_.rotors = std::move(rotors);
  p_.min_rotor_thrust_N = min_thrust;
  p_.max_rotor_thrust_N = max_thrust;
  configure_loops();
  if (new_nominal_mass) {
    hover_ = initial_hover_thrust_state(1.0, p_.hover_thrust);
  } else {
    hover_.hover_thrust = std::clamp(hover_.hover_thrust, p_.hover_thrust.min_hover_thrust,
                                     p_.hover_thrust.max_hover_thrust);
  }
  mass_.hover_thrust = hover_.hover_thrust;
  mass_.hover_thrust_std = std::sqrt(hover_.variance);
}

double FlightControlSystem::throttle_for_thrust(double thrust_N, double bus_voltage_V) const {
  const double t = std::max(thrust_N, 0.0);
  const double w = (-p_.ct1 + std::sqrt(p_.ct1 * p_.ct1 + 4.0 * p_.ct0 * t)) / (2.0 * p_.ct0);
  const double q = std::max(0.0, p_.cq0 * w * w + p_.cq1 * w);
  const double current = q / p_.motor_ke + p_.motor_no_load_current_A;
  const double v = p_.motor_ke * w + current * p_.motor_resistance_ohm;
  const double bus = bus_voltage_V > 1.0 ? bus_voltage_V : p_.nominal_voltage_V;
  return v / bus;
}

void FlightControlSystem::engage_transients(const msg::VehicleSensors& s, const msg::AutopilotCommands& ap,
                                            bool engaged) {
  const int modes[4] = {ap.lat_mode, ap.lon_mode, ap.hdg_mode, ap.thr_mode};
  const bool engage_changed = engaged != was_engaged_ || !initialized_;
  // Bumpless transfer: a channel whose mode changed restarts its reference filter at the
  // current state and its integrators at zero (thrust keeps its hover integrator).
  if (engage_changed || modes[0] != last_modes_[0]) {
    track_velocity_cmd_ = s.velocity_enu_mps.head<2>();
    roll_ref_.reset(s.roll_rad, s.body_rate_flu_radps.x());
    lat_speed_pid_.reset(lat_speed_pid_.integral_output());
  }
  if (engage_changed || modes[1] != last_modes_[1]) {
    pitch_ref_.reset(s.pitch_rad, -s.body_rate_flu_radps.y());
    fwd_speed_pid_.reset(fwd_speed_pid_.integral_output());
  }
  if (engage_changed || modes[2] != last_modes_[2]) {
    heading_ref_.reset(s.heading_rad, -s.body_rate_flu_radps.z());
    held_heading_rad_ = s.heading_rad;
    stick_heading_rad_ = s.heading_rad;
  }
  if (engage_changed || modes[3] != last_modes_[3]) {
    const double alt = modes[3] == static_cast<int>(msg::ThrMode::kAltAglHold) ? s.altitude_agl_m : s.altitude_msl_m;
    altitude_ref_.reset(alt, s.velocity_enu_mps.z());
  }
  if (!initialized_) {
    for (int i = 0; i < allocator_.rotor_count(); ++i) {
      throttle_limiter_[static_cast<std::size_t>(i)].reset(0.0);
      throttle_filter_[static_cast<std::size_t>(i)].reset(0.0);
    }
  }
  for (int i = 0; i < 4; ++i) last_modes_[i] = modes[i];
  was_engaged_ = engaged;
  initialized_ = true;
}

double FlightControlSystem::lateral_roll_command(const msg::VehicleSensors& s, const msg::AutopilotCommands& ap,
                                                 msg::LatMode mode, msg::FcsStatus& st, double* roll_rate_cmd) {
  const double psi = s.heading_rad;
  const double v_right = s.velocity_enu_mps.x() * std::cos(psi) - s.velocity_enu_mps.y() * std::sin(psi);
  auto speed_to_roll = [&](double v_cmd) {
    v_cmd = std::clamp(v_cmd, -p_.max_lateral_speed_mps, p_.max_lateral_speed_mps);
    st.lateral_speed_cmd_mps = v_cmd;
    const double a = lat_speed_pid_.update(v_cmd - v_right, v_right);
    return std::atan(a / p_.gravity_mps2);  // right wing down accelerates to the right
  };
  switch (mode) {
    case msg::LatMode::kStickCmd:
      *roll_rate_cmd = stick_filter_[0].value() * p_.stick_rate_radps;
      return 0.0;
    case msg::LatMode::kRollZero: return 0.0;
    case msg::LatMode::kRollStickCmd: return stick_filter_[0].value() * p_.stick_roll_rad;
    case msg::LatMode::kRollCmd: return ap.roll_cmd_rad;
    case msg::LatMode::kGndSpdHold: return speed_to_roll(ap.lateral_speed_cmd_mps);
    case msg::LatMode::kTrackToWp: {
      const Eigen::Vector2d prev = ap.prev_wp_enu_m.head<2>(), next = ap.next_wp_enu_m.head<2>();
      const Eigen::Vector2d pos = s.position_enu_m.head<2>();
      Eigen::Vector2d track = next - prev;
      const double length = track.norm();
      track = length > 1e-6 ? Eigen::Vector2d(track / length) : Eigen::Vector2d(std::sin(psi), std::cos(psi));
      const Eigen::Vector2d right(track.y(), -track.x());  // clockwise normal in (east, north)
      const double xtrack = (pos - prev).dot(right);
      st.cross_track_error_m = xtrack;
      const double v_xt = std::clamp(-p_.cross_track_gain_per_s * xtrack, -p_.max_intercept_speed_mps,
                                     p_.max_intercept_speed_mps);
      const Eigen::Vector2d v_wanted = track * ap.next_wp_speed_mps + right * v_xt;
      Eigen::Vector2d dv = v_wanted - track_velocity_cmd_;
      const double max_dv = p_.max_horizontal_accel_mps2 * dt_;
      if (dv.norm() > max_dv) dv *= max_dv / dv.norm();
      track_velocity_cmd_ += dv;
      const Eigen::Vector2d v_cmd = track_velocity_cmd_;
      const Eigen::Vector2d fwd(std::sin(psi), std::cos(psi)), rgt(std::cos(psi), -std::sin(psi));
      st.forward_speed_cmd_mps = v_cmd.dot(fwd);
      return speed_to_roll(v_cmd.dot(rgt));
    }
  }
  return 0.0;
}

double FlightControlSystem::longitudinal_pitch_command(const msg::VehicleSensors& s, const msg::AutopilotCommands& ap,
                                                       msg::LonMode mode, msg::FcsStatus& st, double* pitch_rate_cmd) {
  const double psi = s.heading_rad;
  const double v_fwd = s.velocity_enu_mps.x() * std::sin(psi) + s.velocity_enu_mps.y() * std::cos(psi);
  switch (mode) {
    case msg::LonMode::kStickCmd:
      *pitch_rate_cmd = stick_filter_[1].value() * p_.stick_rate_radps;
      return 0.0;
    case msg::LonMode::kPitchCmd: return ap.pitch_cmd_rad;
    case msg::LonMode::kGndSpdHold: {
      // Track-to supplies the along-track speed; otherwise the selected forward speed.
      double v_cmd = ap.lat_mode == static_cast<int>(msg::LatMode::kTrackToWp) ? st.forward_speed_cmd_mps
                                                                                : ap.forward_speed_cmd_mps;
      v_cmd = std::clamp(v_cmd, -p_.max_forward_speed_mps, p_.max_forward_speed_mps);
      st.forward_speed_cmd_mps = v_cmd;
      const double a = fwd_speed_pid_.update(v_cmd - v_fwd, v_fwd);
      return -std::atan(a / p_.gravity_mps2);  // nose down accelerates forward
    }
  }
  return 0.0;
}

void FlightControlSystem::update_ground_and_mass(const msg::VehicleSensors& s) {
  const double vz = s.velocity_enu_mps.z();
  if (!ground_known_) {
    // First step: standing on the ground, or started in the air.
    mass_.landed = s.altitude_agl_m < p_.start_landed_max_agl_m && std::abs(vz) < p_.liftoff_climb_mps;
    last_vz_ = vz;
    accel_filter_.reset(0.0);
    collective_filter_.reset(mass_.landed ? 0.0 : hover_.hover_thrust);
    ground_known_ = true;
  }
  const double accel_up = accel_filter_.update((vz - last_vz_) / dt_);
  const double collective = collective_filter_.update(last_collective_ratio_);
  last_vz_ = vz;

  if (mass_.landed) {
    if (vz > p_.liftoff_climb_mps) {
      // Lift-off: the estimator starts from what the ground taught (its prior, or the
      // ramped value), unsure of it.
      mass_.landed = false;
      hover_.variance = std::max(hover_.variance, p_.hover_thrust.initial_std * p_.hover_thrust.initial_std);
      hover_.rejected_s = 0.0;
      accel_filter_.reset(0.0);
      collective_filter_.reset(last_collective_ratio_);
    }
  } else {
    // Touchdown (as the FMS's detector: commanded down, yet still; no altitude trusted).
    still_commanded_down_s_ = commanded_down_ && std::abs(vz) < p_.landed_max_climb_mps ? still_commanded_down_s_ + dt_ : 0.0;
    if (still_commanded_down_s_ >= p_.landed_still_s) {
      mass_.landed = true;
      still_commanded_down_s_ = 0.0;
    }
  }
  if (!mass_.landed) {
    const HoverThrustStep step = update_hover_thrust(hover_, {collective, accel_up}, p_.hover_thrust, dt_);
    hover_ = step.state;
    mass_.innovation_mps2 = step.innovation_mps2;
  }
  mass_.hover_thrust = hover_.hover_thrust;
  mass_.hover_thrust_std = std::sqrt(hover_.variance);
}

void FlightControlSystem::update(const msg::VehicleSensors& s, const msg::AutopilotCommands& ap,
                                 const msg::ActuatorCommands& bypass_motors, double landing_gear_cmd,
                                 msg::ActuatorCommands& out, msg::FcsStatus& st) {
  const int n = allocator_.rotor_count();
  st.autopilot_engaged = ap.autopilot_engaged;
  st.bypass_engaged = ap.bypass_engaged;
  out.landing_gear = std::clamp(landing_gear_cmd, 0.0, 1.0);
  st.landing_gear_pwm_us = 1000.0 + 1000.0 * out.landing_gear;
  for (int i = 0; i < 4; ++i) stick_filter_[i].update(stick(ap, i));

  if (ap.bypass_engaged) {
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double u = std::clamp(bypass_motors.motor[k], 0.0, 1.0);
      out.motor[k] = u;
      throttle_limiter_[k].reset(u);
      throttle_filter_[k].reset(u);
      st.motor_m1p1[k] = 2.0 * u - 1.0;
      st.motor_pwm_us[k] = 1000.0 + 1000.0 * u;
    }
    initialized_ = false;  // re-engagement starts bumpless
    return;
  }

  // Disengaged autopilot: the stick mode of every channel.
  msg::AutopilotCommands modes = ap;
  if (!ap.autopilot_engaged) {
    modes.lat_mode = static_cast<int>(msg::LatMode::kStickCmd);
    modes.lon_mode = static_cast<int>(msg::LonMode::kStickCmd);
    modes.hdg_mode = static_cast<int>(msg::HdgMode::kStickNCmd);
    modes.thr_mode = static_cast<int>(msg::ThrMode::kStickThrCmd);
  }
  modes.lat_mode = std::clamp(modes.lat_mode, 0, 5);
  modes.lon_mode = std::clamp(modes.lon_mode, 0, 2);
  modes.hdg_mode = std::clamp(modes.hdg_mode, 0, 3);
  modes.thr_mode = std::clamp(modes.thr_mode, 0, 3);
  engage_transients(s, modes, ap.autopilot_engaged);
  st.lat_mode = modes.lat_mode;
  st.lon_mode = modes.lon_mode;
  st.hdg_mode = modes.hdg_mode;
  st.thr_mode = modes.thr_mode;

  // Waypoint geometry for status (seed: bearing to previous / next waypoint).
  const Eigen::Vector2d pos = s.position_enu_m.head<2>();
  const Eigen::Vector2d to_next = ap.next_wp_enu_m.head<2>() - pos, to_prev = ap.prev_wp_enu_m.head<2>() - pos;
  st.bearing_to_next_wp_rad = std::atan2(to_next.x(), to_next.y());
  st.bearing_to_prev_wp_rad = std::atan2(to_prev.x(), to_prev.y());
  st.distance_to_next_wp_m = to_next.norm();
  st.cross_track_error_m = 0.0;

  {
    const double psi = s.heading_rad;
    st.forward_speed_mps = s.velocity_enu_mps.x() * std::sin(psi) + s.velocity_enu_mps.y() * std::cos(psi);
    st.lateral_speed_mps = s.velocity_enu_mps.x() * std::cos(psi) - s.velocity_enu_mps.y() * std::sin(psi);
    st.vertical_speed_mps = s.velocity_enu_mps.z();
    st.altitude_m = modes.thr_mode == static_cast<int>(msg::ThrMode::kAltMslHold) ? s.altitude_msl_m : s.altitude_agl_m;
  }

  // Body rates in FRD (p, q, r) from the FLU gyro.
  const double p = s.body_rate_flu_radps.x(), q = -s.body_rate_flu_radps.y(), r = -s.body_rate_flu_radps.z();

  // Lateral channel -> roll angular acceleration.
  double roll_rate_cmd = 0.0, pitch_rate_cmd = 0.0;
  const auto lat = static_cast<msg::LatMode>(modes.lat_mode);
  const double roll_target = std::clamp(lateral_roll_command(s, modes, lat, st, &roll_rate_cmd), -p_.max_roll_rad, p_.max_roll_rad);
  double alpha_p = 0.0;
  if (lat == msg::LatMode::kStickCmd) {
    alpha_p = roll_rate_pid_.update(roll_rate_cmd - p, p);
    roll_ref_.reset(s.roll_rad, p);
    st.roll_cmd_rad = s.roll_rad;
  } else {
    roll_ref_.update(roll_target);
    st.roll_cmd_rad = roll_target;
    const double ff = p_.roll.kd * roll_ref_.rate() + roll_ref_.accel();
    alpha_p = roll_pid_.update(roll_ref_.value() - s.roll_rad, s.roll_rad, ff, &p);
  }

  // Longitudinal channel -> pitch angular acceleration.
  const auto lon = static_cast<msg::LonMode>(modes.lon_mode);
  const double pitch_target = std::clamp(longitudinal_pitch_command(s, modes, lon, st, &pitch_rate_cmd), -p_.max_pitch_rad, p_.max_pitch_rad);
  double alpha_q = 0.0;
  if (lon == msg::LonMode::kStickCmd) {
    alpha_q = pitch_rate_pid_.update(pitch_rate_cmd - q, q);
    pitch_ref_.reset(s.pitch_rad, q);
    st.pitch_cmd_rad = s.pitch_rad;
  } else {
    pitch_ref_.update(pitch_target);
    st.pitch_cmd_rad = pitch_target;
    const double ff = p_.pitch.kd * pitch_ref_.rate() + pitch_ref_.accel();
    alpha_q = pitch_pid_.update(pitch_ref_.value() - s.pitch_rad, s.pitch_rad, ff, &q);
  }

  // Heading channel -> yaw angular acceleration.
  const auto hdg = static_cast<msg::HdgMode>(modes.hdg_mode);
  double alpha_r = 0.0;
  if (hdg == msg::HdgMode::kStickNCmd) {
    const double r_cmd = stick_filter_[2].value() * p_.stick_yaw_rate_radps;
    alpha_r = yaw_rate_pid_.update(r_cmd - r, r);
    heading_ref_.reset(s.heading_rad, r);
    st.heading_cmd_rad = s.heading_rad;
  } else {
    double target = held_heading_rad_;
    if (hdg == msg::HdgMode::kStickHdgCmd) {
      stick_heading_rad_ = std::remainder(stick_heading_rad_ + stick_filter_[2].value() * p_.stick_yaw_rate_radps * dt_, kTwoPi);
      target = stick_heading_rad_;
    } else if (hdg == msg::HdgMode::kHdgCmd) {
      target = ap.heading_cmd_rad;
    }
    // The reference filter follows the command on the circle; the heading error wraps.
    heading_ref_.update(target, kTwoPi);
    double ref = heading_ref_.value();
    if (ref < 0.0) ref += kTwoPi;
    st.heading_cmd_rad = target < 0.0 ? target + kTwoPi : std::fmod(target, kTwoPi);
    const double ff = p_.yaw.kd * heading_ref_.rate() + heading_ref_.accel();
    alpha_r = yaw_pid_.update(heading_error(ref, s.heading_rad), 0.0, ff, &r);
  }

  // Thrust channel -> collective force. The weight to carry is the nominal one times the
  // hover-thrust estimate (1 when the estimate is not used).
  update_ground_and_mass(s);
  const bool on_ground = mass_.landed;
  bool idle_on_ground = false;  // landed and not asked to climb: the motors only idle
  const double weight_N =
      p_.mass_kg * p_.gravity_mps2 * (p_.use_hover_thrust_estimate ? hover_.hover_thrust : 1.0);
  const auto thr = static_cast<msg::ThrMode>(modes.thr_mode);
  const double vz = s.velocity_enu_mps.z();
  double az = 0.0;
  double collective = 0.0;
  const double tilt = std::max(0.5, std::cos(s.roll_rad) * std::cos(s.pitch_rad));
  if (thr == msg::ThrMode::kStickThrCmd) {
    collective = 0.5 * (stick_filter_[3].value() + 1.0) * n * p_.max_rotor_thrust_N;
    altitude_ref_.reset(s.altitude_msl_m, vz);
    st.altitude_cmd_m = s.altitude_msl_m;
    commanded_down_ = collective < 0.5 * weight_N;
  } else {
    const bool agl = thr != msg::ThrMode::kAltMslHold;  // VSPD reports AGL too
    const double alt = agl ? s.altitude_agl_m : s.altitude_msl_m;
    const double ground_msl = s.altitude_msl_m - s.altitude_agl_m;
    if (on_ground) {
      // The ground carries the vehicle: integrators would wind down against it and the
      // reference would run away from it. Hold both at the vehicle until lift-off.
      altitude_pid_.reset(0.0);
      vspeed_pid_.reset(0.0);
      altitude_ref_.reset(alt, vz);
    }
    double vz_cmd = 0.0;
    if (thr == msg::ThrMode::kVspdCmd) {
      vz_cmd = std::clamp(modes.vertical_speed_cmd_mps, -p_.max_descent_mps, p_.max_climb_mps);
      // Safe hold: the descent rate tapers to zero at the minimum AGL (1/s times the height
      // left above it; a climb back when below), so the vehicle stops on the floor.
      if (!modes.landing) vz_cmd = std::max(vz_cmd, p_.min_safe_agl_m - s.altitude_agl_m);
      st.vertical_speed_cmd_mps = vz_cmd;
      st.altitude_cmd_m = alt;
      az = vspeed_pid_.update(vz_cmd - vz, vz);
      altitude_ref_.reset(alt, vz);
    } else {
      double cmd = modes.altitude_cmd_m;
      // Safe hold: no altitude command below the minimum AGL, except when landing.
      const double floor = agl ? p_.min_safe_agl_m : ground_msl + p_.min_safe_agl_m;
      if (!modes.landing) cmd = std::max(cmd, floor);
      st.altitude_cmd_m = cmd;
      altitude_ref_.update(cmd);
      vz_cmd = altitude_ref_.rate();
      st.vertical_speed_cmd_mps = vz_cmd;
      const double ff = p_.altitude.kd * altitude_ref_.rate() + altitude_ref_.accel();
      az = altitude_pid_.update(altitude_ref_.value() - alt, alt, ff, &vz);
    }
    commanded_down_ = vz_cmd < -p_.landed_descent_cmd_mps;
    collective = weight_N * (1.0 + az / p_.gravity_mps2) / tilt;
    if (on_ground) {
      constexpr double kClimbAccelMps2 = 0.5;  // a command to climb, not noise about hover
      if (az > kClimbAccelMps2) {
        // Commanded up and not lifting: the vehicle is heavier than believed.
        if (vz < 0.5 * p_.liftoff_climb_mps) {
          hover_.hover_thrust = std::min(hover_.hover_thrust + p_.ground_hover_ramp_per_s * dt_,
                                         p_.hover_thrust.max_hover_thrust);
        }
      } else {
        collective = 0.0;  // idle on the ground (clamped to the rotors' minimum below)
        idle_on_ground = true;
      }
    }
  }
  collective = std::clamp(collective, n * p_.min_rotor_thrust_N, n * p_.max_rotor_thrust_N);
  last_collective_ratio_ = collective * std::cos(s.roll_rad) * std::cos(s.pitch_rad) / (p_.mass_kg * p_.gravity_mps2);

  // Moments: angular accelerations times inertia, limited; FRD -> FLU.
  const double lim = p_.max_moment_accel_radps2;
  double l = p_.inertia_diag_kgm2.x() * std::clamp(alpha_p, -lim, lim);
  double m = p_.inertia_diag_kgm2.y() * std::clamp(alpha_q, -lim, lim);
  double nn = p_.inertia_diag_kgm2.z() * std::clamp(alpha_r, -p_.max_yaw_accel_radps2, p_.max_yaw_accel_radps2);
  if (idle_on_ground) {
    // Standing on its gear at idle the vehicle cannot tilt or turn: attitude and position
    // loops would only wind up against the ground (a drifting position estimate asks for
    // tilt) until the differential idle thrust tips it over. As an autopilot does when
    // landed, no moments, and the attitude integrators held at zero until lift-off.
    l = m = nn = 0.0;
    for (Pid* pid : {&roll_pid_, &pitch_pid_, &yaw_pid_, &roll_rate_pid_, &pitch_rate_pid_, &yaw_rate_pid_,
                     &fwd_speed_pid_, &lat_speed_pid_}) {
      pid->reset(0.0);
    }
  }
  Wrench4 command;
  command << l, -m, -nn, collective;
  st.moment_cmd_flu_Nm = command.head<3>();
  st.thrust_cmd_N = collective;

  const ControlAllocator::Result alloc = allocator_.allocate(command);
  st.allocation_saturated = alloc.saturated;

  // Output shaping: thrust -> throttle -> rate limit -> filter -> outputs.
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    double u = std::clamp(throttle_for_thrust(alloc.thrust_N[k], s.battery_voltage_V), p_.min_throttle, p_.max_throttle);
    u = throttle_limiter_[k].update(u);
    u = p_.throttle_filter_tau_s > 0.0 ? throttle_filter_[k].update(u) : u;
    out.motor[k] = u;
    st.motor_m1p1[k] = 2.0 * u - 1.0;
    st.motor_pwm_us[k] = 1000.0 + 1000.0 * u;
  }
}

}  // namespace canyon::gnc
