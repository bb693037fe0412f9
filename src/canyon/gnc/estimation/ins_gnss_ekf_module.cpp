#include "canyon/gnc/estimation/ins_gnss_ekf_module.hpp"

#include <algorithm>
#include <cmath>

#include "canyon/config/config_tree.hpp"
#include "canyon/core/units.hpp"
#include "canyon/models/earth/gravity.hpp"

namespace canyon::gnc {
namespace {

constexpr double kSqrtSecondsPerHour = 60.0;  // sqrt(3600 s)
constexpr double kSecondsPerHour = 3600.0;

using units::deg_to_rad;

Vec3 deg_to_rad(const Vec3& v) { return v * (units::kPi / 180.0); }

config::Range positive() { return {.min = 0.0, .min_exclusive = true}; }
config::Range non_negative() { return {.min = 0.0}; }

}  // namespace

InsGnssEkfModule::InsGnssEkfModule(runtime::ModuleSpec& spec)
    : runtime::Module(spec.name),
      imu_(declare_input<msg::ImuSample>("imu", "", "IMU samples (delta velocity and angle, body FLU)")),
      gnss_(declare_input<msg::GnssFix>("gnss", "", "GNSS fixes (ENU position and velocity)")),
      baro_(declare_input<msg::BarometerSample>("baro", "", "barometer (pressure altitude)")),
      mag_(declare_input<msg::MagnetometerSample>("mag", "", "magnetometer (field in body FLU)")),
      battery_(declare_input<msg::BatteryMonitorSample>("battery", "", "battery monitor, passed through")),
      motors_(declare_input<msg::MotorTelemetry>("motors", "", "motor telemetry, passed through")),
      truth_(declare_input<msg::VehicleTruth>("truth", "", "ground truth, for the error output only")),
      estimate_(declare_output<msg::NavigationEstimate>("estimate", "", "navigation state and sigmas")),
      sensors_(declare_output<msg::VehicleSensors>("sensors", "", "vehicle-sensor facade from the estimate")),
      error_(declare_output<msg::NavigationError>("error", "", "estimate minus truth, NEES")) {
  auto& p = spec.params;
  // One origin per scenario: the world's (docs/scenarios.md); `origin:` here only for an
  // estimator built outside a scenario with a world.
  const auto* scenario_origin = spec.resources != nullptr ? spec.resources->find<models::Geodetic>("origin") : nullptr;
  if (scenario_origin != nullptr) {
    if (p.has("origin")) {
      throw InputError(p.node("origin").location(), "origin: the scenario's origin is set once, in `world: origin:`; remove it here");
    }
    origin_ = *scenario_origin;
  } else {
    config::MapReader o = p.optional_map("origin");
    origin_.lat_rad = deg_to_rad(o.optional<double>("latitude_deg", 0.0, {.min = -90.0, .max = 90.0}));
    origin_.lon_rad = deg_to_rad(o.optional<double>("longitude_deg", 0.0, {.min = -180.0, .max = 360.0}));
    origin_.alt_m = o.optional<double>("altitude_m", 0.0, {.min = -1000.0, .max = 80000.0});
  }
  wgs84_gravity_ = p.choice("gravity", {"standard", "wgs84"}, "standard") == "wgs84";
  earth_rotation_ = p.optional<bool>("earth_rotation", false);
  params_.gate_probability =
      p.optional<double>("gate_probability", 0.999, {.min = 0.5, .max = 1.0});
  // Flat ground at the origin's altitude unless said otherwise.
  ground_altitude_msl_m_ = p.optional<double>("ground_altitude_msl_m", scenario_origin != nullptr ? origin_.alt_m : 0.0);

  {
    // Defaults: a consumer MEMS IMU (docs/estimation.md, "Configuration").
    config::MapReader imu = p.optional_map("imu");
    EkfNoise& n = params_.noise;
    n.accel_white_mps2_per_rthz =
        imu.optional<double>("accel_vrw_mps_per_rth", 0.06, positive()) / kSqrtSecondsPerHour;
    n.gyro_white_radps_per_rthz =
        deg_to_rad(imu.optional<double>("gyro_arw_deg_per_rth", 0.25, positive())) / kSqrtSecondsPerHour;
    n.accel_bias_rw_mps3_per_rthz =
        imu.optional<double>("accel_bias_rw_mps2_per_rth", 0.02, non_negative()) / kSqrtSecondsPerHour;
    n.gyro_bias_rw_radps2_per_rthz =
        deg_to_rad(imu.optional<double>("gyro_bias_rw_dph_per_rth", 20.0, non_negative())) /
        kSecondsPerHour / kSqrtSecondsPerHour;
    accel_bias_sigma_mps2_ = imu.optional<double>("accel_bias_sigma_mps2", 0.2, non_negative());
    gyro_bias_sigma_radps_ = deg_to_rad(imu.optional<double>("gyro_bias_sigma_dps", 0.5, non_negative()));
  }
  {
    config::MapReader g = p.optional_map("gnss");
    params_.gnss_antenna_flu_m = g.optional<Vec3>("antenna_flu_m", Vec3::Zero(), {.min = -10.0, .max = 10.0});
    gnss_position_floor_m_ = g.optional<double>("position_floor_m", 0.5, positive());
    gnss_velocity_floor_mps_ = g.optional<double>("velocity_floor_mps", 0.05, positive());
  }
  {
    config::MapReader b = p.optional_map("baro");
    baro_noise_m_ = b.optional<double>("noise_m", 0.5, positive());
    params_.estimate_baro_bias = b.optional<bool>("estimate_bias", true);
    params_.noise.baro_bias_rw_mps_per_rthz =
        b.optional<double>("bias_rw_m_per_rth", 0.6, non_negative()) / kSqrtSecondsPerHour;
  }
  {
    config::MapReader m = p.optional_map("mag");
    params_.mag_declination_rad = deg_to_rad(m.optional<double>("declination_deg", 0.0, {.min = -180.0, .max = 180.0}));
    mag_inclination_rad_ = m.maybe<double>("inclination_deg", {.min = -90.0, .max = 90.0});
    if (mag_inclination_rad_) *mag_inclination_rad_ = deg_to_rad(*mag_inclination_rad_);
    mag_sigma_deg_ = m.optional<double>("direction_sigma_deg", 2.0, {.min = 0.01, .max = 90.0});
  }
  {
    config::MapReader b = p.optional_map("battery");
    battery_capacity_Ah_ = b.maybe<double>("capacity_Ah", positive());
    battery_initial_soc_ = b.optional<double>("initial_soc", 1.0, {.min = 0.0, .max = 1.0});
  }
  {
    config::MapReader i = p.optional_map("initialization");
    init_mode_ = i.choice_index("mode", {"gnss", "configured"}, 0) == 0 ? InitMode::kGnss : InitMode::kConfigured;
    if (init_mode_ == InitMode::kGnss) {
      tilt_sigma_rad_ = deg_to_rad(i.optional<double>("tilt_sigma_deg", 2.0, positive()));
      yaw_sigma_rad_ = deg_to_rad(i.optional<double>("yaw_sigma_deg", 10.0, positive()));
      leveling_time_s_ = i.optional<double>("leveling_time_s", 1.0, {.min = 0.0, .max = 600.0});
      yaw_without_mag_rad_ = deg_to_rad(i.optional<double>("yaw_deg", 0.0, {.min = -360.0, .max = 360.0}));
    } else {
      // Configured values; the keys of the other mode stay unread and are reported.
      EkfInitialState& c = configured_;
      // A vehicle from a template starts where its entry says (the plant's start).
      const runtime::VehicleContext* vehicle = spec.vehicle;
      c.position_enu_m = vehicle != nullptr ? i.optional<Vec3>("position_enu_m", vehicle->start_position_enu_m)
                                            : i.required<Vec3>("position_enu_m");
      c.velocity_enu_mps = i.optional<Vec3>("velocity_enu_mps", Vec3::Zero(), {.min = -1e3, .max = 1e3});
      const Vec3 euler = deg_to_rad(i.optional<Vec3>("euler_deg", Vec3(0.0, 0.0, vehicle != nullptr ? vehicle->start_yaw_deg : 0.0),
                                                     {.min = -360.0, .max = 360.0}));
      c.attitude_enu_flu = q_enu_flu_from_euler({euler.x(), euler.y(), euler.z()});
      c.position_sigma_m = i.optional<Vec3>("position_sigma_m", Vec3::Constant(5.0), positive());
      c.velocity_sigma_mps = i.optional<Vec3>("velocity_sigma_mps", Vec3::Constant(0.5), positive());
      c.attitude_sigma_rad = deg_to_rad(
          i.optional<Vec3>("attitude_sigma_deg", Vec3(2.0, 2.0, 10.0), {.min = 0.0, .max = 180.0, .min_exclusive = true}));
    }
  }

  declare_parameter({"gate_probability", "1", "chi-square innovation gate probability (1: no gate)", 0.5, 1.0},
                    &params_.gate_probability);
  declare_parameter({"ground_altitude_msl_m", "m", "terrain height under the vehicle, for AGL"},
                    &ground_altitude_msl_m_);
  declare_parameter({"mag_sigma_deg", "deg", "magnetometer field-direction noise, 1 sigma", 0.01, 90.0},
                    &mag_sigma_deg_);
  declare_parameter({"baro_noise_m", "m", "barometer altitude noise, 1 sigma", 1e-3, 100.0}, &baro_noise_m_);
}

void InsGnssEkfModule::initialize(const runtime::InitContext&) {
  frame_ = std::make_unique<models::LocalTangentFrame>(origin_);
  params_.gravity_enu_mps2 = wgs84_gravity_ ? models::gravity_enu_at(origin_)
                                            : Vec3(0.0, 0.0, -units::kStandardGravityMps2);
  params_.earth_rate_enu_radps =
      earth_rotation_ ? Vec3(frame_->R_ecef_enu().row(2).transpose() * models::wgs84::kEarthRateRadps)
                      : Vec3::Zero();
  params_.mag_inclination_rad = mag_inclination_rad_.value_or(0.0);
  filter_ = std::make_unique<InsGnssEkf>(params_);
  mag_reference_ready_ = mag_inclination_rad_.has_value();
  configured_.accel_bias_sigma_mps2 = Vec3::Constant(accel_bias_sigma_mps2_);
  configured_.gyro_bias_sigma_radps = Vec3::Constant(gyro_bias_sigma_radps_);

  imu_seq_ = gnss_seq_ = baro_seq_ = mag_seq_ = kNoSequence;
  have_imu_time_ = false;
  last_imu_time_s_ = 0.0;
  last_rate_flu_radps_.setZero();
  leveling_sum_mps_.setZero();
  leveling_time_sum_s_ = 0.0;
  last_gnss_accept_s_ = 0.0;
  max_gnss_outage_s_ = 0.0;
  rejected_updates_ = 0;
  gnss_used_ = false;
  evaluated_ = 0;
  sum_position_sq_ = sum_velocity_sq_ = sum_attitude_sq_ = 0.0;
  sum_nees_position_ = sum_nees_velocity_ = sum_nees_attitude_ = 0.0;
  estimate_.value() = msg::NavigationEstimate{};
  sensors_.value() = msg::VehicleSensors{};
  error_.value() = msg::NavigationError{};
}

void InsGnssEkfModule::step(const runtime::StepContext& ctx) {
  const msg::ImuSample& imu = imu_.get();
  if (imu.sequence != imu_seq_) {
    imu_seq_ = imu.sequence;
    if (imu.valid) process_imu(imu, ctx);
  }
  const double now_s = have_imu_time_ ? last_imu_time_s_ : ctx.time_s;
  if (!filter_->initialized()) try_initialize(now_s);
  if (filter_->initialized()) process_aiding(now_s);
  if (!filter_->finite()) {
    request_stop(name() + ": the navigation filter diverged to a non-finite state");
  }
  publish(now_s);
  evaluate(now_s);
}

void InsGnssEkfModule::process_imu(const msg::ImuSample& imu, const runtime::StepContext& ctx) {
  double dt = have_imu_time_ ? imu.time_s - last_imu_time_s_ : (imu.interval_s > 0.0 ? imu.interval_s : ctx.dt_s);
  last_imu_time_s_ = imu.time_s;
  have_imu_time_ = true;
  last_rate_flu_radps_ = imu.angular_rate_radps;
  if (!(dt > 0.0)) return;
  // The integrated increments when they cover the whole gap since the last sample used;
  // after a dropout, the rates held over the gap.
  const bool use_deltas = imu.interval_s > 0.0 && imu.interval_s >= 0.999 * dt;
  const Vec3 dv = use_deltas ? Vec3(imu.delta_velocity_mps * (dt / imu.interval_s)) : Vec3(imu.specific_force_mps2 * dt);
  const Vec3 dtheta = use_deltas ? Vec3(imu.delta_angle_rad * (dt / imu.interval_s)) : Vec3(imu.angular_rate_radps * dt);
  if (filter_->initialized()) {
    filter_->propagate(dv, dtheta, dt);
  } else if (init_mode_ == InitMode::kGnss) {
    leveling_sum_mps_ += dv;
    leveling_time_sum_s_ += dt;
  }
}

void InsGnssEkfModule::try_initialize(double time_s) {
  if (!have_imu_time_) return;
  if (init_mode_ == InitMode::kConfigured) {
    filter_->initialize(configured_);
    last_gnss_accept_s_ = time_s;
    return;
  }
  if (leveling_time_sum_s_ < leveling_time_s_ || leveling_time_sum_s_ <= 0.0) return;
  if (!gnss_.connected()) return;
  const msg::GnssFix& fix = gnss_.get();
  if (!fix.valid) return;
  const bool with_mag = mag_.connected();
  if (with_mag && !mag_.get().valid) return;

  const Vec3 mean_f = leveling_sum_mps_ / leveling_time_sum_s_;
  // Aircraft yaw psi (clockwise from north) is ENU yaw pi/2 - psi.
  const Quat q = level_attitude(mean_f, with_mag ? mag_.get().field_T : Vec3::Zero(),
                                params_.mag_declination_rad, 0.5 * units::kPi - yaw_without_mag_rad_);
  EkfInitialState x0;
  x0.attitude_enu_flu = q;
  x0.position_enu_m = fix.position_enu_m - q * params_.gnss_antenna_flu_m;
  x0.velocity_enu_mps = fix.velocity_enu_mps;
  const double h = std::max(fix.horizontal_accuracy_m, gnss_position_floor_m_);
  const double v = std::max(fix.vertical_accuracy_m, gnss_position_floor_m_);
  const double s = std::max(fix.speed_accuracy_mps, gnss_velocity_floor_mps_);
  x0.position_sigma_m = Vec3(h, h, v);
  x0.velocity_sigma_mps = Vec3::Constant(s);
  x0.attitude_sigma_rad = Vec3(tilt_sigma_rad_, tilt_sigma_rad_, yaw_sigma_rad_);
  x0.accel_bias_sigma_mps2 = Vec3::Constant(accel_bias_sigma_mps2_);
  x0.gyro_bias_sigma_radps = Vec3::Constant(gyro_bias_sigma_radps_);
  filter_->initialize(x0);
  // The fix and the magnetometer sample used here are consumed.
  gnss_seq_ = fix.sequence;
  if (with_mag) {
    mag_seq_ = mag_.get().sequence;
    adopt_mag_reference(mag_.get().field_T);
  }
  last_gnss_accept_s_ = time_s;
  gnss_used_ = true;
}

void InsGnssEkfModule::process_aiding(double time_s) {
  const Vec3 body_rate = last_rate_flu_radps_ - filter_->gyro_bias_radps();
  if (gnss_.connected()) {
    const msg::GnssFix& fix = gnss_.get();
    if (fix.sequence != gnss_seq_) {
      gnss_seq_ = fix.sequence;
      if (fix.valid) {
        const double h = std::max(fix.horizontal_accuracy_m, gnss_position_floor_m_);
        const double v = std::max(fix.vertical_accuracy_m, gnss_position_floor_m_);
        const double s = std::max(fix.speed_accuracy_mps, gnss_velocity_floor_mps_);
        const UpdateResult pos = filter_->update_gnss_position(fix.position_enu_m, Vec3(h, h, v));
        const UpdateResult vel = filter_->update_gnss_velocity(fix.velocity_enu_mps, Vec3::Constant(s), body_rate);
        rejected_updates_ += int{pos.status == UpdateStatus::kRejected} + int{vel.status == UpdateStatus::kRejected};
        gnss_used_ = pos.status == UpdateStatus::kAccepted;
        if (gnss_used_) last_gnss_accept_s_ = time_s;
      } else {
        gnss_used_ = false;
      }
    }
  }
  if (baro_.connected()) {
    const msg::BarometerSample& b = baro_.get();
    if (b.sequence != baro_seq_) {
      baro_seq_ = b.sequence;
      if (b.valid) {
        const UpdateResult r = filter_->update_baro(b.pressure_altitude_m - origin_.alt_m, baro_noise_m_);
        rejected_updates_ += int{r.status == UpdateStatus::kRejected};
      }
    }
  }
  if (mag_.connected()) {
    const msg::MagnetometerSample& m = mag_.get();
    if (m.sequence != mag_seq_) {
      mag_seq_ = m.sequence;
      if (m.valid && !mag_reference_ready_) {
        adopt_mag_reference(m.field_T);
      } else if (m.valid) {
        const UpdateResult r = filter_->update_mag_vector(m.field_T, deg_to_rad(mag_sigma_deg_));
        rejected_updates_ += int{r.status == UpdateStatus::kRejected};
      }
    }
  }
  max_gnss_outage_s_ = std::max(max_gnss_outage_s_, time_s - last_gnss_accept_s_);
}

void InsGnssEkfModule::adopt_mag_reference(const Vec3& field_flu) {
  if (mag_reference_ready_ || !(field_flu.norm() > 0.0)) return;
  // The dip of the field levelled with the current attitude estimate.
  const Vec3 m = filter_->attitude_enu_flu() * field_flu;
  filter_->set_mag_inclination(std::atan2(-m.z(), std::hypot(m.x(), m.y())));
  mag_reference_ready_ = true;
}

void InsGnssEkfModule::publish(double time_s) {
  msg::NavigationEstimate& e = estimate_.value();
  const InsGnssEkf& f = *filter_;
  e.time_s = time_s;
  e.valid = f.initialized();
  if (!e.valid) return;
  e.position_enu_m = f.position_enu_m();
  e.velocity_enu_mps = f.velocity_enu_mps();
  e.attitude_enu_flu = f.attitude_enu_flu();
  const EulerAngles euler = euler_from_q_enu_flu(e.attitude_enu_flu);
  e.roll_rad = euler.roll_rad;
  e.pitch_rad = euler.pitch_rad;
  e.yaw_rad = euler.yaw_rad;
  e.heading_rad = euler.yaw_rad < 0.0 ? euler.yaw_rad + 2.0 * units::kPi : euler.yaw_rad;
  e.body_rate_flu_radps = last_rate_flu_radps_ - f.gyro_bias_radps();
  e.accel_bias_mps2 = f.accel_bias_mps2();
  e.gyro_bias_radps = f.gyro_bias_radps();
  const InsGnssEkf::Covariance& P = f.covariance();
  e.position_sigma_m = P.diagonal().segment<3>(InsGnssEkf::kPos).cwiseMax(0.0).cwiseSqrt();
  e.velocity_sigma_mps = P.diagonal().segment<3>(InsGnssEkf::kVel).cwiseMax(0.0).cwiseSqrt();
  e.attitude_sigma_rad = f.attitude_sigma_rpy_rad();
  e.gnss_used = gnss_used_;
  e.gnss_outage_s = time_s - last_gnss_accept_s_;
  e.rejected_updates = rejected_updates_;

  msg::VehicleSensors& s = sensors_.value();
  s.position_enu_m = e.position_enu_m;
  s.velocity_enu_mps = e.velocity_enu_mps;
  s.roll_rad = e.roll_rad;
  s.pitch_rad = e.pitch_rad;
  s.yaw_rad = e.yaw_rad;
  s.heading_rad = e.heading_rad;
  s.body_rate_flu_radps = e.body_rate_flu_radps;
  s.altitude_msl_m = frame_->geodetic_from_enu(e.position_enu_m).alt_m;
  s.altitude_agl_m = s.altitude_msl_m - ground_altitude_msl_m_;
  s.airspeed_mps = e.velocity_enu_mps.norm();  // no air data: ground speed, calm air
  if (motors_.connected() && motors_.get().valid) {
    s.motor_speed_radps = motors_.get().speed_radps;
    s.motor_current_A = motors_.get().current_A;
  }
  if (battery_.connected() && battery_.get().valid) {
    const msg::BatteryMonitorSample& b = battery_.get();
    s.battery_voltage_V = b.voltage_V;
    if (battery_capacity_Ah_) {
      s.battery_soc = std::clamp(battery_initial_soc_ - b.consumed_Ah / *battery_capacity_Ah_, 0.0, 1.0);
    }
  }
}

void InsGnssEkfModule::evaluate(double time_s) {
  msg::NavigationError& err = error_.value();
  err.time_s = time_s;
  err.valid = truth_.connected() && filter_->initialized();
  if (!err.valid) return;
  const msg::VehicleTruth& t = truth_.get();
  const InsGnssEkf& f = *filter_;
  const InsGnssEkf::ErrorVector dx = f.error_from_truth(t.position_enu_m, t.velocity_enu_mps, t.attitude_enu_flu);
  err.position_enu_m = -dx.segment<3>(InsGnssEkf::kPos);
  err.velocity_enu_mps = -dx.segment<3>(InsGnssEkf::kVel);
  err.attitude_enu_rad = -dx.segment<3>(InsGnssEkf::kAtt);
  err.yaw_rad = wrap_pi(estimate_.value().yaw_rad - t.yaw_rad);
  const InsGnssEkf::Covariance& P = f.covariance();
  const auto block_nees = [&](int i) {
    const Vec3 e = dx.segment<3>(i);
    return e.dot(P.block<3, 3>(i, i).ldlt().solve(e));
  };
  err.nees_position = block_nees(InsGnssEkf::kPos);
  err.nees_velocity = block_nees(InsGnssEkf::kVel);
  err.nees_attitude = block_nees(InsGnssEkf::kAtt);
  const Eigen::Matrix<double, 9, 1> e9 = dx.head<9>();
  const Eigen::Matrix<double, 9, 9> P9 = P.topLeftCorner<9, 9>();
  err.nees_navigation = e9.dot(P9.ldlt().solve(e9));

  ++evaluated_;
  sum_position_sq_ += err.position_enu_m.squaredNorm();
  sum_velocity_sq_ += err.velocity_enu_mps.squaredNorm();
  sum_attitude_sq_ += err.attitude_enu_rad.squaredNorm();
  sum_nees_position_ += err.nees_position;
  sum_nees_velocity_ += err.nees_velocity;
  sum_nees_attitude_ += err.nees_attitude;
}

void InsGnssEkfModule::report_metrics(std::vector<std::pair<std::string, double>>& out) const {
  out.emplace_back("rejected_updates", static_cast<double>(rejected_updates_));
  out.emplace_back("max_gnss_outage_s", max_gnss_outage_s_);
  if (evaluated_ == 0) return;
  const double n = static_cast<double>(evaluated_);
  out.emplace_back("rms_position_error_m", std::sqrt(sum_position_sq_ / n));
  out.emplace_back("rms_velocity_error_mps", std::sqrt(sum_velocity_sq_ / n));
  out.emplace_back("rms_attitude_error_deg", std::sqrt(sum_attitude_sq_ / n) * 180.0 / units::kPi);
  out.emplace_back("mean_nees_position", sum_nees_position_ / n);
  out.emplace_back("mean_nees_velocity", sum_nees_velocity_ / n);
  out.emplace_back("mean_nees_attitude", sum_nees_attitude_ / n);
}

}  // namespace canyon::gnc
