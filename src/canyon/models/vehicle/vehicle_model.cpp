#include "canyon/models/vehicle/vehicle_model.hpp"

#include <algorithm>
#include <cmath>

#include "canyon/core/error.hpp"
#include "canyon/models/aero/air_data.hpp"
#include "canyon/models/earth/atmosphere.hpp"
#include "canyon/models/earth/gravity.hpp"
#include "canyon/models/propulsion/power_bus.hpp"

namespace canyon::models {

namespace {
constexpr int kPos = 0, kVel = 3, kQuat = 6, kRate = 10;

Quat quat_at(const StateVector& x) { return Quat(x[kQuat], x[kQuat + 1], x[kQuat + 2], x[kQuat + 3]); }
}  // namespace

VehicleModel::VehicleModel(VehicleParams params, WorldParams world)
    : params_(std::move(params)), world_(world), local_(world.origin) {
  validate(params_);
  mass_ = MassProperties::make(params_.total_mass_kg(), params_.total_inertia_kgm2());
  cg_offset_B_ = params_.cg_offset_B_m();

  layout_.rotors = static_cast<int>(params_.rotors.size());
  layout_.rotor_speed = 13;
  int next = 13 + layout_.rotors;
  const bool electrical = layout_.rotors > 0 && params_.motor_model == MotorModelKind::kElectrical;
  if (electrical && params_.has_battery) {
    layout_.battery_charge = next++;
    layout_.battery_vrc = next++;
  }
  if (electrical) layout_.energy = next++;
  if (params_.aero == AeroFidelity::kHigh) layout_.alpha_filtered = next++;
  layout_.size = next;
  if (layout_.size > kMaxStateSize) throw InputError("vehicle '" + params_.name + "': too many states");

  for (int i = 0; i < layout_.rotors; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const RotorParams& r = params_.rotors[k];
    const Vec3 position_B = r.position_B_m - cg_offset_B_;
    const Vec3 axis_B = r.axis_B.normalized();
    rotors_.px[k] = position_B.x();
    rotors_.py[k] = position_B.y();
    rotors_.pz[k] = position_B.z();
    rotors_.ax[k] = axis_B.x();
    rotors_.ay[k] = axis_B.y();
    rotors_.az[k] = axis_B.z();
    rotors_.spin[k] = r.spin >= 0 ? 1.0 : -1.0;
    rotors_.spin_inertia[k] = rotors_.spin[k] * params_.motor.rotor_inertia_kgm2;
    motors_[k] = params_.motor;
  }
  esc_.efficiency = params_.esc_efficiency;

  if (world_.earth == EarthKind::kRound) {
    omega_W_ = Vec3(0.0, 0.0, wgs84::kEarthRateRadps);
  } else if (world_.gravity == GravityKind::kWgs84) {
    flat_gravity_W_ = gravity_enu_at(world_.origin);
  } else {
    flat_gravity_W_ = Vec3(0.0, 0.0, -units::kStandardGravityMps2);
  }
}

RigidBodyState VehicleModel::rigid_body(const StateVector& x) const {
  RigidBodyState s;
  s.p_W = x.segment<3>(kPos);
  s.v_W = x.segment<3>(kVel);
  s.q_WB = quat_at(x).normalized();
  s.w_B = x.segment<3>(kRate);
  return s;
}

void VehicleModel::set_rigid_body(StateVector& x, const Vec3& p_W, const Vec3& v_W, const Quat& q_WB, const Vec3& w_B) {
  x.segment<3>(kPos) = p_W;
  x.segment<3>(kVel) = v_W;
  x[kQuat] = q_WB.w();
  x[kQuat + 1] = q_WB.x();
  x[kQuat + 2] = q_WB.y();
  x[kQuat + 3] = q_WB.z();
  x.segment<3>(kRate) = w_B;
}

void VehicleModel::normalize(StateVector& x) {
  x.segment<4>(kQuat).normalize();
}

Geodetic VehicleModel::geodetic(const Vec3& p_W) const {
  return world_.earth == EarthKind::kRound ? geodetic_from_ecef(p_W) : local_.geodetic_from_enu(p_W);
}

Vec3 VehicleModel::position_enu(const Vec3& p_W) const {
  return world_.earth == EarthKind::kRound ? local_.enu_from_ecef(p_W) : p_W;
}

Mat3 VehicleModel::R_W_local_enu(const Vec3& p_W) const {
  if (world_.earth == EarthKind::kFlat) return Mat3::Identity();
  const Geodetic g = geodetic_from_ecef(p_W);
  return R_ecef_enu(g.lat_rad, g.lon_rad);
}

Vec3 VehicleModel::wind_to_W(const Vec3& wind_enu, const Vec3& p_W) const {
  if (world_.earth == EarthKind::kFlat) return wind_enu;
  return R_W_local_enu(p_W) * wind_enu;
}

double VehicleModel::battery_soc(const StateVector& x) const {
  if (layout_.battery_charge < 0) return 1.0;
  return battery_state_of_charge(params_.battery, battery_state(x));
}

double VehicleModel::battery_open_circuit_voltage(const StateVector& x) const {
  if (layout_.battery_charge < 0) return params_.supply_voltage_V;
  return battery_open_circuit_voltage_V(params_.battery, battery_state(x));
}

BatteryState VehicleModel::battery_state(const StateVector& x) const {
  BatteryState s;
  if (layout_.battery_charge >= 0) {
    s.charge_drawn_Ah = x[layout_.battery_charge];
    s.rc_voltage_V = x[layout_.battery_vrc];
  }
  return s;
}

void VehicleModel::derivative(const StateVector& x, const VehicleInputs& u, StateVector& x_dot,
                              VehicleOutputs* outputs) const {
  x_dot.resize(layout_.size);

  // Kinematics.
  RigidBodyState rb;
  rb.p_W = x.segment<3>(kPos);
  rb.v_W = x.segment<3>(kVel);
  const Quat q_raw = quat_at(x);
  rb.q_WB = q_raw.normalized();
  rb.w_B = x.segment<3>(kRate);
  const Mat3 R_WB = rb.q_WB.toRotationMatrix();
  // Body rate relative to the Earth and air mass. The flat Earth (omega_W = 0) skips the
  // product, as rigid_body_rates does: w - R^T 0 = w (up to the sign of an exact zero).
  Vec3 w_rel_B = rb.w_B;
  if (world_.earth == EarthKind::kRound) w_rel_B -= R_WB.transpose() * omega_W_;

  // Atmosphere and air data.
  double altitude_m = 0.0;
  if (world_.earth == EarthKind::kRound) {
    altitude_m = geodetic_from_ecef(rb.p_W).alt_m;
  } else {
    altitude_m = world_.origin.alt_m + rb.p_W.z();
  }
  double rho = world_.constant_density_kgpm3;
  if (world_.atmosphere == AtmosphereKind::kStandard1976) {
    rho = us_standard_atmosphere_1976_density_kgpm3(altitude_m, world_.temperature_offset_K);
  }
  const Vec3 v_rel_B = R_WB.transpose() * (rb.v_W - u.wind_W);  // seed Eq. 3
  // Angle of attack and sideslip (an atan2 and an asin) feed only the high-fidelity aero
  // and the outputs.
  AirData air;
  if (params_.aero == AeroFidelity::kHigh || outputs != nullptr) air = air_data(v_rel_B, rho);

  // Aerodynamics.
  RigidBodyLoads loads;
  Vec3 aero_force_B = Vec3::Zero(), aero_moment_B = Vec3::Zero();
  switch (params_.aero) {
    case AeroFidelity::kNone:
      break;
    case AeroFidelity::kLow: {
      const AeroWrench w = low_fidelity_aero_wrench(params_.low_aero, v_rel_B, w_rel_B, rho);
      aero_force_B = w.force_B_N;
      aero_moment_B = w.moment_B_Nm;
      break;
    }
    case AeroFidelity::kHigh: {
      const double alpha_f = x[layout_.alpha_filtered];
      const double alpha_dot =
          alpha_filter_rate(air.alpha_rad, alpha_f, params_.alpha_filter_time_constant_s);
      const AeroWrench w = high_fidelity_aero_wrench(params_.high_aero, air, w_rel_B, alpha_dot);
      aero_force_B = w.force_B_N;
      aero_moment_B = w.moment_B_Nm;
      x_dot[layout_.alpha_filtered] = alpha_dot;
      break;
    }
  }
  loads.force_B = aero_force_B;
  loads.moment_B = aero_moment_B;

  // Rotors: inflow (seed Eq. 20), thrust (Eq. 15), drag torque. The per-rotor code below works
  // on coordinate arrays (RotorGeometry), which compiles to fewer instructions than Vec3 code
  // (no packing of 3-vectors into SSE registers). Each line spells out the Vec3 expression in
  // its comment in Eigen's operation order (Eigen's cross, dot left to right), so the results
  // are bit-identical to the Vec3 form.
  // Per-rotor arrays: only the first n entries are written and read (outputs pad with zeros).
  const int n = layout_.rotors;
  const RotorGeometry& g = rotors_;
  const double w_x = w_rel_B.x(), w_y = w_rel_B.y(), w_z = w_rel_B.z();
  std::array<double, msg::kMaxRotors> thrust, drag_torque, speed;
  for (int k = 0; k < n; ++k) {
    speed[k] = std::max(0.0, x[layout_.rotor_speed + k]);
    // v_hub_B = v_rel_B + w_rel_B x p_k;  v_axial = a_k . v_hub_B
    const double hub_x = v_rel_B.x() + (w_y * g.pz[k] - w_z * g.py[k]);
    const double hub_y = v_rel_B.y() + (w_z * g.px[k] - w_x * g.pz[k]);
    const double hub_z = v_rel_B.z() + (w_x * g.py[k] - w_y * g.px[k]);
    const double v_axial = (g.ax[k] * hub_x + g.ay[k] * hub_y) + g.az[k] * hub_z;
    const RotorLoads rl = rotor_loads(params_.rotor_aero, speed[k], v_axial, rho);
    thrust[k] = rl.thrust_N;
    drag_torque[k] = rl.torque_Nm;
  }

  // Electrical bus: battery -> ESCs -> motors (rebuilt seed Eqs. 17-19), or first-order.
  std::array<double, msg::kMaxRotors> shaft_torque, motor_current, motor_voltage;
  double bus_voltage = 0.0, bus_current = 0.0;
  if (n > 0 && params_.motor_model == MotorModelKind::kElectrical) {
    BusSource source{params_.supply_voltage_V, 0.0};
    BatteryState battery;
    if (layout_.battery_charge >= 0) {
      battery = battery_state(x);
      source = battery_bus_source(params_.battery, battery);
    }
    const auto nn = static_cast<std::size_t>(n);
    const PowerBusResult bus = solve_power_bus(
        source, std::span<const MotorParams>(motors_.data(), nn), esc_,
        std::span<const double>(u.throttle.data(), nn), std::span<const double>(speed.data(), nn),
        params_.avionics_current_A, std::span<double>(motor_current.data(), nn));
    bus_voltage = bus.bus_voltage_V;
    bus_current = bus.bus_current_A;
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      motor_voltage[k] = std::clamp(u.throttle[k], 0.0, 1.0) * bus_voltage;
      shaft_torque[k] = motor_electrical_torque_Nm(params_.motor, motor_current[k], speed[k]);
      x_dot[layout_.rotor_speed + i] =
          motor_speed_derivative_radps2(params_.motor, shaft_torque[k], drag_torque[k], speed[k]);
    }
    if (layout_.battery_charge >= 0) {
      const BatteryStateDerivative bd = battery_derivative(params_.battery, battery, bus_current);
      x_dot[layout_.battery_charge] = bd.charge_drawn_Ah_per_s;
      x_dot[layout_.battery_vrc] = bd.rc_voltage_V_per_s;
    }
    x_dot[layout_.energy] = bus_voltage * bus_current;
  } else if (n > 0) {
    const FirstOrderMotorParams& m = params_.first_order_motor;
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double target = std::clamp(u.throttle[k], 0.0, 1.0) * m.max_speed_radps;
      const double accel = (target - speed[k]) / m.time_constant_s;
      x_dot[layout_.rotor_speed + i] = accel;
      // Torque the motor must deliver: drag plus rotor acceleration (its reaction acts on the body).
      shaft_torque[k] = drag_torque[k] + params_.motor.rotor_inertia_kgm2 * accel;
    }
  }

  // Loads: thrust along each axis, arm moments (seed Eq. 16), and the motor's reaction
  // torque on the airframe: minus the electromagnetic torque on the rotor, about its axis
  // (replaces the seed's (Me - Mm) term, which vanishes in steady state; docs/models.md).
  Vec3& force = loads.force_B;
  Vec3& moment = loads.moment_B;
  Vec3& momentum = loads.internal_angular_momentum_B;
  for (int k = 0; k < n; ++k) {
    // f = T_k a_k;  force += f
    const double f_x = thrust[k] * g.ax[k], f_y = thrust[k] * g.ay[k], f_z = thrust[k] * g.az[k];
    force.x() += f_x;
    force.y() += f_y;
    force.z() += f_z;
    // moment += p_k x f - (s_k Q_shaft,k) a_k
    const double reaction = g.spin[k] * shaft_torque[k];
    moment.x() += (g.py[k] * f_z - g.pz[k] * f_y) - reaction * g.ax[k];
    moment.y() += (g.pz[k] * f_x - g.px[k] * f_z) - reaction * g.ay[k];
    moment.z() += (g.px[k] * f_y - g.py[k] * f_x) - reaction * g.az[k];
    // momentum += (s_k J_rotor w_k) a_k
    const double spin_momentum = g.spin_inertia[k] * speed[k];
    momentum.x() += spin_momentum * g.ax[k];
    momentum.y() += spin_momentum * g.ay[k];
    momentum.z() += spin_momentum * g.az[k];
  }

  // Gravity.
  loads.gravity_W = world_.earth == EarthKind::kRound ? gravitation_j2_ecef(rb.p_W) : flat_gravity_W_;

  // Rigid-body rates (seed Eq. 2, corrected), reusing R_WB.
  const RigidBodyAccelerations accel = rigid_body_accelerations(mass_, omega_W_, rb, R_WB, loads);
  x_dot.segment<3>(kPos) = rb.v_W;
  x_dot.segment<3>(kVel) = accel.v_dot;
  // Quaternion rate of the (possibly non-unit) stage quaternion, so RK4 stays consistent.
  const Quat w_quat(0.0, w_rel_B.x(), w_rel_B.y(), w_rel_B.z());
  const Quat q_dot = q_raw * w_quat;
  x_dot[kQuat] = 0.5 * q_dot.w();
  x_dot[kQuat + 1] = 0.5 * q_dot.x();
  x_dot[kQuat + 2] = 0.5 * q_dot.y();
  x_dot[kQuat + 3] = 0.5 * q_dot.z();
  x_dot.segment<3>(kRate) = accel.w_dot;

  if (outputs != nullptr) {
    VehicleOutputs& o = *outputs;
    o.force_B = loads.force_B;
    o.moment_B = loads.moment_B;
    o.angular_acceleration_B = accel.w_dot;
    o.aero_force_B = aero_force_B;
    o.aero_moment_B = aero_moment_B;
    o.airspeed_mps = air.airspeed_mps;
    o.alpha_rad = air.alpha_rad;
    o.beta_rad = air.beta_rad;
    o.density_kgpm3 = rho;
    o.altitude_m = altitude_m;
    const auto nn = static_cast<std::size_t>(n);
    const auto copy_padded = [nn](const std::array<double, msg::kMaxRotors>& from,
                                  std::array<double, msg::kMaxRotors>& to) {
      std::copy_n(from.begin(), nn, to.begin());
      std::fill(to.begin() + static_cast<std::ptrdiff_t>(nn), to.end(), 0.0);
    };
    copy_padded(thrust, o.thrust_N);
    copy_padded(drag_torque, o.rotor_torque_Nm);
    if (params_.motor_model == MotorModelKind::kElectrical) {
      copy_padded(motor_current, o.motor_current_A);
      copy_padded(motor_voltage, o.motor_voltage_V);
    } else {  // no electrical system
      o.motor_current_A.fill(0.0);
      o.motor_voltage_V.fill(0.0);
    }
    o.bus_voltage_V = bus_voltage;
    o.bus_current_A = bus_current;
  }
}

