#pragma once
// Shared helpers of the vehicle tests: loading the shipped vehicle files, stepping a
// VehicleModel exactly as MulticopterPlant::step does, and the left-right mirror map.

#include <memory>
#include <string>
#include <string_view>

#include "canyon/config/config_tree.hpp"
#include "canyon/models/rigid_body/integrator.hpp"
#include "canyon/models/vehicle/multicopter_plant.hpp"
#include "canyon/models/vehicle/vehicle_model.hpp"
#include "canyon/runtime/module.hpp"

namespace canyon::models::test {

/// The shipped vehicles, by file stem.
inline constexpr const char* kShippedVehicles[] = {"dji_s1000", "quad_1p5kg", "hexa_3p6kg"};

/// Reads data/vehicles/<name>.yaml with config::load_file + MapReader + load_vehicle_params,
/// as `canyon trim` does; data files resolve against the repository root.
VehicleParams load_vehicle(const std::string& name);

/// Reads a vehicle file given inline (`schema:` + `vehicle:` map); data files named in
/// it resolve against the repository root.
VehicleParams load_vehicle_text(std::string_view yaml);

/// Sea-level flat Earth, standard gravity, ISA.
WorldParams sea_level();

/// A model, its state and inputs, advanced like the plant: RK4 with inputs held over the
/// step, then quaternion renormalization.
struct Rollout {
  Rollout(const VehicleModel& model, StateVector x0) : model(model), x(std::move(x0)) {
    scratch.resize(model.layout().size);
  }
  void step(double h);
  /// The same on a thrust stand: the airframe is clamped (rigid-body rates zeroed in every
  /// stage) while rotors, motors, battery and filters evolve.
  void step_clamped(double h);
  /// Outputs at the current state and inputs.
  VehicleOutputs outputs() const;
  StateVector derivative() const;

  const VehicleModel& model;
  StateVector x;
  VehicleInputs u;
  IntegratorScratch scratch;
};

/// Left-right mirror (reflection in the body x-z plane): rotor y and spin flip, inertia
/// products Ixy and Iyz flip, payload y flips. Aero coefficients are unchanged (they are
/// written for a laterally symmetric airframe: odd in beta, p, r where they must be).
VehicleParams mirrored(const VehicleParams& p);

/// The image of a state under the reflection of the world in its north-up (ENU y-z) plane
/// -- the body x-z plane of a vehicle at yaw 0 -- with rotor i sent to `rotor_map[i]`:
/// east position and velocity flip, the attitude becomes S R P (roll and yaw flip, pitch
/// stays), body rates p and r flip. Other states are unchanged.
StateVector mirror_state(const VehicleModel& model, const StateVector& x, const int* rotor_map);

/// Stands in for the control layer: an output the plant's `actuators` input reads.
class CommandSource final : public runtime::Module {
 public:
  CommandSource()
      : runtime::Module("source"),
        commands(declare_output<msg::ActuatorCommands>("commands", "1", "throttles")) {}
  std::string_view type_name() const override { return "test_command_source"; }
  void step(const runtime::StepContext&) override {}
  runtime::Output<msg::ActuatorCommands>& commands;
};

/// A MulticopterPlant built from an inline `params:` map (as a scenario would give it),
/// its actuators wired to `source`, initialised at `dt_s`. Paths resolve against the
/// repository root. `resources` (e.g. a VehicleCatalog) as a simulation would pass them;
/// `initialize: false` leaves initialisation (and --set-style writes before it) to the test.
struct PlantFixture {
  PlantFixture(std::string_view params_yaml, double dt_s, runtime::Resources* resources = nullptr,
               bool initialize = true);
  config::Node node;
  std::unique_ptr<config::MapReader> params;
  std::unique_ptr<MulticopterPlant> plant;
  CommandSource source;
  double dt_s;
  std::int64_t tick = 0;
  void step();
  /// Simulated time at the start of the next step.
  double time_s() const { return static_cast<double>(tick) * dt_s; }
};

}  // namespace canyon::models::test
