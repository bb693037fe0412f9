#include "canyon/sim/simulation.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <fstream>
#include <thread>
#include <typeindex>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "canyon/core/error.hpp"
#include "canyon/models/vehicle/vehicle_catalog.hpp"
#include "canyon/models/world/world.hpp"
#include "canyon/core/units.hpp"
#include "canyon/models/earth/geo_position.hpp"
#include "canyon/models/earth/wgs84.hpp"
#include "canyon/messages/vehicle_messages.hpp"
#include "canyon/sim/vehicle_contact_hook.hpp"
#include "canyon/sim/world_config.hpp"

namespace canyon::sim {

namespace {

namespace fs = std::filesystem;

// Top-level keys of a scenario; a `--set` whose first component is one of these edits the
// configuration tree instead of a runtime variable.
const std::vector<std::string> kTopLevelKeys = {
    "scenario", "plugins",  "rate_groups", "modules", "connections", "set",   "logs",
    "include",  "world",    "templates",   "vehicles", "fleets",     "sites", "separation",
    "tracks",   "vehicle_logs"};

/// Fleet-wide statistics of each per-vehicle metric (over the vehicles that report it).
struct FleetAggregate {
  struct Stat {
    std::size_t count = 0;
    double sum = 0.0;
    double min = std::numeric_limits<double>::infinity();
    double max = -std::numeric_limits<double>::infinity();
  };
  std::map<std::string, Stat> stats;  // ordered: the summary is deterministic

  void add(const std::string& key, double value) {
    Stat& s = stats[key];
    ++s.count;
    s.sum += value;
    s.min = std::min(s.min, value);
    s.max = std::max(s.max, value);
  }

  nlohmann::ordered_json to_json(std::size_t vehicles, const Simulation::MissionSummary& missions) const {
    nlohmann::ordered_json j;
    j["vehicles"] = vehicles;
    if (missions.missions > 0) {
      j["missions"] = missions.missions;
      j["missions_complete"] = missions.complete;
      j["mission_success_rate"] = static_cast<double>(missions.complete) / static_cast<double>(missions.missions);
    }
    if (const auto it = stats.find("crashed"); it != stats.end()) j["crashed"] = it->second.sum;
    auto& metrics = j["metrics"];
    metrics = nlohmann::ordered_json::object();
    for (const auto& [key, s] : stats) {
      metrics[key] = {{"vehicles", s.count}, {"mean", s.sum / static_cast<double>(s.count)},
                      {"min", s.min}, {"max", s.max}, {"sum", s.sum}};
    }
    return j;
  }
};

/// Reasons for incomplete missions listed in summary.json (the count is always there).
constexpr std::size_t kMaxListedReasons = 50;
/// Worker threads a run may ask for (a pool larger than this is a typo, not a machine).
constexpr int kMaxWorkers = 256;

/// A latitude/longitude position `{latitude_deg, longitude_deg, altitude_msl_m |
/// altitude_agl_m}` in local ENU (models/earth/geo_position.hpp). Without an altitude it
/// stands on the ground: `height_m` (the template's start height) above it.
Eigen::Vector3d geodetic_to_enu_position(const config::Node& node, const models::Geodetic& origin,
                                         const models::GroundHeight& ground_at, double height_m) {
  if (node.is_map() && node.find("altitude_msl_m") == nullptr && node.find("altitude_agl_m") == nullptr) {
    config::Node on_ground = node;
    on_ground.set("altitude_agl_m", config::Node::scalar(fmt::format("{:.17g}", height_m), false, node.location()));
    return models::decode_position(on_ground, origin, ground_at).p_enu_m;
  }
  return models::decode_position(node, origin, ground_at).p_enu_m;
}

// The entries of an optional map section; an empty section (`logs:` with nothing under
// it) is an empty map.
const std::vector<config::Node::Entry>& entries_of(const config::Node* node) {
  static const std::vector<config::Node::Entry> kNone;
  return node != nullptr && node->is_map() ? node->entries() : kNone;
}

bool is_config_path(const std::string& assignment) {
  const auto end = assignment.find_first_of(".[=");
  const std::string head = assignment.substr(0, end);
  for (const auto& k : kTopLevelKeys) {
    if (k == head) return true;
  }
  return false;
}

std::pair<std::string, std::string> split_assignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(SourceLocation{"--set", 0, 0, assignment},
                     "expected path=value, e.g. --set uav1.payload_kg=2");
  }
  return {assignment.substr(0, eq), assignment.substr(eq + 1)};
}