std::array<double, msg::kMaxRotors> VehicleModel::steady_throttle(const StateVector& x,
                                                                 const Vec3& wind_W) const {
  VehicleInputs in;
  in.wind_W = wind_W;
  StateVector x_dot(layout_.size);
  VehicleOutputs out;
  const int n = layout_.rotors;
  if (params_.motor_model == MotorModelKind::kFirstOrder) {
    for (int i = 0; i < n; ++i) {
      in.throttle[static_cast<std::size_t>(i)] =
          std::clamp(x[layout_.rotor_speed + i] / params_.first_order_motor.max_speed_radps, 0.0, 1.0);
    }
    return in.throttle;
  }
  const double kt = motor_torque_constant_Nm_per_A(params_.motor);
  double bus_voltage = battery_open_circuit_voltage(x);
  for (int iter = 0; iter < 20; ++iter) {
    derivative(x, in, x_dot, &out);
    if (iter > 0) bus_voltage = out.bus_voltage_V;
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double w = x[layout_.rotor_speed + i];
      const double current = out.rotor_torque_Nm[k] / kt + params_.motor.no_load_current_A;
      const double motor_voltage = kt * w + current * params_.motor.resistance_ohm;
      in.throttle[k] = bus_voltage > 0.0 ? std::clamp(motor_voltage / bus_voltage, 0.0, 1.0) : 0.0;
    }
  }
  return in.throttle;
}

