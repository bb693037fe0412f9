#pragma once
/// The vehicle plant module: integrates one VehicleModel with RK4 (or Euler/RK2) at its
/// rate group's period and publishes ground truth.
///
/// Inputs:  `actuators` (msg::ActuatorCommands, the vehicle-actuator facade),
///          `wind_enu_mps` (Vec3, air velocity at the vehicle; zero when unconnected)
/// Outputs: `truth` (msg::VehicleTruth)
/// State:   the model's state vector (rigid body, rotor speeds, battery, filters);
///          per-rotor variables are exposed as `<name>.rotor<i>.speed_radps` etc.
/// Parameters (config `params:`):
///   vehicle_file: path of a vehicle file (data/vehicles/*.yaml); `vehicle:` overrides
///   world: {earth: flat|round, origin: {latitude_deg, longitude_deg, altitude_m},
///           gravity: standard|wgs84, atmosphere: standard|constant, temperature_offset_K,
///           density_kgpm3}
///   initial: {position_enu_m, velocity_enu_mps, euler_deg: [roll, pitch, yaw] (FRD in local NED),
///             body_rate_dps (body FLU x, y, z = p, -q, -r), body_rate_frame: earth|inertial,
///             rotor_speed: hover|<rad/s>,
///             battery_soc}
///   integrator: rk4|rk2|euler;  substeps: integer sub-steps per rate-group period
///   payload_drop: {time_s, mass_kg}: releases mass_kg of the payload at time_s (event
///             "payload drop: ..."); the post-drop model is prepared at initialise
///   Registry parameters and what a write during the run does (ParameterUpdate):
///     payload_kg, airframe_mass_kg, world.temperature_offset_K: kReconfigure (the model
///       is rebuilt between ticks and takes effect from the next step; the airframe stays
///       where it is, the combined CG moves with the payload, docs/models.md "Payload");
///     initial.*, payload_drop.*: kInitOnly (settable with --set before initialisation).
///   contact: {enabled (default false; needs the vehicle file's `collision:` section),
///             crash_speed_mps, on_crash: stop|continue, impact_event_speed_mps,
///             bounce_speed_mps, penetration_slop_m, velocity_iterations,
///             position_iterations, velocity_tolerance_mps, surfaces: {ground|building|obstacle|power_line|actor:
///             {restitution, static_friction, kinetic_friction}}} (docs/models/contact.md)
/// Resources: `world` (models::world::World), optional: without it the ground is z = 0.
///   `vehicle_catalog` (VehicleCatalog), optional: the vehicle file is parsed once per
///   simulation and plants with equal inputs share one VehicleModel; without it the plant
///   parses and builds its own.
/// Contact state: `<name>.contact.in_contact`, `.count`, `.normal_force_N`, `.crashed`,
///   `.impacts`; impacts and crashes are events (drain_events).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "canyon/messages/vehicle_messages.hpp"
#include "canyon/models/contact/contact_solver.hpp"
#include "canyon/models/contact/contact_world.hpp"
#include "canyon/models/rigid_body/integrator.hpp"
#include "canyon/models/vehicle/vehicle_catalog.hpp"
#include "canyon/models/vehicle/vehicle_model.hpp"
#include "canyon/runtime/module_factory.hpp"

namespace canyon::models {

class MulticopterPlant final : public runtime::Module {
 public:
  explicit MulticopterPlant(runtime::ModuleSpec& spec);
  std::string_view type_name() const override { return "multicopter_plant"; }
  void initialize(const runtime::InitContext& ctx) override;
  /// Outputs come from the state, not from this step's inputs.
  bool direct_feedthrough() const override { return false; }
  void step(const runtime::StepContext& ctx) override;
  void drain_events(std::vector<std::string>& out) override;
  void report_metrics(std::vector<std::pair<std::string, double>>& out) const override;