double parse_set_value(const std::string& text, const SourceLocation& where) {
  if (text == "true") return 1.0;
  if (text == "false") return 0.0;
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty()) {
    throw InputError(where, "expected a number or true/false, got '" + text + "'");
  }
  return v;
}

}  // namespace

std::vector<fs::path> default_search_paths() {
  std::vector<fs::path> out;
  if (const char* env = std::getenv("CANYON_DATA_PATH")) out.emplace_back(env);
  out.emplace_back(fs::current_path());
  out.emplace_back(CANYON_SOURCE_DIR);
  return out;
}

Simulation::~Simulation() = default;

std::unique_ptr<Simulation> Simulation::from_file(const fs::path& file, const RunOptions& options,
                                                  runtime::ModuleFactory& factory) {
  config::LoadOptions load;
  load.search_paths = default_search_paths();
  if (!fs::exists(file)) throw InputError(SourceLocation{file.string()}, "scenario file not found");
  config::Node root = config::load_file(file, load);
  std::unique_ptr<Simulation> sim(new Simulation());
  sim->build(std::move(root), file.parent_path(), options, factory);
  return sim;
}

std::unique_ptr<Simulation> Simulation::from_string(std::string_view yaml, const std::string& name,
                                                    const RunOptions& options,
                                                    runtime::ModuleFactory& factory) {
  config::LoadOptions load;
  load.search_paths = default_search_paths();
  config::Node root = config::parse_string(yaml, name, load);
  std::unique_ptr<Simulation> sim(new Simulation());
  sim->build(std::move(root), fs::current_path(), options, factory);
  return sim;
}

void Simulation::build(config::Node root, const fs::path& base_dir, const RunOptions& options,
                       runtime::ModuleFactory& factory) {
  std::vector<std::pair<std::string, SourceLocation>> variable_sets;
  for (const auto& assignment : options.sets) {
    const SourceLocation where{"--set", 0, 0, assignment.substr(0, assignment.find('='))};
    if (is_config_path(assignment)) {
      config::apply_override(root, assignment, where);
    } else {
      variable_sets.emplace_back(assignment, where);
    }
  }
  root_ = std::move(root);
  // Sections the vehicle expansion writes into exist before any reader points into the
  // tree, so adding them later cannot move the nodes readers hold.
  for (const char* key : {"modules", "connections", "set", "logs"}) {
    if (root_.find(key) == nullptr) root_.set(key, config::Node::map(SourceLocation{"<scenario>", 0, 0, key}));
  }
  config::MapReader top(root_);
  for (const auto& key : vehicle_section_keys()) top.allow(key);
  top.allow("modules");  // read module by module in build_modules
  fleet_config_ = read_fleet_monitor_config(top.has("separation") ? &top.node("separation") : nullptr,
                                            top.has("tracks") ? &top.node("tracks") : nullptr);
  read_scenario_section(top, options);
  const std::vector<fs::path> search = default_search_paths();
  load_plugins(top, base_dir, search, factory);
  // Every vehicle file parsed once, shared by plants and flight software (vehicle_catalog.hpp).
  resources_.put<models::VehicleCatalog>(models::kVehicleCatalogResource, std::make_shared<models::VehicleCatalog>());
  // The world comes before the modules: sensors, contact and wind read it as the shared
  // resource "world" (docs/scenarios.md, "World"); vehicle positions may be geodetic.
  if (top.has("world")) {
    auto world = top.map("world");
    build_world_section(world, base_dir, search);
  }
  vehicles_ = expand_vehicles(root_, seed_, position_decoder());
  build_rate_groups(top);
  build_modules(base_dir, search, factory);
  build_connections(top);
  scheduler_->register_variables();
  apply_sets(top, variable_sets);
  auto logs = top.map("logs");
  build_logs(logs);
  top.finish();
  // The modules are built: their configuration (tens of kB per vehicle of a fleet, every
  // value with its file and line) is no longer read. `canyon describe` reads the files.
  root_.set("modules", config::Node::map(SourceLocation{"<built>", 0, 0, "modules"}));
}

