#pragma once
/// Flight control system module: adapts FlightControlSystem to ports.
///
/// Inputs:  `sensors` (msg::VehicleSensors: the vehicle-sensor facade),
///          `autopilot` (msg::AutopilotCommands: the autopilot facade),
///          `bypass_motors` (msg::ActuatorCommands: external motor commands, used while
///          autopilot.bypass_engaged), `landing_gear_cmd` (double, 0 up .. 1 down)
/// Outputs: `actuators` (msg::ActuatorCommands: the vehicle-actuator facade),
///          `status` (msg::FcsStatus)
/// Parameters (config `params:`): `vehicle_file` (geometry, mass, propulsion model the
///   flight software knows), `payload_kg`, `gains:` (docs/fcs.md; defaults below are the
///   S1000 tuning), `limits:`, `sticks:`, `output:`, `hover_thrust:` (the estimator).
///   Live (kReconfigure, docs/fcs.md "Live parameters"): payload_kg, gains.*.kp/ki/kd,
///   gains.{roll,pitch,yaw,altitude}.ref_natural_frequency_radps, the track-to gains,
///   limits.* (SI), hover_thrust.*; read only at initialise: min/max_rotor_thrust_N.
/// State (registry, read-only): `mass.hover_thrust`, `mass.hover_thrust_std`,
///   `mass.innovation_mps2`, `mass.landed`.

#include <memory>

#include "canyon/gnc/fcs/flight_control.hpp"
#include "canyon/runtime/module_factory.hpp"

namespace canyon::gnc {

class FcsModule final : public runtime::Module {
 public:
  explicit FcsModule(runtime::ModuleSpec& spec);
  std::string_view type_name() const override { return "flight_control_system"; }
  void initialize(const runtime::InitContext& ctx) override;
  void step(const runtime::StepContext& ctx) override;

 protected:
  void on_parameter_written(std::string_view name) override;
  void register_states(runtime::Registry& reg, const std::string& prefix) override;

 private:
  void declare_parameters();

  runtime::Input<msg::VehicleSensors>& sensors_;
  runtime::Input<msg::AutopilotCommands>& autopilot_;
  runtime::Input<msg::ActuatorCommands>& bypass_;
  runtime::Input<double>& gear_;
  runtime::Output<msg::ActuatorCommands>& actuators_;
  runtime::Output<msg::FcsStatus>& status_;
  FcsParams params_;
  double payload_kg_ = 0.0;
  double airframe_mass_kg_ = 0.0;
  std::unique_ptr<FlightControlSystem> fcs_;
  FcsMassState mass_;  ///< copied from fcs_ after each step (registered states)
};

/// Reads FCS tuning from a `gains:`/`limits:`/`sticks:`/`output:` block over `p`.
void read_fcs_tuning(config::MapReader& params, FcsParams& p);

}  // namespace canyon::gnc