  /// The model the next step integrates (shared with plants of equal inputs).
  const VehicleModel& model() const { return *model_; }
  const std::shared_ptr<const VehicleModel>& shared_model() const { return model_; }
  const VehicleDescription& vehicle() const { return *vehicle_; }
  /// Whether the scheduled payload drop (payload_drop:) has happened.
  bool payload_dropped() const { return drop_.done; }
  const StateVector& state() const { return x_; }
  /// Contacts found at the end of the last step (after resolution).
  const std::vector<contact::BodyContact>& contacts() const { return contacts_; }
  bool in_contact() const { return in_contact_; }
  /// The truth message as published after the last step.
  const msg::VehicleTruth& truth() const { return truth_.value(); }
  bool crashed() const { return crashed_; }
  /// Steps taken so far.
  std::int64_t steps() const { return steps_; }
  /// What the last contact solve took (sweeps; zero without contacts).
  const contact::SolveStats& last_contact_solve() const { return last_solve_; }

  // Vehicle-vehicle contact (sim/vehicle_contact_hook.hpp): read and applied between ticks
  // only, with no module running.
  /// Collision volumes about the airframe CG; null when contact is off.
  const contact::CollisionModel* collision_model() const { return contact_enabled_ ? &collision() : nullptr; }
  /// Radius of a sphere about the CG enclosing every collision volume [m] (0: contact off).
  double contact_bounding_radius_m() const;
  /// Mass properties about the combined CG and the rigid-body state, world ENU.
  contact::ContactBody contact_body() const;
  /// Where the collision volumes are placed from (the airframe CG), world ENU [m].
  Vec3 collision_origin_W() const;
  /// Continues the state with `body`'s pose and motion (a contact response computed
  /// between ticks); the next step integrates from it. Republishes the truth.
  void apply_contact_response(const contact::ContactBody& body);
  /// Records a collision with another vehicle at `normal_speed_mps`: an impact (counted
  /// like an impact with the world) and the event text.
  void record_vehicle_collision(std::string event, double normal_speed_mps);

 protected:
  void register_states(runtime::Registry& reg, const std::string& prefix) override;
  /// payload_kg, airframe_mass_kg, world.temperature_offset_K written during the run:
  /// rebuilds the model (and the post-drop one) and switches to it. Between ticks.
  void on_parameter_written(std::string_view name) override;

 private:
  void publish_truth();
  VehicleMass mass() const { return {airframe_mass_kg_, payload_kg_}; }
  /// The model for `mass`: the catalog's while building, else a private one.
  std::shared_ptr<const VehicleModel> model_for(const VehicleMass& mass, bool building) const;
  /// Continues the state with `next` (another mass): the airframe keeps its pose and
  /// motion, so the combined CG, the state's reference point, moves. Does not allocate.
  void switch_model(std::shared_ptr<const VehicleModel>& next);
  /// Collision volumes about the airframe CG (the vehicle file's, shared).
  const contact::CollisionModel& collision() const { return vehicle_->params.collision; }
  /// The airframe CG, where the collision shapes are placed from, given the combined CG.
  Vec3 airframe_position_W(const Vec3& cg_W, const Mat3& R_WB) const { return cg_W - R_WB * model_->cg_offset_B(); }
  void read_contact(config::MapReader& contact, const runtime::ModuleSpec& spec);
  /// Detects and resolves contacts at the end of a (sub)step ending at time_s.
  void resolve_contacts(double time_s, double h);

  runtime::Input<msg::ActuatorCommands>& actuators_;
  runtime::Input<Vec3>& wind_;
  runtime::Output<msg::VehicleTruth>& truth_;

  std::shared_ptr<const VehicleDescription> vehicle_;
  VehicleCatalog* catalog_ = nullptr;  ///< the simulation's, or null
  double airframe_mass_kg_ = 0.0;      ///< parameters (the file's values by default)
  double payload_kg_ = 0.0;            ///< payload carried now (the drop lowers it)
  WorldParams world_;
  std::shared_ptr<const VehicleModel> model_;
  struct PayloadDrop {
    bool scheduled = false;
    double time_s = 0.0;
    double mass_kg = 0.0;
    std::shared_ptr<const VehicleModel> model;  ///< after the drop, prepared at initialise
    bool done = false;
    bool event_pending = false;
    double done_time_s = 0.0;
  };
  PayloadDrop drop_;
  IntegratorKind integrator_ = IntegratorKind::kRk4;
  int substeps_ = 1;