void Simulation::read_scenario_section(config::MapReader& top, const RunOptions& options) {
  auto scenario = top.map("scenario");
  name_ = scenario.required<std::string>("name");
  const auto file_duration = scenario.maybe<double>("duration_s", {.min = 0.0, .min_exclusive = true});
  if (!options.duration_s && !file_duration) {
    throw InputError(scenario.location(), "missing required key 'duration_s' (or give --duration)");
  }
  duration_s_ = options.duration_s ? *options.duration_s : *file_duration;
  if (!(duration_s_ > 0.0) || !std::isfinite(duration_s_)) {
    throw InputError(SourceLocation{"--duration"}, "duration must be positive");
  }
  seed_ = options.seed.value_or(
      static_cast<std::uint64_t>(scenario.optional<int>("seed", 1, {.min = 0})));
  const int base_rate = scenario.optional<int>("base_rate_hz", 1000, {.min = 1, .max = 1000000});
  workers_ = options.workers.value_or(scenario.optional<int>("workers", 1, {.min = 1, .max = 256}));
  if (workers_ < 1 || workers_ > kMaxWorkers) {
    throw InputError(SourceLocation{"--workers"}, fmt::format("workers must be 1 to {}, got {}", kMaxWorkers, workers_));
  }
  scenario.optional<std::string>("description", "");
  realtime_ = options.realtime;
  realtime_factor_ = options.realtime_factor;
  write_outputs_ = options.write_outputs;
  out_dir_ = options.out_dir.value_or(fs::path("out") / name_);
  scheduler_ = std::make_unique<runtime::Scheduler>(base_rate);
  end_tick_ = scheduler_->ticks_for(duration_s_);
}

void Simulation::load_plugins(config::MapReader& top, const fs::path& base_dir, const std::vector<fs::path>& search,
                              runtime::ModuleFactory& factory) {
  if (!top.has("plugins")) return;
  for (const auto& item : top.sequence("plugins")) {
    const std::string path = config::decode<std::string>(item);
    runtime::ModuleSpec locator{"", top, base_dir, search};
    // Plugins are also looked up beside the canyon binary's libraries (build/lib).
    locator.search_paths.push_back(fs::path(CANYON_BINARY_LIB_DIR));
    fs::path resolved;
    try {
      resolved = locator.resolve(path, item.location());
    } catch (const InputError&) {
      throw InputError(item.location(), "plugin '" + path + "': file not found");
    }
    try {
      runtime::load_plugin(resolved.string(), factory);
    } catch (const InputError& e) {
      throw InputError(item.location(), e.what());
    }
  }
}

