#include "canyon/gnc/fcs/fcs_module.hpp"

#include "canyon/config/config_tree.hpp"
#include "canyon/core/units.hpp"
#include "canyon/models/propulsion/motor.hpp"
#include "canyon/models/vehicle/vehicle_catalog.hpp"

namespace canyon::gnc {

namespace {

using config::MapReader;

void read_axis(MapReader& parent, std::string_view key, AxisGains& g) {
  if (!parent.has(key)) return;
  MapReader m = parent.map(key);
  g.kp = m.optional<double>("kp", g.kp, {.min = 0.0});
  g.ki = m.optional<double>("ki", g.ki, {.min = 0.0});
  g.kd = m.optional<double>("kd", g.kd, {.min = 0.0});
  g.integrator_limit = m.optional<double>("integrator_limit", g.integrator_limit, {.min = 0.0});
  g.ref_natural_frequency_radps = m.optional<double>("ref_natural_frequency_radps", g.ref_natural_frequency_radps,
                                                     {.min = 0.0, .min_exclusive = true});
  g.ref_damping = m.optional<double>("ref_damping", g.ref_damping, {.min = 0.0, .min_exclusive = true});
}

double deg(MapReader& m, std::string_view key, double fallback_rad) {
  return units::deg_to_rad(m.optional<double>(key, units::rad_to_deg(fallback_rad), {.min = 0.0}));
}

}  // namespace

void read_fcs_tuning(MapReader& params, FcsParams& p) {
  MapReader gains = params.optional_map("gains");
  read_axis(gains, "roll", p.roll);
  read_axis(gains, "pitch", p.pitch);
  read_axis(gains, "yaw", p.yaw);
  read_axis(gains, "roll_rate", p.roll_rate);
  read_axis(gains, "pitch_rate", p.pitch_rate);
  read_axis(gains, "yaw_rate", p.yaw_rate);
  read_axis(gains, "altitude", p.altitude);
  read_axis(gains, "vertical_speed", p.vertical_speed);
  read_axis(gains, "ground_speed", p.ground_speed);
  p.cross_track_gain_per_s = gains.optional<double>("cross_track_gain_per_s", p.cross_track_gain_per_s, {.min = 0.0});
  p.max_intercept_speed_mps = gains.optional<double>("max_intercept_speed_mps", p.max_intercept_speed_mps, {.min = 0.0});

  MapReader lim = params.optional_map("limits");
  p.max_roll_rad = deg(lim, "max_roll_deg", p.max_roll_rad);
  p.max_pitch_rad = deg(lim, "max_pitch_deg", p.max_pitch_rad);
  p.max_roll_rate_radps = deg(lim, "max_roll_rate_dps", p.max_roll_rate_radps);
  p.max_pitch_rate_radps = deg(lim, "max_pitch_rate_dps", p.max_pitch_rate_radps);
  p.max_yaw_rate_radps = deg(lim, "max_yaw_rate_dps", p.max_yaw_rate_radps);
  p.heading_ref_max_rate_radps = deg(lim, "heading_slew_dps", p.heading_ref_max_rate_radps);
  p.max_climb_mps = lim.optional<double>("max_climb_mps", p.max_climb_mps, {.min = 0.0});
  p.max_descent_mps = lim.optional<double>("max_descent_mps", p.max_descent_mps, {.min = 0.0});
  p.max_vertical_accel_mps2 = lim.optional<double>("max_vertical_accel_mps2", p.max_vertical_accel_mps2, {.min = 0.0});
  p.max_forward_speed_mps = lim.optional<double>("max_forward_speed_mps", p.max_forward_speed_mps, {.min = 0.0});
  p.max_lateral_speed_mps = lim.optional<double>("max_lateral_speed_mps", p.max_lateral_speed_mps, {.min = 0.0});
  p.max_horizontal_accel_mps2 = lim.optional<double>("max_horizontal_accel_mps2", p.max_horizontal_accel_mps2, {.min = 0.0});
  p.min_safe_agl_m = lim.optional<double>("min_safe_agl_m", p.min_safe_agl_m, {.min = 0.0});
  p.max_moment_accel_radps2 = lim.optional<double>("max_angular_accel_radps2", p.max_moment_accel_radps2, {.min = 0.0});
  p.max_yaw_accel_radps2 = lim.optional<double>("max_yaw_accel_radps2", p.max_yaw_accel_radps2, {.min = 0.0, .min_exclusive = true});

  MapReader sticks = params.optional_map("sticks");
  p.stick_filter_tau_s = sticks.optional<double>("filter_time_constant_s", p.stick_filter_tau_s, {.min = 0.0});
  p.stick_roll_rad = deg(sticks, "full_roll_deg", p.stick_roll_rad);
  p.stick_pitch_rad = deg(sticks, "full_pitch_deg", p.stick_pitch_rad);
  p.stick_rate_radps = deg(sticks, "full_rate_dps", p.stick_rate_radps);
  p.stick_yaw_rate_radps = deg(sticks, "full_yaw_rate_dps", p.stick_yaw_rate_radps);
  p.stick_vertical_speed_mps = sticks.optional<double>("full_vertical_speed_mps", p.stick_vertical_speed_mps, {.min = 0.0});

  MapReader out = params.optional_map("output");
  p.throttle_rate_limit_per_s = out.optional<double>("throttle_rate_limit_per_s", p.throttle_rate_limit_per_s, {.min = 0.0, .min_exclusive = true});
  p.throttle_filter_tau_s = out.optional<double>("throttle_filter_time_constant_s", p.throttle_filter_tau_s, {.min = 0.0});
  p.min_throttle = out.optional<double>("min_throttle", p.min_throttle, {.min = 0.0, .max = 1.0});
  p.max_throttle = out.optional<double>("max_throttle", p.max_throttle, {.min = 0.0, .max = 1.0});

  MapReader hte = params.optional_map("hover_thrust");
  HoverThrustEstimatorParams& h = p.hover_thrust;
  p.use_hover_thrust_estimate = hte.optional<bool>("enabled", p.use_hover_thrust_estimate);
  h.initial_std = hte.optional<double>("initial_std", h.initial_std, {.min = 0.0, .min_exclusive = true});
  h.process_noise_per_sqrt_s = hte.optional<double>("process_noise_per_sqrt_s", h.process_noise_per_sqrt_s, {.min = 0.0});
  h.accel_noise_mps2 = hte.optional<double>("accel_noise_mps2", h.accel_noise_mps2, {.min = 0.0, .min_exclusive = true});
  h.gate_sigma = hte.optional<double>("gate_sigma", h.gate_sigma, {.min = 0.0, .min_exclusive = true});
  h.recovery_s = hte.optional<double>("recovery_s", h.recovery_s, {.min = 0.0});
  h.min_hover_thrust = hte.optional<double>("min", h.min_hover_thrust, {.min = 0.0, .min_exclusive = true});
  h.max_hover_thrust = hte.optional<double>("max", h.max_hover_thrust, {.min = 0.0, .min_exclusive = true});
  if (h.max_hover_thrust < h.min_hover_thrust) throw InputError(hte.location(), "hover_thrust: max is below min");
  p.hover_accel_filter_tau_s = hte.optional<double>("filter_time_constant_s", p.hover_accel_filter_tau_s, {.min = 0.0});
  p.ground_hover_ramp_per_s = hte.optional<double>("ground_ramp_per_s", p.ground_hover_ramp_per_s, {.min = 0.0});
}

FcsModule::FcsModule(runtime::ModuleSpec& spec)
    : runtime::Module(spec.name),
      sensors_(declare_input<msg::VehicleSensors>("sensors", "", "vehicle-sensor facade")),
      autopilot_(declare_input<msg::AutopilotCommands>("autopilot", "", "autopilot facade")),
      bypass_(declare_input<msg::ActuatorCommands>("bypass_motors", "1", "external motor commands (bypass)")),
      gear_(declare_input<double>("landing_gear_cmd", "1", "landing gear command, 0 up .. 1 down")),
      actuators_(declare_output<msg::ActuatorCommands>("actuators", "1", "ESC throttle commands")),
      status_(declare_output<msg::FcsStatus>("status", "", "flight control status")) {
  auto& params = spec.params;
  // What the flight software knows of the vehicle: the nominal facts of the same vehicle
  // file, parsed once per simulation (the shared VehicleCatalog).
  const config::Node& file_node = params.node("vehicle_file");
  const auto file = spec.resolve(config::decode<std::string>(file_node), file_node.location());
  const std::shared_ptr<const models::VehicleDescription> vehicle = models::load_vehicle(spec, file);
  const models::NominalVehicle& v = vehicle->nominal;
  if (v.rotors.size() < 4) throw InputError(file_node.location(), "the flight control system needs at least 4 rotors");

  airframe_mass_kg_ = v.airframe_mass_kg;
  payload_kg_ = params.optional<double>("payload_kg", v.payload_kg, {.min = 0.0});
  params_.inertia_diag_kgm2 = v.inertia_kgm2.diagonal();
  for (const auto& r : v.rotors) params_.rotors.push_back({r.position_B_m, r.axis_B, r.spin});
  params_.ct0 = v.ct0_N_per_radps2;
  params_.ct1 = v.ct1_N_per_radps;
  params_.cq0 = v.cq0_Nm_per_radps2;
  params_.cq1 = v.cq1_Nm_per_radps;
  if (v.motor) {
    params_.motor_ke = v.motor->torque_constant_Nm_per_A;
    params_.motor_resistance_ohm = v.motor->resistance_ohm;
    params_.motor_no_load_current_A = v.motor->no_load_current_A;
  }
  params_.nominal_voltage_V = v.nominal_voltage_V;
  // Rotor thrust range: the static thrust at full throttle and nominal voltage bounds it.
  const double w_max = params_.nominal_voltage_V / params_.motor_ke;
  params_.max_rotor_thrust_N = params.optional<double>(
      "max_rotor_thrust_N", 0.8 * (params_.ct0 * w_max * w_max + params_.ct1 * w_max), {.min = 0.0, .min_exclusive = true});
  params_.min_rotor_thrust_N = params.optional<double>("min_rotor_thrust_N", 0.05 * params_.max_rotor_thrust_N, {.min = 0.0});

  // Default tuning (S1000-class; every shipped flight-system file states its own).
  params_.roll = {64.0, 8.0, 16.0, 1e300, 10.0, 1.0};
  params_.pitch = params_.roll;
  params_.yaw = {16.0, 1.0, 8.0, 1e300, 1.6, 1.0};
  params_.roll_rate = {10.0, 2.0, 0.0, 1e300, 10.0, 1.0};
  params_.pitch_rate = params_.roll_rate;
  params_.yaw_rate = {6.0, 1.0, 0.0, 1e300, 10.0, 1.0};
  params_.altitude = {2.0, 0.4, 2.6, 2.0, 0.9, 1.0};
  params_.vertical_speed = {2.5, 0.8, 0.0, 2.0, 1.0, 1.0};
  params_.ground_speed = {1.2, 0.2, 0.0, 2.0, 1.0, 1.0};
  read_fcs_tuning(params, params_);
  declare_parameters();
}

void FcsModule::declare_parameters() {
  using runtime::ParameterUpdate;
  constexpr auto kRe = ParameterUpdate::kReconfigure;
  constexpr double kBig = 1e6;
  declare_parameter({"payload_kg", "kg", "payload the flight software assumes (restarts the hover estimate)", 0.0,
                     1000.0, kRe},
                    &payload_kg_);
  // Gains: every loop's kp, ki, kd; the reference-filter frequency of the filtered loops.
  struct Axis {
    const char* name;
    AxisGains* gains;
    const char* kp_unit;
    const char* ki_unit;
    const char* kd_unit;
    bool has_reference;
  };
  const Axis axes[] = {
      {"roll", &params_.roll, "1/s^2", "1/s^3", "1/s", true},
      {"pitch", &params_.pitch, "1/s^2", "1/s^3", "1/s", true},
      {"yaw", &params_.yaw, "1/s^2", "1/s^3", "1/s", true},
      {"roll_rate", &params_.roll_rate, "1/s", "1/s^2", "1", false},
      {"pitch_rate", &params_.pitch_rate, "1/s", "1/s^2", "1", false},
      {"yaw_rate", &params_.yaw_rate, "1/s", "1/s^2", "1", false},
      {"altitude", &params_.altitude, "1/s^2", "1/s^3", "1/s", true},
      {"vertical_speed", &params_.vertical_speed, "1/s", "1/s^2", "1", false},
      {"ground_speed", &params_.ground_speed, "1/s", "1/s^2", "1", false},
  };
  for (const Axis& a : axes) {
    const std::string key = std::string("gains.") + a.name;
    declare_parameter({key + ".kp", a.kp_unit, std::string(a.name) + " loop proportional gain", 0.0, kBig, kRe},
                      &a.gains->kp);
    declare_parameter({key + ".ki", a.ki_unit, std::string(a.name) + " loop integral gain", 0.0, kBig, kRe},
                      &a.gains->ki);
    declare_parameter({key + ".kd", a.kd_unit, std::string(a.name) + " loop derivative gain", 0.0, kBig, kRe},
                      &a.gains->kd);
    if (a.has_reference) {
      declare_parameter({key + ".ref_natural_frequency_radps", "rad/s", std::string(a.name) + " reference filter frequency",
                         1e-3, kBig, kRe},
                        &a.gains->ref_natural_frequency_radps);
    }
  }
  declare_parameter({"gains.cross_track_gain_per_s", "1/s", "track-to cross-track gain", 0.0, kBig, kRe},
                    &params_.cross_track_gain_per_s);
  declare_parameter({"gains.max_intercept_speed_mps", "m/s", "track-to intercept speed limit", 0.0, kBig, kRe},
                    &params_.max_intercept_speed_mps);
  // Limits in SI units (the config's degrees are read at construction only).
  declare_parameter({"limits.max_climb_mps", "m/s", "climb rate limit", 0.0, kBig, kRe}, &params_.max_climb_mps);
  declare_parameter({"limits.max_descent_mps", "m/s", "descent rate limit", 0.0, kBig, kRe}, &params_.max_descent_mps);
  declare_parameter({"limits.max_vertical_accel_mps2", "m/s^2", "vertical acceleration limit", 0.0, kBig, kRe},
                    &params_.max_vertical_accel_mps2);
  declare_parameter({"limits.max_forward_speed_mps", "m/s", "forward ground speed limit", 0.0, kBig, kRe},
                    &params_.max_forward_speed_mps);
  declare_parameter({"limits.max_lateral_speed_mps", "m/s", "lateral ground speed limit", 0.0, kBig, kRe},
                    &params_.max_lateral_speed_mps);
  declare_parameter({"limits.max_horizontal_accel_mps2", "m/s^2", "horizontal acceleration limit", 0.0, kBig, kRe},
                    &params_.max_horizontal_accel_mps2);
  declare_parameter({"limits.min_safe_agl_m", "m", "safe-hold minimum height above ground", 0.0, kBig, kRe},
                    &params_.min_safe_agl_m);
  // Hover-thrust estimator (hover_thrust_estimator.hpp).
  HoverThrustEstimatorParams& h = params_.hover_thrust;
  declare_parameter({"hover_thrust.enabled", "1", "collective feed-forward from the hover-thrust estimate", 0.0, 1.0, kRe},
                    &params_.use_hover_thrust_estimate);
  declare_parameter({"hover_thrust.process_noise_per_sqrt_s", "1/sqrt(s)", "hover estimate random walk", 0.0, kBig, kRe},
                    &h.process_noise_per_sqrt_s);
  declare_parameter({"hover_thrust.accel_noise_mps2", "m/s^2", "measured acceleration noise", 1e-6, kBig, kRe},
                    &h.accel_noise_mps2);
  declare_parameter({"hover_thrust.gate_sigma", "1", "innovation gate", 1e-3, kBig, kRe}, &h.gate_sigma);
  // The allocator is built from the rotor thrust range at initialise.
  declare_parameter({"max_rotor_thrust_N", "N", "rotor thrust upper bound of the allocation", 1e-6, kBig},
                    &params_.max_rotor_thrust_N);
  declare_parameter({"min_rotor_thrust_N", "N", "rotor thrust lower bound of the allocation", 0.0, kBig},
                    &params_.min_rotor_thrust_N);
}

void FcsModule::initialize(const runtime::InitContext& ctx) {
  if (params_.min_rotor_thrust_N > params_.max_rotor_thrust_N) {
    throw InputError("module '" + name() + "': min_rotor_thrust_N is above max_rotor_thrust_N");
  }
  params_.mass_kg = airframe_mass_kg_ + payload_kg_;
  fcs_ = std::make_unique<FlightControlSystem>(params_, ctx.dt_s);
  mass_ = fcs_->mass_state();
}

void FcsModule::on_parameter_written(std::string_view) {
  // Any tunable: derive everything again from the declared values (cheap, between ticks).
  params_.mass_kg = airframe_mass_kg_ + payload_kg_;
  if (fcs_) {
    fcs_->retune(params_);
    mass_ = fcs_->mass_state();
  }
}

void FcsModule::register_states(runtime::Registry& reg, const std::string& prefix) {
  reg.add_fields(prefix + ".mass.hover_thrust", mass_.hover_thrust, runtime::VariableKind::kState, "1",
                 "hover collective / nominal weight (estimated true mass / nominal)", false);
  reg.add_fields(prefix + ".mass.hover_thrust_std", mass_.hover_thrust_std, runtime::VariableKind::kState, "1",
                 "standard deviation of the hover estimate", false);
  reg.add_fields(prefix + ".mass.innovation_mps2", mass_.innovation_mps2, runtime::VariableKind::kState, "m/s^2",
                 "last hover-estimator innovation", false);
  reg.add_fields(prefix + ".mass.landed", mass_.landed, runtime::VariableKind::kState, "1",
                 "on the ground: vertical integrators held, estimator frozen", false);
}

void FcsModule::step(const runtime::StepContext&) {
  fcs_->update(sensors_.get(), autopilot_.get(), bypass_.get(), gear_.get(), actuators_.value(), status_.value());
  mass_ = fcs_->mass_state();
}

}  // namespace canyon::gnc