  // Initial condition (parameters until initialise).
  Vec3 initial_position_enu_m_ = Vec3::Zero();
  Vec3 initial_velocity_enu_mps_ = Vec3::Zero();
  Vec3 initial_euler_deg_ = Vec3::Zero();
  Vec3 initial_body_rate_dps_ = Vec3::Zero();
  bool initial_rate_inertial_ = false;
  std::optional<double> initial_rotor_speed_radps_;  ///< nullopt: hover speed
  double initial_battery_soc_ = 1.0;

  StateVector x_;
  IntegratorScratch scratch_;
  VehicleInputs inputs_;
  VehicleOutputs outputs_;
  std::vector<std::string> pending_events_;
  double min_battery_voltage_V_ = 0.0;
  bool battery_cutoff_reported_ = false;
  std::int64_t steps_ = 0;

  // Contact (docs/models/contact.md).
  struct ImpactRecord {
    double time_s = 0.0;
    int shape = 0;
    double normal_speed_mps = 0.0;
    double kinetic_energy_J = 0.0;
    world::ObjectId object = contact::kAnalyticGround;
    bool crash = false;
  };
  static constexpr int kMaxPendingImpacts = 32;
  bool contact_enabled_ = false;
  double crash_speed_mps_ = 3.0;
  bool stop_on_crash_ = false;
  double impact_event_speed_mps_ = 0.5;
  std::array<contact::Material, contact::kSurfaceKinds> surfaces_;
  contact::ContactSolverParams solver_params_;
  const world::World* world_resource_ = nullptr;
  runtime::Resources* resources_ = nullptr;  ///< the simulation's, or null
  std::shared_ptr<const contact::ContactWorld> contact_world_;
  std::vector<std::array<contact::PairProperties, contact::kSurfaceKinds>> pair_table_;
  /// Shared by the plants of one vehicle description in one simulation (it is const while
  /// stepping; its scratch is per thread).
  std::shared_ptr<const contact::ContactDetector> detector_;
  std::optional<contact::ContactSolver> solver_;  ///< with contact only (parameters; rows are per thread)
  /// The last step's contacts (at most contact::contact_capacity of the shapes; the rest
  /// are solved but not kept) and the mean forces they carried, the warm start of the
  /// next solve (docs/models/contact.md, "Resting contact is cheap").
  std::vector<contact::BodyContact> contacts_;
  struct ContactForce {
    double normal_N = 0.0;
    Vec3 friction_W_N = Vec3::Zero();
  };
  std::vector<ContactForce> contact_forces_;
  Vec3 contacts_origin_W_ = Vec3::Zero();  ///< airframe CG and attitude where contacts_ were found
  Mat3 contacts_R_WB_ = Mat3::Identity();
  contact::SolveStats last_solve_;
  std::vector<world::ObjectId> touching_;  ///< per shape: object touched last step, or kNoTouch
  std::array<ImpactRecord, kMaxPendingImpacts> pending_impacts_{};
  int pending_impact_count_ = 0;
  int dropped_impacts_ = 0;
  bool in_contact_ = false;
  int contact_count_ = 0;
  double normal_force_N_ = 0.0;
  Vec3 contact_impulse_W_Ns_ = Vec3::Zero();  ///< sum of this step's contact impulses (world)
  bool crashed_ = false;
  int impacts_ = 0;
  int dropped_contacts_ = 0;
  double max_impact_speed_mps_ = 0.0;
};

/// Rotor speed at which the vehicle's rotors together carry its weight in still air at
/// the initial altitude (an initial guess; `canyon trim` solves the full equilibrium).
double hover_rotor_speed_radps(const VehicleModel& model);

}  // namespace canyon::models