void Simulation::build_world_section(config::MapReader& world, const fs::path& base_dir,
                                     const std::vector<fs::path>& search) {
  runtime::ModuleSpec locator{"", world, base_dir, search};
  WorldLoadResult loaded = build_world(world, locator);
  world_info_ = WorldInfo{loaded.source, loaded.world->count(models::world::ObjectKind::kBuilding),
                          loaded.world->objects().size(), loaded.report.warnings.size(), loaded.load_time_s};
  // The first import warnings go to the summary; `canyon world FILE --warnings` lists all.
  const auto& warnings = loaded.report.warnings;
  for (std::size_t i = 0; i < warnings.size() && i < kMaxListedWarnings; ++i) {
    world_warnings_.push_back(warnings[i].file + ": " + warnings[i].feature_id + ": " + warnings[i].message);
  }
  // One place for the geodetic origin: the world's (its `origin:` or the city file's
  // centre). The plant, the estimator and geodetic positions read it from here.
  resources_.put<models::Geodetic>("origin", std::make_shared<models::Geodetic>(loaded.world->origin()));
  resources_.put<models::world::World>("world", loaded.world);
  if (loaded.traffic) {
    // Actors move in a serial tick hook, never while a module queries the world. Their
    // poses are a function of time alone, so the update rate changes nothing but how
    // finely sensors see them move.
    resources_.put<models::world::Traffic>("traffic", loaded.traffic);
    const std::int64_t period = std::max<std::int64_t>(1, scheduler_->ticks_for(loaded.traffic_period_s));
    auto poses = std::make_shared<std::vector<models::world::ActorPose>>();
    poses->reserve(loaded.traffic->size());
    scheduler_->add_tick_hook([world = loaded.world, traffic = loaded.traffic, poses, period](
                                  std::int64_t tick, double time_s) {
      if (tick % period != 0) return;
      traffic->poses_at(time_s, *poses);
      world->update_actors(*poses);
    });
  }
}

PositionDecoder Simulation::position_decoder() const {
  const auto* world = resources_.find<models::world::World>("world");
  const auto* origin = resources_.find<models::Geodetic>("origin");
  return [world, origin](const config::Node& node, double height_m) -> Eigen::Vector3d {
    auto ground_at = [world](double x, double y) {
      if (world == nullptr) return 0.0;
      return world->terrain().height_at(x, y).value_or(0.0);
    };
    if (node.is_sequence()) {
      const auto& items = node.items();
      if (items.size() == 2) {
        const double x = config::decode<double>(items[0]);
        const double y = config::decode<double>(items[1]);
        return {x, y, ground_at(x, y) + height_m};
      }
      // A ground point given with its height (a roof, a platform).
      const Eigen::Vector3d p = config::decode<Eigen::Vector3d>(node);
      return {p.x(), p.y(), p.z() + height_m};
    }
    if (origin == nullptr) {
      throw InputError(node.location(), "a latitude/longitude position needs the scenario's origin (world: origin:)");
    }
    return geodetic_to_enu_position(node, *origin, ground_at, height_m);
  };
}

void Simulation::build_rate_groups(config::MapReader& top) {
  auto groups = top.map("rate_groups");
  for (const auto& [group_name, group_node] : entries_of(root_.find("rate_groups"))) {
    auto g = groups.map(group_name);
    const double rate = g.required<double>("rate_hz", {.min = 0.0, .min_exclusive = true});
    const int offset = g.optional<int>("offset_ticks", 0, {.min = 0});
    try {
      scheduler_->add_rate_group(group_name, rate, offset);
    } catch (const InputError& e) {
      throw InputError(group_node.location(), e.what());
    }
  }
}

