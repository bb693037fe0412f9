#include "canyon/models/vehicle/multicopter_plant.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include <fmt/format.h>

#include "canyon/config/config_tree.hpp"
#include "canyon/core/error.hpp"
#include "canyon/models/earth/atmosphere.hpp"
#include "canyon/models/rigid_body/rigid_body.hpp"

namespace canyon::models {

namespace {

WorldParams read_world(config::MapReader& w) {
  WorldParams world;
  world.earth = w.choice("earth", {"flat", "round"}, "flat") == "round" ? EarthKind::kRound : EarthKind::kFlat;
  config::MapReader origin = w.optional_map("origin");
  world.origin.lat_rad = units::deg_to_rad(origin.optional<double>("latitude_deg", 0.0, {.min = -90.0, .max = 90.0}));
  world.origin.lon_rad = units::deg_to_rad(origin.optional<double>("longitude_deg", 0.0, {.min = -180.0, .max = 360.0}));
  world.origin.alt_m = origin.optional<double>("altitude_m", 0.0, {.min = -1000.0, .max = 80000.0});
  world.gravity = w.choice("gravity", {"standard", "wgs84"}, "standard") == "wgs84" ? GravityKind::kWgs84
                                                                                    : GravityKind::kStandard;
  world.atmosphere = w.choice("atmosphere", {"standard", "constant"}, "standard") == "constant"
                         ? AtmosphereKind::kConstantDensity
                         : AtmosphereKind::kStandard1976;
  world.temperature_offset_K = w.optional<double>("temperature_offset_K", 0.0, {.min = -80.0, .max = 80.0});
  world.constant_density_kgpm3 = w.optional<double>("density_kgpm3", 1.225, {.min = 0.0, .min_exclusive = true});
  return world;
}

/// A registry variable viewing plant data (kState/kOutput/kInput; parameters are declared).
runtime::VariableSpec view(std::string path, runtime::ScalarType type, runtime::VariableKind kind, std::string unit,
                       std::string description, double min, double max, bool writable, void* data) {
  runtime::VariableSpec v;
  v.path = std::move(path);
  v.type = type;
  v.kind = kind;
  v.unit = std::move(unit);
  v.description = std::move(description);
  v.min = min;
  v.max = max;
  v.writable = writable;
  v.data = data;
  return v;
}

/// A contact detector shared by the plants of one vehicle description (a resource).
struct SharedDetector {
  std::shared_ptr<const VehicleDescription> description;
  std::shared_ptr<const contact::ContactDetector> detector;
};

/// Object id meaning "touching nothing" in MulticopterPlant::touching_.
constexpr world::ObjectId kNoTouch = contact::kAnalyticGround - 1;

constexpr const char* kSurfaceNames[] = {"building", "ground", "obstacle", "power_line", "actor"};

/// Surface materials when the scenario gives none (ESTIMATE: concrete/asphalt-like
/// restitution and dry friction; docs/models/contact.md).
contact::Material default_surface(contact::SurfaceKind kind) {
  switch (kind) {
    case contact::SurfaceKind::kGround:
      return {"ground", 0.5, 0.8, 0.6};
    case contact::SurfaceKind::kBuilding:
      return {"building", 0.5, 0.8, 0.6};
    case contact::SurfaceKind::kObstacle:
      return {"obstacle", 0.5, 0.6, 0.5};
    case contact::SurfaceKind::kPowerLine:
      return {"power_line", 0.3, 0.4, 0.3};
    case contact::SurfaceKind::kActor:
      return {"actor", 0.5, 0.6, 0.5};
  }
  return {};
}

}  // namespace

double hover_rotor_speed_radps(const VehicleModel& model) {
  const VehicleParams& p = model.params();
  if (p.rotors.empty()) return 0.0;
  double lift_per_speed2 = 0.0;  // sum of axis_z ct0 (rho/rho_ref)
  const double rho = model.world().atmosphere == AtmosphereKind::kConstantDensity
                         ? model.world().constant_density_kgpm3
                         : us_standard_atmosphere_1976(model.world().origin.alt_m, model.world().temperature_offset_K).density_kgpm3;
  const double weight = model.mass_properties().mass_kg * units::kStandardGravityMps2;
  // Solve sum_i a_z,i T(w) = W for a common w with T(w) = s (ct0 w^2 + ct1 w), s = rho/rho_ref.
  const RotorAeroParams& a = p.rotor_aero;
  const double s = rho / a.reference_density_kgpm3;
  for (const auto& r : p.rotors) lift_per_speed2 += r.axis_B.z();
  const double A = s * a.ct0_N_per_radps2 * lift_per_speed2;
  const double B = s * a.ct1_N_per_radps * lift_per_speed2;
  return (-B + std::sqrt(B * B + 4.0 * A * weight)) / (2.0 * A);
}

MulticopterPlant::MulticopterPlant(runtime::ModuleSpec& spec)
    : runtime::Module(spec.name),
      actuators_(declare_input<msg::ActuatorCommands>("actuators", "1", "normalized motor throttle commands")),
      wind_(declare_input<Vec3>("wind_enu_mps", "m/s", "air velocity at the vehicle, local ENU", Vec3::Zero())),
      truth_(declare_output<msg::VehicleTruth>("truth", "", "vehicle ground truth")) {
  auto& params = spec.params;
  const config::Node& file_node = params.node("vehicle_file");
  const std::filesystem::path file =
      spec.resolve(config::decode<std::string>(file_node), file_node.location());
  // Scenario-level overrides of vehicle keys merge over the file's `vehicle:` map. Parsed
  // once per simulation (the catalog), shared with every plant and FCS of this file.
  catalog_ = find_vehicle_catalog(spec);
  vehicle_ = load_vehicle(spec, file, params.has("vehicle") ? &params.node("vehicle") : nullptr);
  airframe_mass_kg_ = vehicle_->params.airframe_mass_kg;
  payload_kg_ = vehicle_->params.payload_kg;

  config::MapReader world = params.optional_map("world");
  const bool own_origin = world.has("origin");
  world_ = read_world(world);
  // One origin per scenario: the world's (docs/scenarios.md). A plant outside a scenario
  // with a world (unit tests, the check cases) keeps its own `world.origin`.
  if (const auto* origin = spec.resources != nullptr ? spec.resources->find<Geodetic>("origin") : nullptr) {
    if (own_origin) {
      throw InputError(world.location(), "origin: the scenario's origin is set once, in `world: origin:`; remove it here");
    }
    world_.origin = *origin;
  }

  config::MapReader init = params.optional_map("initial");
  // A vehicle instantiated from a template starts where its vehicle entry says.
  const runtime::VehicleContext* vehicle = spec.vehicle;
  initial_position_enu_m_ = init.optional<Vec3>("position_enu_m", vehicle ? vehicle->start_position_enu_m : Vec3::Zero());
  initial_velocity_enu_mps_ = init.optional<Vec3>("velocity_enu_mps", Vec3::Zero());
  initial_euler_deg_ = init.optional<Vec3>("euler_deg", Vec3(0.0, 0.0, vehicle ? vehicle->start_yaw_deg : 0.0));
  initial_body_rate_dps_ = init.optional<Vec3>("body_rate_dps", Vec3::Zero());
  initial_rate_inertial_ = init.choice("body_rate_frame", {"earth", "inertial"}, "earth") == "inertial";
  if (init.has("rotor_speed")) {
    const config::Node& n = init.node("rotor_speed");
    if (!(n.is_scalar() && n.text() == "hover")) {
      initial_rotor_speed_radps_ = config::decode<double>(n, {.min = 0.0});
    }
  }
  initial_battery_soc_ = init.optional<double>("battery_soc", 1.0, {.min = 0.0, .max = 1.0});

  const std::string integrator = params.choice("integrator", {"rk4", "rk2", "euler"}, "rk4");
  integrator_ = integrator == "rk4" ? IntegratorKind::kRk4
                : integrator == "rk2" ? IntegratorKind::kRk2
                                      : IntegratorKind::kEuler;
  substeps_ = params.optional<int>("substeps", 1, {.min = 1, .max = 1000});

  if (params.has("payload_drop")) {
    config::MapReader drop = params.map("payload_drop");
    drop_.scheduled = true;
    drop_.time_s = drop.required<double>("time_s", {.min = 0.0});
    drop_.mass_kg = drop.required<double>("mass_kg", {.min = 0.0, .min_exclusive = true});
  }

  config::MapReader contact = params.optional_map("contact");
  read_contact(contact, spec);

  using runtime::ParameterUpdate;
  declare_parameter({"payload_kg", "kg", "payload point mass (at the file's payload_offset_m)", 0.0, 1000.0,
                     ParameterUpdate::kReconfigure},
                    &payload_kg_);
  declare_parameter({"airframe_mass_kg", "kg", "airframe mass including battery", 1e-6, 1e6,
                     ParameterUpdate::kReconfigure},
                    &airframe_mass_kg_);
  declare_parameter({"initial.battery_soc", "1", "initial state of charge", 0.0, 1.0}, &initial_battery_soc_);
  declare_parameter({"world.temperature_offset_K", "K", "ISA temperature offset", -80.0, 80.0,
                     ParameterUpdate::kReconfigure},
                    &world_.temperature_offset_K);
  if (drop_.scheduled) {
    declare_parameter({"payload_drop.time_s", "s", "time the payload drop happens", 0.0}, &drop_.time_s);
    declare_parameter({"payload_drop.mass_kg", "kg", "mass released by the payload drop", 0.0, 1000.0},
                      &drop_.mass_kg);
  }
  for (int i = 0; i < 3; ++i) {
    static constexpr const char* kAxis[] = {"x", "y", "z"};
    declare_parameter({fmt::format("initial.position_enu_m.{}", kAxis[i]), "m", "initial position"},
                      &initial_position_enu_m_[i]);
    declare_parameter({fmt::format("initial.velocity_enu_mps.{}", kAxis[i]), "m/s", "initial velocity"},
                      &initial_velocity_enu_mps_[i]);
  }
}

void MulticopterPlant::read_contact(config::MapReader& c, const runtime::ModuleSpec& spec) {
  // On whenever the vehicle file has collision volumes (the FMS's land detector knows a
  // vehicle standing on its gear); `enabled: false` flies through everything.
  const bool requested = c.optional<bool>("enabled", true);
  crash_speed_mps_ = c.optional<double>("crash_speed_mps", 3.0, {.min = 0.0, .min_exclusive = true});
  stop_on_crash_ = c.choice("on_crash", {"stop", "continue"}, "continue") == "stop";
  impact_event_speed_mps_ = c.optional<double>("impact_event_speed_mps", 0.5, {.min = 0.0});
  solver_params_.bounce_speed_mps = c.optional<double>("bounce_speed_mps", solver_params_.bounce_speed_mps, {.min = 0.0});
  solver_params_.penetration_slop_m =
      c.optional<double>("penetration_slop_m", solver_params_.penetration_slop_m, {.min = 0.0, .max = 0.1});
  solver_params_.velocity_iterations =
      c.optional<int>("velocity_iterations", solver_params_.velocity_iterations, {.min = 1, .max = 1000});
  solver_params_.position_iterations =
      c.optional<int>("position_iterations", solver_params_.position_iterations, {.min = 1, .max = 1000});
  solver_params_.velocity_tolerance_mps = c.optional<double>(
      "velocity_tolerance_mps", solver_params_.velocity_tolerance_mps, {.min = 0.0, .max = 0.01, .min_exclusive = true});
  config::MapReader surfaces = c.optional_map("surfaces");
  for (int k = 0; k < contact::kSurfaceKinds; ++k) {
    contact::Material& m = surfaces_[static_cast<std::size_t>(k)];
    m = default_surface(static_cast<contact::SurfaceKind>(k));
    if (!surfaces.has(kSurfaceNames[k])) continue;
    config::MapReader r = surfaces.map(kSurfaceNames[k]);
    m.restitution = r.optional<double>("restitution", m.restitution, {.min = 0.0, .max = 1.0});
    m.static_friction = r.optional<double>("static_friction", m.static_friction, {.min = 0.0, .max = 10.0});
    m.kinetic_friction = r.optional<double>("kinetic_friction", m.kinetic_friction, {.min = 0.0, .max = 10.0});
    if (m.kinetic_friction > m.static_friction) {
      throw InputError(r.location(), "kinetic_friction must not exceed static_friction");
    }
  }
  contact_enabled_ = requested && !vehicle_->params.collision.empty();
  if (!contact_enabled_) return;
  if (world_.earth == EarthKind::kRound) {
    throw InputError(c.location(), "contact: the round Earth is not supported (the world geometry is local ENU); "
                                   "use world: {earth: flat} or contact: {enabled: false}");
  }
  world_resource_ = spec.resources != nullptr ? spec.resources->find<world::World>("world") : nullptr;
  resources_ = spec.resources;
  // One broad-phase grid per world, shared by every vehicle of the simulation.
  if (spec.resources != nullptr) {
    std::shared_ptr<contact::ContactWorld> shared = spec.resources->share<contact::ContactWorld>("contact_world");
    if (!shared || shared->world() != world_resource_) {
      shared = std::make_shared<contact::ContactWorld>(world_resource_);
      spec.resources->put("contact_world", shared);
    }
    contact_world_ = shared;
  } else {
    contact_world_ = std::make_shared<contact::ContactWorld>(nullptr);
  }
}

void MulticopterPlant::register_states(runtime::Registry& reg, const std::string& prefix) {
  if (contact_enabled_) {
    const std::string base = prefix + ".contact.";
    reg.add(view(base + "in_contact", runtime::ScalarType::kBool, runtime::VariableKind::kState, "1",
             "any collision shape touches a surface", 0.0, 1.0, false, &in_contact_));
    reg.add(view(base + "count", runtime::ScalarType::kInt, runtime::VariableKind::kState, "1",
             "contact points after the last step", 0.0, INFINITY, false, &contact_count_));
    reg.add(view(base + "normal_force_N", runtime::ScalarType::kDouble, runtime::VariableKind::kOutput, "N",
             "sum of contact normal forces (impulse / step)", 0.0, INFINITY, false, &normal_force_N_));
    reg.add(view(base + "crashed", runtime::ScalarType::kBool, runtime::VariableKind::kState, "1",
             "a crash happened (fast impact or a non-gear shape touched)", 0.0, 1.0, false, &crashed_));
    reg.add(view(base + "impacts", runtime::ScalarType::kInt, runtime::VariableKind::kState, "1",
             "impact events so far", 0.0, INFINITY, false, &impacts_));
  }
  // Per-rotor views of the truth message, so users find `uav1.rotor3.speed_radps`.
  auto& t = truth_.value();
  for (std::size_t i = 0; i < vehicle_->params.rotors.size(); ++i) {
    const std::string base = fmt::format("{}.rotor{}.", prefix, i);
    reg.add(view(base + "speed_radps", runtime::ScalarType::kDouble, runtime::VariableKind::kState, "rad/s",
             "rotor speed", -INFINITY, INFINITY, false, &t.rotor_speed_radps[i]));
    reg.add(view(base + "current_A", runtime::ScalarType::kDouble, runtime::VariableKind::kOutput, "A",
             "motor phase-equivalent DC current", -INFINITY, INFINITY, false, &t.motor_current_A[i]));
    reg.add(view(base + "thrust_N", runtime::ScalarType::kDouble, runtime::VariableKind::kOutput, "N",
             "rotor thrust", -INFINITY, INFINITY, false, &t.rotor_thrust_N[i]));
    // The command this rotor's ESC receives (a view of the actuators input).
    reg.add(view(base + "throttle", runtime::ScalarType::kDouble, runtime::VariableKind::kInput, "1",
             "ESC throttle command", 0.0, 1.0, !actuators_.connected(),
             const_cast<double*>(&actuators_.get().motor[i])));
  }
}

std::shared_ptr<const VehicleModel> MulticopterPlant::model_for(const VehicleMass& mass, bool building) const {
  if (catalog_ != nullptr) {
    // The catalog is filled only while the simulation is built and initialised; during
    // the run it is read-only and a model it lacks is built privately.
    if (building) return catalog_->model(vehicle_, mass, world_);
    if (auto shared = catalog_->find_model(*vehicle_, mass, world_)) return shared;
  }
  return make_vehicle_model(*vehicle_, mass, world_);
}

void MulticopterPlant::initialize(const runtime::InitContext&) {
  model_ = model_for(mass(), true);
  if (drop_.scheduled) {
    if (drop_.mass_kg > payload_kg_ + 1e-12) {
      throw InputError(fmt::format("{}: payload_drop.mass_kg = {} kg exceeds the payload_kg = {} kg carried", name(),
                                   drop_.mass_kg, payload_kg_));
    }
    drop_.model = model_for({airframe_mass_kg_, std::max(0.0, payload_kg_ - drop_.mass_kg)}, true);
  }
  const Vec3 rate_dps = initial_body_rate_dps_;
  Vec3 rate = Vec3(units::deg_to_rad(rate_dps.x()), units::deg_to_rad(rate_dps.y()), units::deg_to_rad(rate_dps.z()));
  const EulerAngles euler{units::deg_to_rad(initial_euler_deg_.x()), units::deg_to_rad(initial_euler_deg_.y()),
                          units::deg_to_rad(initial_euler_deg_.z())};
  const double rotor_speed = initial_rotor_speed_radps_.value_or(hover_rotor_speed_radps(*model_));
  x_ = model_->make_state(initial_position_enu_m_, initial_velocity_enu_mps_, euler, rate, rotor_speed,
                          initial_battery_soc_);
  if (initial_rate_inertial_) {
    // The given rate is inertial: undo the Earth-rate term make_state added.
    x_.segment<3>(10) = rate;
  }
  scratch_.resize(model_->layout().size);
  StateVector x_dot(model_->layout().size);
  // Outputs at t = 0, before any command has arrived: report the motors in equilibrium at
  // their initial speed (the state the initial condition describes).
  inputs_.throttle = model_->steady_throttle(x_, Vec3::Zero());
  model_->derivative(x_, inputs_, x_dot, &outputs_);
  min_battery_voltage_V_ = outputs_.bus_voltage_V;

  if (contact_enabled_) {
    // Shapes are given about the airframe CG (as the rotors are); the detector places them
    // from the airframe CG (airframe_position_W), so a payload change moves no shape.
    const contact::CollisionModel& collision_model = collision();
    pair_table_.assign(collision_model.materials.size(), {});
    for (std::size_t m = 0; m < collision_model.materials.size(); ++m) {
      for (int k = 0; k < contact::kSurfaceKinds; ++k) {
        pair_table_[m][static_cast<std::size_t>(k)] =
            contact::combine(collision_model.materials[m], surfaces_[static_cast<std::size_t>(k)]);
      }
    }
    for (const auto& o : collision_model.pair_overrides) {
      pair_table_[static_cast<std::size_t>(o.material)][static_cast<std::size_t>(o.surface)] = o.properties;
    }
    // One detector (the shapes prepared for the narrow phase) per vehicle description and
    // contact world, shared through the resources like the contact world.
    // The entry holds the description too, so the address in its key is never reused.
    const std::string key = fmt::format("contact_detector@{}", static_cast<const void*>(&collision_model));
    std::shared_ptr<SharedDetector> shared = resources_ != nullptr ? resources_->share<SharedDetector>(key) : nullptr;
    if (!shared || &shared->detector->world() != contact_world_.get()) {
      shared = std::make_shared<SharedDetector>(
          SharedDetector{vehicle_, std::make_shared<contact::ContactDetector>(collision_model, *contact_world_)});
      if (resources_ != nullptr) resources_->put(key, shared);
    }
    detector_ = shared->detector;
    solver_.emplace(solver_params_);
    const auto capacity = static_cast<std::size_t>(contact::contact_capacity(collision_model));
    contacts_.reserve(capacity);
    contact_forces_.reserve(capacity);
    touching_.assign(collision().shapes.size(), kNoTouch);
    // A vehicle that starts resting on a surface (or slightly in it) settles without an
    // impact event: the initial contacts count as already touching.
    const RigidBodyState rb = model_->rigid_body(x_);
    std::vector<contact::BodyContact> initial;
    const Mat3 R_WB = rb.q_WB.toRotationMatrix();
    detector_->detect(airframe_position_W(rb.p_W, R_WB), R_WB, initial);
    for (const auto& c : initial) touching_[static_cast<std::size_t>(c.shape)] = c.object;
  }
  publish_truth();
}

namespace {

/// Per-thread working memory of one contact step (detected contacts, solver input and
/// output), so that a plant keeps only its persistent contacts (docs/models/contact.md,
/// "Memory"). Fixed size and trivially destructible: it lives in the thread's static TLS
/// block, never on the heap.
struct ContactStepScratch {
  std::array<contact::BodyContact, contact::kMaxBodyContacts> detected;
  std::array<contact::SolverContact, contact::kMaxBodyContacts> solver;
  std::array<contact::ContactImpulse, contact::kMaxBodyContacts> impulses;
};
static_assert(std::is_trivially_destructible_v<ContactStepScratch>);
static_assert(contact::kMaxBodyContacts <= static_cast<int>(contact::kMaxSolverContacts));
thread_local ContactStepScratch t_contact_scratch;

/// A contact persists from the previous step when the same shape touches within this
/// distance of where it touched before, in body axes, with a normal within ~8 deg
/// (Bullet's persistent-manifold matching; its default breaking threshold is 2 cm).
constexpr double kPersistDistanceM = 0.005;
constexpr double kPersistNormalCos = 0.99;

}  // namespace

void MulticopterPlant::resolve_contacts(double time_s, double h) {
  const RigidBodyState rb = model_->rigid_body(x_);
  const Mat3 R_WB = rb.q_WB.toRotationMatrix();
  const Vec3 origin_W = airframe_position_W(rb.p_W, R_WB);
  ContactStepScratch& scratch = t_contact_scratch;
  std::size_t n = 0;
  dropped_contacts_ += detector_->detect(origin_W, R_WB, scratch.detected, n);
  contact_count_ = static_cast<int>(n);
  in_contact_ = n > 0;
  normal_force_N_ = 0.0;
  if (n == 0) {
    std::fill(touching_.begin(), touching_.end(), kNoTouch);
    contacts_.clear();
    contact_forces_.clear();
    last_solve_ = {};
    return;
  }
  // Solver input, warm-started from the previous step's contact forces where a contact
  // persists (each previous contact warms at most one new one).
  std::uint64_t used[(contact::kMaxBodyContacts + 63) / 64] = {};
  for (std::size_t i = 0; i < n; ++i) {
    const contact::BodyContact& c = scratch.detected[i];
    const auto material = static_cast<std::size_t>(collision().shapes[static_cast<std::size_t>(c.shape)].material);
    contact::SolverContact& sc = scratch.solver[i];
    sc = {c.geometry.point_W, c.geometry.normal_W, c.geometry.depth_m,
          pair_table_[material][static_cast<std::size_t>(c.surface)]};
    const Vec3 point_B = R_WB.transpose() * (c.geometry.point_W - origin_W);
    for (std::size_t j = 0; j < contacts_.size(); ++j) {
      const contact::BodyContact& p = contacts_[j];
      if (p.shape != c.shape || (used[j / 64] >> (j % 64) & 1U) != 0) continue;
      if (p.geometry.normal_W.dot(c.geometry.normal_W) < kPersistNormalCos) continue;
      const Vec3 previous_B = contacts_R_WB_.transpose() * (p.geometry.point_W - contacts_origin_W_);
      if ((previous_B - point_B).squaredNorm() > kPersistDistanceM * kPersistDistanceM) continue;
      used[j / 64] |= std::uint64_t{1} << (j % 64);
      sc.warm_normal_Ns = contact_forces_[j].normal_N * h;
      sc.warm_friction_W_Ns = contact_forces_[j].friction_W_N * h;
      break;
    }
  }
  const MassProperties& mp = model_->mass_properties();
  contact::ContactBody body{mp.mass_kg, mp.inertia_inv, rb.p_W, rb.q_WB, rb.v_W, rb.w_B};
  const double kinetic_energy_J = kinetic_energy(mp, rb);
  const std::span<contact::ContactImpulse> impulses(scratch.impulses.data(), n);
  last_solve_ = solver_->solve(body, std::span<const contact::SolverContact>(scratch.solver.data(), n), h, impulses);
  VehicleModel::set_rigid_body(x_, body.p_W, body.v_W, body.q_WB, body.w_B);
  // Keep what fits of this step's contacts for the next warm start and for contacts().
  const std::size_t kept = std::min(n, contacts_.capacity());
  contacts_.assign(scratch.detected.begin(), scratch.detected.begin() + static_cast<std::ptrdiff_t>(kept));
  contact_forces_.resize(kept);
  contacts_origin_W_ = origin_W;
  contacts_R_WB_ = R_WB;
  for (std::size_t i = 0; i < n; ++i) {
    normal_force_N_ += impulses[i].normal_impulse_Ns / h;
    contact_impulse_W_Ns_ += impulses[i].normal_impulse_Ns * scratch.detected[i].geometry.normal_W + impulses[i].friction_impulse_W;
    if (i < kept) contact_forces_[i] = {impulses[i].normal_impulse_Ns / h, impulses[i].friction_impulse_W / h};
  }

  // Impacts: a shape that starts touching an object (seed: "collision objects").
  for (std::size_t s = 0; s < collision().shapes.size(); ++s) {
    double speed = -1.0;
    world::ObjectId object = kNoTouch;
    for (std::size_t i = 0; i < n; ++i) {
      if (static_cast<std::size_t>(scratch.detected[i].shape) != s) continue;
      if (impulses[i].approach_speed_mps > speed) {
        speed = impulses[i].approach_speed_mps;
        object = scratch.detected[i].object;
      }
    }
    const bool new_touch = object != kNoTouch && touching_[s] != object;
    touching_[s] = object;
    if (!new_touch) continue;
    speed = std::max(speed, 0.0);
    max_impact_speed_mps_ = std::max(max_impact_speed_mps_, speed);
    const bool crash = !collision().shapes[s].gear || speed > crash_speed_mps_;
    if (speed < impact_event_speed_mps_ && !crash) continue;
    ++impacts_;
    if (pending_impact_count_ < kMaxPendingImpacts) {
      pending_impacts_[static_cast<std::size_t>(pending_impact_count_++)] =
          ImpactRecord{time_s, static_cast<int>(s), speed, kinetic_energy_J, object, crash};
    } else {
      ++dropped_impacts_;
    }
    if (crash && !crashed_) {
      crashed_ = true;
      if (stop_on_crash_) request_stop(fmt::format("crash: shape '{}' at {:.2f} m/s", collision().shapes[s].name, speed));
    }
  }
}

double MulticopterPlant::contact_bounding_radius_m() const {
  if (!detector_) return 0.0;
  // Shapes sit about the airframe CG; the state's reference point is the combined CG.
  return detector_->bounding_radius_m() + model_->cg_offset_B().norm();
}

contact::ContactBody MulticopterPlant::contact_body() const {
  const RigidBodyState rb = model_->rigid_body(x_);
  const MassProperties& mp = model_->mass_properties();
  return {mp.mass_kg, mp.inertia_inv, rb.p_W, rb.q_WB, rb.v_W, rb.w_B};
}

Vec3 MulticopterPlant::collision_origin_W() const {
  const RigidBodyState rb = model_->rigid_body(x_);
  return airframe_position_W(rb.p_W, rb.q_WB.toRotationMatrix());
}

void MulticopterPlant::apply_contact_response(const contact::ContactBody& body) {
  VehicleModel::set_rigid_body(x_, body.p_W, body.v_W, body.q_WB, body.w_B);
  publish_truth();
}

void MulticopterPlant::record_vehicle_collision(std::string event, double normal_speed_mps) {
  ++impacts_;
  max_impact_speed_mps_ = std::max(max_impact_speed_mps_, normal_speed_mps);
  pending_events_.push_back(std::move(event));
}

void MulticopterPlant::publish_truth() { model_->fill_truth(x_, outputs_, truth_.value()); }

void MulticopterPlant::switch_model(std::shared_ptr<const VehicleModel>& next) {
  // Mass appears or is released without an impulse: the airframe keeps its attitude, body
  // rate and the motion of its points; the combined CG, the state's reference point, moves
  // to where the new CG offset puts it (docs/models.md, "Payload"). Rotor speeds, battery
  // and filters carry over (the layout depends on neither mass nor world).
  const RigidBodyState rb = model_->rigid_body(x_);
  const Mat3 R_WB = rb.q_WB.toRotationMatrix();
  const Vec3 shift_B = next->cg_offset_B() - model_->cg_offset_B();
  const Vec3 w_wrt_earth_B = rb.w_B - R_WB.transpose() * model_->omega_W();
  x_.segment<3>(0) += R_WB * shift_B;
  x_.segment<3>(3) += R_WB * w_wrt_earth_B.cross(shift_B);
  model_.swap(next);
}

void MulticopterPlant::on_parameter_written(std::string_view name) {
  if (name != "payload_kg" && name != "airframe_mass_kg" && name != "world.temperature_offset_K") return;
  // Build first (a rejected value throws before anything changes), then switch.
  std::shared_ptr<const VehicleModel> next = model_for(mass(), false);
  std::shared_ptr<const VehicleModel> after_drop;
  if (drop_.scheduled && !drop_.done) {
    if (drop_.mass_kg > payload_kg_ + 1e-12) {
      throw InputError(fmt::format("{}.payload_kg = {} kg is less than the scheduled payload_drop.mass_kg = {} kg",
                                   this->name(), payload_kg_, drop_.mass_kg));
    }
    after_drop = model_for({airframe_mass_kg_, std::max(0.0, payload_kg_ - drop_.mass_kg)}, false);
  }
  switch_model(next);
  if (after_drop) drop_.model = std::move(after_drop);
  // Algebraic outputs (specific force, currents) at the state with the new model.
  model_->derivative(x_, inputs_, scratch_.k1, &outputs_);
  publish_truth();
}

void MulticopterPlant::step(const runtime::StepContext& ctx) {
  if (drop_.scheduled && !drop_.done && ctx.time_s >= drop_.time_s - 1e-9 * ctx.dt_s) {
    // The payload is released at the start of the first step at or after time_s.
    switch_model(drop_.model);
    payload_kg_ = std::max(0.0, payload_kg_ - drop_.mass_kg);
    drop_.done = true;
    drop_.event_pending = true;
    drop_.done_time_s = ctx.time_s;
  }
  inputs_.throttle = actuators_.get().motor;
  const Vec3& p_W = x_.segment<3>(0);
  inputs_.wind_W = model_->wind_to_W(wind_.get(), p_W);
  const double h = ctx.dt_s / substeps_;
  contact_impulse_W_Ns_.setZero();
  const VehicleModel& model = *model_;
  auto f = [&model, this](const StateVector& x, StateVector& x_dot) { model.derivative(x, inputs_, x_dot); };
  for (int s = 0; s < substeps_; ++s) {
    integrate_step(integrator_, f, x_, h, scratch_);
    VehicleModel::normalize(x_);
    // Rotors do not reverse (motor.hpp): undo an RK4 overshoot through zero.
    const StateLayout& layout = model.layout();
    for (int i = 0; i < layout.rotors; ++i) x_[layout.rotor_speed + i] = std::max(0.0, x_[layout.rotor_speed + i]);
    // Collision detection and correction after each integration step (seed Fig. 1).
    if (detector_) resolve_contacts(ctx.time_s + (s + 1) * h, h);
  }
  ++steps_;
  if (!x_.allFinite()) {
    throw InternalError(fmt::format("{}: non-finite state at t = {} s (step {}); last finite inputs: throttle[0] = {}",
                                    name(), ctx.time_s + ctx.dt_s, steps_, inputs_.throttle[0]));
  }
  // Algebraic outputs (currents, voltages, thrusts) at the new state.
  model.derivative(x_, inputs_, scratch_.k1, &outputs_);
  publish_truth();
  if (contact_enabled_) {
    // The contact impulses of this step act as their mean force over the step: part of
    // what an accelerometer senses (a vehicle resting on its skids reads 1 g up, an impact
    // a spike). The derivative's specific force holds aerodynamic and rotor forces only.
    msg::VehicleTruth& t = truth_.value();
    t.specific_force_flu_mps2 +=
        t.attitude_enu_flu.conjugate() * (contact_impulse_W_Ns_ / (ctx.dt_s * model.mass_properties().mass_kg));
  }
  if (model.layout().battery_charge >= 0) {
    min_battery_voltage_V_ = std::min(min_battery_voltage_V_, outputs_.bus_voltage_V);
    const BatteryParams& battery = model.params().battery;
    const double cutoff = battery.cell_cutoff_voltage_V * battery.cells_series;
    if (!battery_cutoff_reported_ && outputs_.bus_voltage_V < cutoff) {
      battery_cutoff_reported_ = true;
      pending_events_.push_back(fmt::format("battery voltage {:.2f} V below cutoff {:.2f} V (state of charge {:.3f})",
                                            outputs_.bus_voltage_V, cutoff, model.battery_soc(x_)));
    }
  }
}

void MulticopterPlant::drain_events(std::vector<std::string>& out) {
  if (drop_.event_pending) {
    out.push_back(fmt::format("payload drop: {:.1f} kg at t={:.1f} s", drop_.mass_kg, drop_.done_time_s));
    drop_.event_pending = false;
  }
  for (auto& e : pending_events_) out.push_back(std::move(e));
  pending_events_.clear();
  for (int i = 0; i < pending_impact_count_; ++i) {
    const ImpactRecord& r = pending_impacts_[static_cast<std::size_t>(i)];
    const contact::CollisionShape& shape = collision().shapes[static_cast<std::size_t>(r.shape)];
    std::string what = "the ground (z = 0)";
    if (r.object != contact::kAnalyticGround && world_resource_ != nullptr) {
      const world::ObjectInfo& o = world_resource_->object(r.object);
      what = fmt::format("{} '{}' (feature '{}')", world::to_string(o.kind), o.name, o.feature_id);
    }
    out.push_back(fmt::format("{} at t = {:.3f} s: shape '{}'{} hit {} at {:.2f} m/s normal speed, kinetic energy {:.1f} J",
                              r.crash ? "crash" : "impact", r.time_s, shape.name, shape.gear ? " (gear)" : "", what,
                              r.normal_speed_mps, r.kinetic_energy_J));
  }
  if (dropped_impacts_ > 0) out.push_back(fmt::format("{} further impacts not listed", dropped_impacts_));
  pending_impact_count_ = 0;
  dropped_impacts_ = 0;
}

void MulticopterPlant::report_metrics(std::vector<std::pair<std::string, double>>& out) const {
  if (!model_) return;
  const msg::VehicleTruth& t = truth_.value();
  out.emplace_back("dynamics_steps", static_cast<double>(steps_));
  out.emplace_back("final_altitude_m", t.position_enu_m.z());
  if (contact_enabled_) {
    out.emplace_back("impacts", static_cast<double>(impacts_));
    out.emplace_back("max_impact_speed_mps", max_impact_speed_mps_);
    out.emplace_back("crashed", crashed_ ? 1.0 : 0.0);
    if (dropped_contacts_ > 0) out.emplace_back("dropped_contacts", static_cast<double>(dropped_contacts_));
  }
  if (model_->layout().energy >= 0) {
    out.emplace_back("energy_used_J", t.energy_used_J);
    out.emplace_back("energy_used_Wh", t.energy_used_J / 3600.0);
  }
  if (model_->layout().battery_charge >= 0) {
    out.emplace_back("min_battery_voltage_V", min_battery_voltage_V_);
    out.emplace_back("final_battery_soc", t.battery_soc);
  }
}

}  // namespace canyon::models