StateVector VehicleModel::make_state(const Vec3& position_enu_m, const Vec3& velocity_enu_mps,
                                     const EulerAngles& attitude, const Vec3& body_rate_wrt_earth_flu,
                                     double rotor_speed_radps, double battery_soc) const {
  StateVector x = StateVector::Zero(layout_.size);
  Vec3 p_W = position_enu_m;
  Mat3 R_W_enu = Mat3::Identity();
  if (world_.earth == EarthKind::kRound) {
    p_W = local_.ecef_from_enu(position_enu_m);
    R_W_enu = R_W_local_enu(p_W);
  }
  x.segment<3>(kPos) = p_W;
  // Velocity given in the origin's ENU axes (the local frame users fly in).
  x.segment<3>(kVel) = world_.earth == EarthKind::kRound ? local_.ecef_vector_from_enu(velocity_enu_mps)
                                                         : velocity_enu_mps;
  // Attitude given relative to local level at the vehicle's own position.
  const Quat q_enu_flu = q_enu_flu_from_euler(attitude);
  const Quat q_WB = (Quat(R_W_enu) * q_enu_flu).normalized();
  x[kQuat] = q_WB.w();
  x[kQuat + 1] = q_WB.x();
  x[kQuat + 2] = q_WB.y();
  x[kQuat + 3] = q_WB.z();
  x.segment<3>(kRate) = body_rate_wrt_earth_flu + q_WB.conjugate() * omega_W_;
  for (int i = 0; i < layout_.rotors; ++i) x[layout_.rotor_speed + i] = rotor_speed_radps;
  if (layout_.battery_charge >= 0) {
    x[layout_.battery_charge] = (1.0 - battery_soc) * battery_capacity_Ah(params_.battery);
  }
  if (layout_.alpha_filtered >= 0) {
    const Vec3 v_rel_B = q_WB.conjugate() * x.segment<3>(kVel);
    x[layout_.alpha_filtered] = air_data(v_rel_B, 1.0).alpha_rad;
  }
  return x;
}