void Simulation::build_modules(const fs::path& base_dir, const std::vector<fs::path>& search,
                               runtime::ModuleFactory& factory) {
  // One reader per module (not one over the whole section): a fleet has tens of thousands.
  for (const auto& [module_name, module_node] : entries_of(root_.find("modules"))) {
    if (!module_node.is_map()) throw InputError(module_node.location(), "module '" + module_name + "': expected a map");
    config::MapReader m(module_node);
    const std::string type = m.required<std::string>("type");
    const std::string group = m.required<std::string>("rate_group");
    const runtime::ModuleTypeInfo* info = factory.find(type);
    if (info == nullptr) {
      const std::string hint = factory.suggest(type);
      throw InputError(m.location(), "unknown module type '" + type + "'" +
                                         (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                                         "; `canyon list` shows the available types");
    }
    auto params = m.optional_map("params");
    runtime::ModuleSpec spec{module_name, params, base_dir, search};
    spec.resources = &resources_;
    spec.vehicle = vehicles_.vehicle_of(module_name);
    // A vehicle's files (scans, images) go with its logs, under <out>/<vehicle>/.
    spec.out_dir = spec.vehicle != nullptr ? out_dir_ / spec.vehicle->name : out_dir_;
    std::unique_ptr<runtime::Module> module;
    try {
      module = info->create(spec);
    } catch (const InputError& e) {
      if (e.where()) throw;
      throw InputError(params.location(), e.what());
    }
    try {
      scheduler_->add_module(std::move(module), group);
    } catch (const InputError& e) {
      throw InputError(module_node.location(), e.what());
    }
    m.finish();
  }
}

void Simulation::build_connections(config::MapReader& top) {
  // connections: a map from each input to the output that feeds it. Keyed by the input
  // (an input has exactly one source), so fragments merge and a scenario can rewire one.
  const config::Node& conns = top.node("connections");
  if (!conns.is_map() && !conns.is_null()) {
    throw InputError(conns.location(), "expected a map 'module.input: module.output'");
  }
  for (const auto& [input, source] : entries_of(&conns)) {
    const std::string output = config::decode<std::string>(source);
    try {
      scheduler_->connect(output, input);
    } catch (const InputError& e) {
      throw InputError(source.location(), e.what());
    }
  }
}

void Simulation::apply_sets(config::MapReader& top,
                            const std::vector<std::pair<std::string, SourceLocation>>& variable_sets) {
  const config::Node& sets = top.node("set");
  if (!sets.is_map() && !sets.is_null()) throw InputError(sets.location(), "set: expected a map 'path: value'");
  for (const auto& [path, value] : entries_of(&sets)) {
    if (!value.is_scalar()) throw InputError(value.location(), "expected a number or true/false");
    const double v = value.text() == "true"    ? 1.0
                     : value.text() == "false" ? 0.0
                                               : config::decode<double>(value);
    try {
      scheduler_->registry().write(path, v);
    } catch (const InputError& e) {
      throw InputError(value.location(), e.what());
    }
  }
  for (const auto& [assignment, where] : variable_sets) {
    const auto [path, text] = split_assignment(assignment);
    try {
      scheduler_->registry().write(path, parse_set_value(text, where));
    } catch (const InputError& e) {
      if (e.where()) throw;
      throw InputError(where, e.what());
    }
  }
}

void Simulation::build_logs(config::MapReader& logs) {
  for (const auto& [log_name, log_node] : entries_of(root_.find("logs"))) {
    auto l = logs.map(log_name);
    const std::string file = l.optional<std::string>("file", log_name + ".csv");
    const double rate = l.required<double>("rate_hz", {.min = 0.0, .min_exclusive = true});
    const double period = static_cast<double>(scheduler_->base_rate_hz()) / rate;
    const auto period_ticks = static_cast<std::int64_t>(std::llround(period));
    if (period_ticks < 1 || std::abs(period - static_cast<double>(period_ticks)) > 1e-9 * period) {
      throw InputError(l.location(), "rate_hz " + std::to_string(rate) +
                                         " is not a whole number of base ticks");
    }
    std::vector<io::LogColumn> columns;
    if (l.has("variables")) {
      for (const auto& item : l.sequence("variables")) {
        const std::string pattern = config::decode<std::string>(item);
        const auto matched = scheduler_->registry().match(pattern);
        if (matched.empty()) {
          const std::string hint = scheduler_->registry().suggest(pattern);
          throw InputError(item.location(), "no variable matches '" + pattern + "'" +
                                                (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
        }
        for (const runtime::Variable* v : matched) {
          columns.push_back({v->path(), v, {}});
        }
      }
    }
    if (l.has("columns")) {
      for (auto& c : l.maps("columns")) {
        io::LogColumn col;
        const std::string var = c.required<std::string>("variable");
        col.header = c.optional<std::string>("name", var);
        col.variable = scheduler_->registry().find(var);
        if (col.variable == nullptr) {
          const std::string hint = scheduler_->registry().suggest(var);
          throw InputError(c.location(), "unknown variable '" + var + "'" +
                                             (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
        }
        const std::string unit = c.optional<std::string>("unit", "");
        const auto conversion = units::lookup(unit);
        if (!conversion) throw InputError(c.location(), "unknown unit '" + unit + "'");
        col.conversion = *conversion;
        columns.push_back(std::move(col));
      }
    }
    if (columns.empty()) throw InputError(l.location(), "log '" + log_name + "' has no columns");
    if (write_outputs_) {
      loggers_.push_back(std::make_unique<io::CsvLogger>(out_dir_ / file, std::move(columns),
                                                         period_ticks));
    }
  }
}

void Simulation::start_fleet_monitor() {
  std::vector<const msg::VehicleTruth*> truths;
  std::vector<std::string> names;
  std::vector<double> start_z_m;
  for (const auto& v : vehicles_.vehicles) {
    const runtime::Module* plant = scheduler_->find_module(v->name);
    const runtime::OutputBase* out = plant != nullptr ? plant->find_output("truth") : nullptr;
    if (out == nullptr || out->type() != std::type_index(typeid(msg::VehicleTruth))) continue;
    truths.push_back(static_cast<const msg::VehicleTruth*>(out->published_ptr()));
    names.push_back(v->name);
    start_z_m.push_back(v->start_position_enu_m.z());
  }
  fleet_ = std::make_unique<FleetMonitor>(fleet_config_, std::move(truths), std::move(names), std::move(start_z_m),
                                          scheduler_->base_rate_hz(),
                                          write_outputs_ ? out_dir_ / "fleet_tracks.csv" : fs::path());
  scheduler_->add_tick_hook([fleet = fleet_.get()](std::int64_t tick, double time_s) { fleet->on_tick(tick, time_s); });
}

void Simulation::initialize() {
  scheduler_->initialize(seed_, workers_);
  start_fleet_monitor();
  // Vehicles collide with each other: a serial pass after every plant step (docs/models/contact.md).
  add_vehicle_contact_hook(*scheduler_, vehicles_, resources_);
  // Written with the logs, not while building: a build that fails leaves no files.
  if (write_outputs_) {
    if (const auto* world = resources_.find<models::world::World>("world")) write_footprints(*world);
  }
  for (auto& logger : loggers_) {
    logger->write_header();
    logger->write_row(0.0);
  }
  collect_events();
  wall_start_ = std::chrono::steady_clock::now();
  initialized_ = true;
}

void Simulation::write_footprints(const models::world::World& world) const {
  // Building outlines in local ENU for the plan-view plot (python/canyon_plot.py); the
  // georeferenced export is `canyon world --geojson`.
  nlohmann::json buildings = nlohmann::json::array();
  for (const auto& b : world.buildings()) {
    nlohmann::json outlines = nlohmann::json::array();
    for (const auto& polygon : b.polygons) {
      nlohmann::json ring = nlohmann::json::array();
      for (const auto& q : polygon.outer) ring.push_back({std::round(q.x() * 100.0) / 100.0, std::round(q.y() * 100.0) / 100.0});
      outlines.push_back(std::move(ring));
    }
    buildings.push_back({{"object", b.object}, {"z_top_m", b.z_top_m}, {"outlines", std::move(outlines)}});
  }
  fs::create_directories(out_dir_);
  std::ofstream out(out_dir_ / "world_footprints.json");
  out << nlohmann::json{{"frame", "local ENU [m]"}, {"buildings", std::move(buildings)}}.dump() << "\n";
  if (!out) throw InputError(SourceLocation{(out_dir_ / "world_footprints.json").string()}, "cannot write the footprints");
}

void Simulation::collect_events() {
  if (fleet_) {
    event_scratch_.clear();
    fleet_->drain_events(event_scratch_);
    for (auto& text : event_scratch_) events_.push_back({scheduler_->time_s(), "separation: " + text});
  }
  for (const auto& m : scheduler_->modules()) {
    event_scratch_.clear();
    m->drain_events(event_scratch_);
    for (auto& text : event_scratch_) {
      events_.push_back({scheduler_->time_s(), m->name() + ": " + text});
    }
    if (!stopped_by_ && m->stop_request() != nullptr) {
      stopped_by_ = m->name() + ": " + *m->stop_request();
      events_.push_back({scheduler_->time_s(), "run ended by " + *stopped_by_});
    }
  }
}

void Simulation::step() {
  if (!initialized_) initialize();
  const std::int64_t tick = scheduler_->tick();
  scheduler_->step();
  const double t = scheduler_->time_s();
  for (auto& logger : loggers_) logger->after_tick(tick, t);
  // Events come from modules' steps and from the tick hooks that follow them (the
  // vehicle-contact pass runs at the start of the tick after a plant step): a fleet has
  // thousands of modules, so not on the idle ticks in between.
  const bool ran = scheduler_->last_step_ran_modules();
  if (ran || previous_tick_ran_modules_) collect_events();
  previous_tick_ran_modules_ = ran;
  if (realtime_) {
    const auto target = wall_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                          std::chrono::duration<double>(t / realtime_factor_));
    std::this_thread::sleep_until(target);
  }
}

RunStatus Simulation::run() {
  try {
    if (!initialized_) initialize();
    while (scheduler_->tick() < end_tick_ && !stopped_by_) step();
  } catch (const InternalError& e) {
    finish(RunStatus::kFailed, e.what());
    return status_;
  } catch (const InputError&) {
    // Bad input found during initialisation (e.g. a mission condition on an unknown
    // variable): no summary claims a run; the caller reports the error.
    throw;
  } catch (const std::exception& e) {
    finish(RunStatus::kFailed, e.what());
    return status_;
  }
  finish(RunStatus::kCompleted);
  return status_;
}

void Simulation::finish(RunStatus status, const std::string& diagnostic) {
  wall_time_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  status_ = status;
  if (!write_outputs_) return;
  if (fleet_) fleet_->finish(status == RunStatus::kCompleted);
  for (auto& logger : loggers_) {
    // A completed run renames its logs; a failed one keeps what it wrote as *.partial.
    if (status == RunStatus::kCompleted) {
      logger->finish();
    } else {
      logger->abandon();
    }
  }
  write_summary(status, diagnostic);
}

void Simulation::write_summary(RunStatus status, const std::string& diagnostic) const {
  nlohmann::ordered_json j;
  j["scenario"] = name_;
  j["status"] = status == RunStatus::kCompleted ? "completed" : "failed";
  if (!diagnostic.empty()) j["diagnostic"] = diagnostic;
  // A run that reached its end time has not necessarily flown its missions.
  const MissionSummary missions = mission_summary();
  if (missions.missions > 0) {
    j["mission_complete"] = missions.complete == missions.missions;
    j["missions"] = {{"total", missions.missions}, {"complete", missions.complete}};
    if (!missions.incomplete.empty()) {
      nlohmann::ordered_json reasons = nlohmann::ordered_json::array();
      for (std::size_t i = 0; i < missions.incomplete.size() && i < kMaxListedReasons; ++i) reasons.push_back(missions.incomplete[i]);
      j["mission_incomplete_reason"] = reasons;
    }
  }
  j["seed"] = seed_;
  j["duration_s"] = scheduler_->time_s();
  if (stopped_by_) j["ended_by"] = *stopped_by_;
  if (world_info_) {
    j["world"] = {{"source", world_info_->source},
                  {"buildings", world_info_->buildings},
                  {"objects", world_info_->objects},
                  {"import_warnings", world_info_->warnings},
                  {"first_import_warnings", world_warnings_},
                  {"load_time_s", world_info_->load_time_s}};
  }
  j["requested_duration_s"] = duration_s_;
  j["base_ticks"] = scheduler_->tick();
  j["base_rate_hz"] = scheduler_->base_rate_hz();
  j["wall_time_s"] = wall_time_s_;
  j["realtime_factor"] = wall_time_s_ > 0.0 ? scheduler_->time_s() / wall_time_s_ : 0.0;
  auto& groups = j["rate_groups"];
  for (const auto& g : scheduler_->rate_groups()) {
    groups[g->name] = {{"rate_hz", g->rate_hz},
                       {"steps", (scheduler_->tick() - g->offset_ticks + g->period_ticks - 1) /
                                     g->period_ticks}};
  }
  auto& metrics = j["metrics"];
  metrics = nlohmann::ordered_json::object();
  std::vector<std::pair<std::string, double>> figures;
  for (const auto& m : scheduler_->modules()) {
    figures.clear();
    m->report_metrics(figures);
    for (const auto& [key, value] : figures) metrics[m->name() + "." + key] = value;
  }
  write_vehicle_summaries(j, missions);
  auto& events = j["events"];
  events = nlohmann::ordered_json::array();
  for (const auto& e : events_) events.push_back({{"time_s", e.time_s}, {"event", e.text}});
  auto& logs = j["logs"];
  logs = nlohmann::ordered_json::array();
  if (status == RunStatus::kCompleted) {
    for (const auto& l : loggers_) logs.push_back({{"file", l->path().lexically_relative(out_dir_).generic_string()}, {"rows", l->rows()}});
  }
  fs::create_directories(out_dir_);
  std::ofstream out(out_dir_ / "summary.json");
  out << j.dump(2) << '\n';
}

}  // namespace canyon::sim

namespace canyon::sim {

Simulation::MissionSummary Simulation::mission_summary() const {
  MissionSummary out;
  for (const auto& m : scheduler_->modules()) {
    const auto outcome = m->mission_outcome();
    if (!outcome) continue;
    ++out.missions;
    if (outcome->complete) {
      ++out.complete;
    } else {
      out.incomplete.push_back(m->name() + ": " + outcome->detail +
                               (stopped_by_ ? " (run ended by " + *stopped_by_ + ")" : " (end time reached)"));
    }
  }
  return out;
}

void Simulation::write_vehicle_summaries(nlohmann::ordered_json& j, const MissionSummary& missions) const {
  if (vehicles_.vehicles.empty()) return;
  // Per vehicle: its template, fleet, mission outcome and module metrics (without the
  // vehicle prefix); then the fleet's aggregates.
  nlohmann::ordered_json per_vehicle = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < vehicles_.vehicles.size(); ++i) {
    nlohmann::ordered_json v;
    v["template"] = vehicles_.template_of[i];
    if (!vehicles_.fleet_of[i].empty()) v["fleet"] = vehicles_.fleet_of[i];
    const auto& p = vehicles_.vehicles[i]->start_position_enu_m;
    v["start_position_enu_m"] = {p.x(), p.y(), p.z()};
    v["metrics"] = nlohmann::ordered_json::object();
    per_vehicle[vehicles_.vehicles[i]->name] = std::move(v);
  }
  FleetAggregate fleet;
  std::vector<std::pair<std::string, double>> figures;
  for (const auto& m : scheduler_->modules()) {
    const runtime::VehicleContext* vehicle = vehicles_.vehicle_of(m->name());
    if (vehicle == nullptr) continue;
    auto& v = per_vehicle[vehicle->name];
    const std::string local = m->name() == vehicle->name ? "" : m->name().substr(vehicle->name.size() + 1) + ".";
    figures.clear();
    m->report_metrics(figures);
    for (const auto& [key, value] : figures) {
      v["metrics"][local + key] = value;
      fleet.add(local + key, value);
    }
    if (const auto outcome = m->mission_outcome()) {
      v["mission_complete"] = outcome->complete;
      if (!outcome->complete) v["mission_incomplete_reason"] = outcome->detail;
    }
  }
  if (fleet_) {
    for (std::size_t i = 0; i < vehicles_.vehicles.size(); ++i) {
      if (const auto d = fleet_->vehicle_min_separation_m(i)) per_vehicle[vehicles_.vehicles[i]->name]["min_separation_m"] = *d;
    }
    if (fleet_->separation() != nullptr) j["separation"] = fleet_->separation_summary();
  }
  j["vehicles"] = std::move(per_vehicle);
  j["fleet"] = fleet.to_json(vehicles_.vehicles.size(), missions);
}

}  // namespace canyon::sim
