#include "canyon/models/sensors/truth_sensor_facade.hpp"

#include "canyon/config/config_tree.hpp"
#include "canyon/models/earth/wgs84.hpp"

namespace canyon::models {

TruthSensorFacade::TruthSensorFacade(runtime::ModuleSpec& spec)
    : runtime::Module(spec.name),
      truth_(declare_input<msg::VehicleTruth>("truth", "", "vehicle ground truth")),
      sensors_(declare_output<msg::VehicleSensors>("sensors", "", "vehicle-sensor facade")) {
  // Flat ground at the scenario origin's altitude unless said otherwise (the one origin).
  const auto* origin = spec.resources != nullptr ? spec.resources->find<Geodetic>("origin") : nullptr;
  ground_altitude_msl_m_ = spec.params.optional<double>("ground_altitude_msl_m", origin != nullptr ? origin->alt_m : 0.0);
  // Read in place every step: a write during the run takes effect at the next.
  declare_parameter({"ground_altitude_msl_m", "m", "terrain height under the vehicle", -1000.0, 80000.0,
                     runtime::ParameterUpdate::kLive},
                    &ground_altitude_msl_m_);
}

void TruthSensorFacade::step(const runtime::StepContext&) {
  const msg::VehicleTruth& t = truth_.get();
  msg::VehicleSensors& s = sensors_.value();
  s.position_enu_m = t.position_enu_m;
  s.velocity_enu_mps = t.velocity_enu_mps;
  s.roll_rad = t.roll_rad;
  s.pitch_rad = t.pitch_rad;
  s.yaw_rad = t.yaw_rad;
  s.heading_rad = t.heading_rad;
  s.body_rate_flu_radps = t.body_rate_flu_radps;
  s.altitude_msl_m = t.altitude_msl_m;
  s.altitude_agl_m = t.altitude_msl_m - ground_altitude_msl_m_;
  s.airspeed_mps = t.airspeed_mps;
  s.motor_speed_radps = t.rotor_speed_radps;
  s.motor_current_A = t.motor_current_A;
  s.battery_voltage_V = t.battery_voltage_V;
  s.battery_soc = t.battery_soc;
}

}  // namespace canyon::models