void VehicleModel::fill_truth(const StateVector& x, const VehicleOutputs& out,
                              msg::VehicleTruth& t) const {
  const RigidBodyState rb = rigid_body(x);
  const Geodetic g = geodetic(rb.p_W);
  Mat3 R_W_enu = Mat3::Identity();
  if (world_.earth == EarthKind::kRound) R_W_enu = R_ecef_enu(g.lat_rad, g.lon_rad);
  t.position_enu_m = position_enu(rb.p_W);
  t.velocity_enu_mps = R_W_enu.transpose() * rb.v_W;  // local level at the vehicle
  t.velocity_ned_mps = enu_to_ned(t.velocity_enu_mps);
  const Quat q_enu_flu = Quat(R_W_enu.transpose()) * rb.q_WB;
  t.attitude_enu_flu = q_enu_flu.normalized();
  const EulerAngles e = euler_from_q_enu_flu(t.attitude_enu_flu);
  t.roll_rad = e.roll_rad;
  t.pitch_rad = e.pitch_rad;
  t.yaw_rad = e.yaw_rad;
  t.heading_rad = e.yaw_rad < 0.0 ? e.yaw_rad + 2.0 * units::kPi : e.yaw_rad;
  t.body_rate_flu_radps = rb.w_B;
  t.body_rate_frd_radps = flu_to_frd(rb.w_B);
  t.specific_force_flu_mps2 = out.force_B / mass_.mass_kg;
  t.angular_acceleration_flu_radps2 = out.angular_acceleration_B;
  t.latitude_rad = g.lat_rad;
  t.longitude_rad = g.lon_rad;
  t.altitude_msl_m = g.alt_m;
  t.airspeed_mps = out.airspeed_mps;
  t.alpha_rad = out.alpha_rad;
  t.beta_rad = out.beta_rad;
  for (int i = 0; i < layout_.rotors; ++i) {
    const auto k = static_cast<std::size_t>(i);
    t.rotor_speed_radps[k] = x[layout_.rotor_speed + i];
    t.motor_current_A[k] = out.motor_current_A[k];
    t.rotor_thrust_N[k] = out.thrust_N[k];
  }
  t.battery_voltage_V = out.bus_voltage_V;
  t.battery_current_A = out.bus_current_A;
  t.battery_soc = battery_soc(x);
  t.energy_used_J = layout_.energy >= 0 ? x[layout_.energy] : 0.0;
}

}  // namespace canyon::models
