#include "canyon/gnc/fms/fms_module.hpp"

#include <cmath>
#include <functional>

#include <fmt/format.h>

#include "canyon/core/text.hpp"
#include "canyon/core/units.hpp"
#include "canyon/gnc/fcs/flight_control.hpp"
#include "canyon/models/earth/geo_position.hpp"
#include "canyon/models/world/world.hpp"
#include "canyon/runtime/resources.hpp"

namespace canyon::gnc {

namespace {

using config::MapReader;
using msg::HdgMode;
using msg::LatMode;
using msg::LonMode;
using msg::ThrMode;

// Custom-state targets: key, unit scale to SI.
struct TargetKey {
  std::string_view key;
  double scale;
};
constexpr TargetKey kTargetKeys[] = {
    {"heading_deg", M_PI / 180.0}, {"altitude_m", 1.0},      {"vertical_speed_mps", 1.0},
    {"roll_deg", M_PI / 180.0},    {"pitch_deg", M_PI / 180.0}, {"forward_speed_mps", 1.0},
    {"lateral_speed_mps", 1.0},    {"next_wp_speed_mps", 1.0}};

void set_target(int field, double v, msg::AutopilotCommands& ap) {
  v *= kTargetKeys[field].scale;
  switch (field) {
    case 0: ap.heading_cmd_rad = v; break;
    case 1: ap.altitude_cmd_m = v; break;
    case 2: ap.vertical_speed_cmd_mps = v; break;
    case 3: ap.roll_cmd_rad = v; break;
    case 4: ap.pitch_cmd_rad = v; break;
    case 5: ap.forward_speed_cmd_mps = v; break;
    case 6: ap.lateral_speed_cmd_mps = v; break;
    case 7: ap.next_wp_speed_mps = v; break;
    default: break;
  }
}

const std::vector<std::string_view> kKinds = {"custom", "takeoff", "altitude", "goto", "hold",
                                              "heading", "land", "return_home", "repeat", "done"};

double bearing(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  const Eigen::Vector2d d = to - from;
  double b = std::atan2(d.x(), d.y());
  return b < 0.0 ? b + 2.0 * M_PI : b;
}

}  // namespace

FmsModule::FmsModule(runtime::ModuleSpec& spec)
    : runtime::Module(spec.name),
      sensors_(declare_input<msg::VehicleSensors>("sensors", "", "vehicle-sensor facade")),
      autopilot_(declare_output<msg::AutopilotCommands>("autopilot", "", "autopilot facade commands")),
      status_(declare_output<msg::FmsStatus>("status", "", "flight management status")),
      resources_(spec.resources) {
  auto& params = spec.params;
  engaged_ = params.optional<bool>("engaged", true);
  if (spec.vehicle != nullptr) vehicle_name_ = spec.vehicle->name;
  departure_time_s_ = params.optional<double>("departure_time_s", spec.vehicle != nullptr ? spec.vehicle->departure_time_s : 0.0,
                                              {.min = 0.0});
  if (params.has("mission_file")) {
    load_mission_file(params.node("mission_file"), spec);
  } else if (params.has("mission")) {
    MapReader mission = params.map("mission");
    load(mission, "");
  } else if (spec.vehicle != nullptr && spec.vehicle->mission != nullptr) {
    // The vehicle entry's mission (docs/scenarios.md, "Vehicles and fleets"): a file name
    // or an inline / generated mission map.
    const config::Node& mission = *spec.vehicle->mission;
    if (mission.is_scalar()) {
      load_mission_file(mission, spec);
    } else {
      MapReader m(mission);
      load(m, "");
      m.finish();
    }
  } else {
    throw InputError(params.location(), "no mission: give params.mission_file or params.mission, or `mission:` in the vehicle entry");
  }
}

void FmsModule::load_mission_file(const config::Node& file_node, const runtime::ModuleSpec& spec) {
  const auto file = spec.resolve(config::decode<std::string>(file_node), file_node.location());
  config::LoadOptions opts;
  opts.search_paths = spec.search_paths;
  config::Node doc = config::load_file(file, opts);
  MapReader top(doc);
  top.allow("schema");
  MapReader mission = top.map("mission");
  load(mission, file.string());
  top.finish();
}

std::optional<runtime::Module::MissionOutcome> FmsModule::mission_outcome() const {
  if (active_ < 0) return MissionOutcome{false, "mission '" + mission_name_ + "' never started"};
  const State& st = states_[static_cast<std::size_t>(active_)];
  if (st.kind == Kind::kDone) return MissionOutcome{true, {}};
  return MissionOutcome{false, "mission '" + mission_name_ + "' was in state '" + st.name + "' when the run ended"};
}

void FmsModule::load(MapReader& m, const std::string&) {
  mission_name_ = m.required<std::string>("name");
  m.optional<std::string>("description", "");
  MapReader defaults = m.optional_map("defaults");
  default_speed_mps_ = defaults.optional<double>("speed_mps", default_speed_mps_, {.min = 0.0});
  default_radius_m_ = defaults.optional<double>("acceptance_radius_m", default_radius_m_, {.min = 0.0, .min_exclusive = true});
  hold_gain_per_s_ = defaults.optional<double>("hold_gain_per_s", hold_gain_per_s_, {.min = 0.0});
  hold_max_speed_mps_ = defaults.optional<double>("hold_max_speed_mps", hold_max_speed_mps_, {.min = 0.0});
  if (m.has("counters")) {
    for (const auto& c : m.sequence("counters")) counter_names_.push_back(config::decode<std::string>(c));
  }

  const config::Node& states_node = m.node("states");
  if (!states_node.is_map() || states_node.entries().empty()) {
    throw InputError(states_node.location(), "states: expected a non-empty map of states");
  }
  MapReader states = m.map("states");
  int goto_count = 0;
  for (const auto& [name, node] : states_node.entries()) {
    MapReader s = states.map(name);
    State st;
    st.name = name;
    st.where = node.location();
    const std::size_t kind = s.choice_index("command", kKinds, 0);
    static constexpr Kind kMap[] = {Kind::kCustom, Kind::kTakeoff, Kind::kAltitude, Kind::kGoto, Kind::kHold,
                                    Kind::kHeading, Kind::kLand, Kind::kGoto, Kind::kRepeat, Kind::kDone};
    st.kind = kMap[kind];
    const bool return_home = kKinds[kind] == "return_home";
    if (s.has("modes")) {
      MapReader modes = s.map("modes");
      const std::vector<std::string>* names[4] = {&lat_mode_names(), &lon_mode_names(), &hdg_mode_names(),
                                                  &thr_mode_names()};
      const char* keys[4] = {"lat", "lon", "hdg", "thr"};
      for (int i = 0; i < 4; ++i) {
        if (modes.has(keys[i])) {
          std::vector<std::string_view> options(names[i]->begin(), names[i]->end());
          st.modes[i] = static_cast<int>(modes.choice_index(keys[i], options));
        }
      }
    }
    if (s.has("targets")) {
      const config::Node& tnode = s.node("targets");
      MapReader targets(tnode);
      for (int f = 0; f < static_cast<int>(std::size(kTargetKeys)); ++f) {
        const std::string_view key = kTargetKeys[f].key;
        if (!targets.has(key)) continue;
        const config::Node& v = targets.node(key);
        if (!v.is_scalar()) throw InputError(v.location(), "a target is a number or an expression");
        st.targets.push_back({f, {v.text(), v.location()}, {}});
      }
      targets.finish();
    }
    if (s.has("on_enter")) {
      MapReader on_enter = s.map("on_enter");
      if (on_enter.has("increment")) st.increments.push_back(on_enter.required<std::string>("increment"));
    }
    if (s.has("transitions")) {
      for (auto& t : s.maps("transitions")) {
        Transition tr;
        tr.to = t.required<std::string>("to");
        tr.where = t.location();
        const config::Node& when = t.node("when");
        tr.source = {when.is_scalar() ? when.text() : "", when.location()};
        if (!when.is_scalar()) throw InputError(when.location(), "when: expected a condition such as 'time_in_state_s > 5'");
        st.transitions.push_back(std::move(tr));
      }
    }
    if (s.has("next")) {
      st.next = s.required<std::string>("next");
      st.next_where = s.node("next").location();
    }
    switch (st.kind) {
      case Kind::kTakeoff:
        st.altitude_m = s.required<double>("altitude_agl_m", {.min = 0.0, .min_exclusive = true});
        st.tolerance = s.optional<double>("tolerance_m", 0.5, {.min = 0.0, .min_exclusive = true});
        break;
      case Kind::kAltitude: {
        const bool msl = s.has("altitude_msl_m");
        st.altitude_agl = !msl;
        st.altitude_m = msl ? s.required<double>("altitude_msl_m") : s.required<double>("altitude_agl_m", {.min = 0.0});
        st.tolerance = s.optional<double>("tolerance_m", 0.5, {.min = 0.0, .min_exclusive = true});
        break;
      }
      case Kind::kGoto:
        if (!return_home && s.has("waypoint")) {
          if (s.has("waypoint_enu_m")) {
            throw InputError(st.where, "state '" + name + "': give waypoint_enu_m or waypoint, not both");
          }
          st.waypoint = geodetic_waypoint(s.node("waypoint"));
        } else if (!return_home) {
          st.waypoint = s.required<Eigen::Vector3d>("waypoint_enu_m");
        }
        if (return_home) st.waypoint.z() = s.optional<double>("altitude_agl_m", -1.0);
        st.speed_mps = s.optional<double>("speed_mps", default_speed_mps_, {.min = 0.0, .min_exclusive = true});
        st.radius_m = s.optional<double>("acceptance_radius_m", default_radius_m_, {.min = 0.0, .min_exclusive = true});
        st.goto_index = return_home ? -2 : goto_count++;
        break;
      case Kind::kHold:
        st.duration_s = s.required<double>("duration_s", {.min = 0.0});
        break;
      case Kind::kHeading:
        st.heading_rad = units::deg_to_rad(s.required<double>("heading_deg"));
        st.tolerance = units::deg_to_rad(s.optional<double>("tolerance_deg", 2.0, {.min = 0.0, .min_exclusive = true}));
        break;
      case Kind::kLand:
        st.descent_mps = s.optional<double>("descent_mps", 0.7, {.min = 0.0, .min_exclusive = true});
        break;
      case Kind::kRepeat:
        st.repeat_count = s.required<int>("count", {.min = 1});
        st.body = s.required<std::string>("body");
        st.counter = s.optional<std::string>("counter", name + ".count");
        break;
      case Kind::kCustom:
      case Kind::kDone:
        break;
    }
    if (st.kind != Kind::kCustom && st.kind != Kind::kDone && st.next.empty()) {
      throw InputError(st.where, "state '" + name + "' (" + std::string(kKinds[kind]) + ") needs 'next:'");
    }
    states_.push_back(std::move(st));
  }
  // A return_home is a goto to home followed by a land in the same state entry: model it
  // as goto home whose `next` is an implicit landing state.
  std::vector<State> landings;
  for (auto& st : states_) {
    if (st.kind == Kind::kGoto && st.goto_index == -2) {
      State land;
      land.name = st.name + ".land";
      land.where = st.where;
      land.kind = Kind::kLand;
      land.descent_mps = 0.7;
      land.next = st.next;
      land.next_where = st.next_where;
      st.next = land.name;
      landings.push_back(std::move(land));
    }
  }
  for (auto& l : landings) states_.push_back(std::move(l));

  auto index_of = [&](const std::string& name) {
    for (std::size_t i = 0; i < states_.size(); ++i) {
      if (states_[i].name == name) return static_cast<int>(i);
    }
    return -1;
  };
  std::vector<std::string> names;
  for (const auto& st : states_) names.push_back(st.name);
  auto resolve_state = [&](const std::string& name, const SourceLocation& where) {
    const int i = index_of(name);
    if (i < 0) {
      const std::string hint = closest_match(name, names);
      throw InputError(where, "unknown state '" + name + "'" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
    }
    return i;
  };
  const std::string start = m.optional<std::string>("start", states_.front().name);
  start_ = resolve_state(start, m.location());
  for (auto& st : states_) {
    for (auto& t : st.transitions) t.to_index = resolve_state(t.to, t.where);
    if (!st.next.empty()) st.next_index = resolve_state(st.next, st.next_where);
    if (st.kind == Kind::kRepeat) {
      st.body_index = resolve_state(st.body, st.where);
      if (std::find(counter_names_.begin(), counter_names_.end(), st.counter) == counter_names_.end()) {
        counter_names_.push_back(st.counter);
      }
    }
  }
  counters_.assign(counter_names_.size(), 0.0);
  for (auto& st : states_) {
    for (const auto& c : st.increments) {
      const auto it = std::find(counter_names_.begin(), counter_names_.end(), c);
      if (it == counter_names_.end()) throw InputError(st.where, "on_enter: unknown counter '" + c + "' (declare it under counters:)");
      st.increment_index.push_back(static_cast<int>(it - counter_names_.begin()));
    }
    if (st.kind == Kind::kRepeat) {
      st.counter_index = static_cast<int>(std::find(counter_names_.begin(), counter_names_.end(), st.counter) - counter_names_.begin());
    }
  }
  // Every state must be reachable from the start: an unreachable state is a typo.
  std::vector<bool> seen(states_.size(), false);
  std::vector<int> stack = {start_};
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    if (seen[static_cast<std::size_t>(i)]) continue;
    seen[static_cast<std::size_t>(i)] = true;
    const State& st = states_[static_cast<std::size_t>(i)];
    for (const auto& t : st.transitions) stack.push_back(t.to_index);
    if (st.next_index >= 0) stack.push_back(st.next_index);
    if (st.body_index >= 0) stack.push_back(st.body_index);
  }
  for (std::size_t i = 0; i < states_.size(); ++i) {
    if (!seen[i]) throw InputError(states_[i].where, "state '" + states_[i].name + "' is unreachable from the start state '" + start + "'");
  }
  m.finish();
}

void FmsModule::initialize(const runtime::InitContext& ctx) {
  // Compile conditions and targets against the registry and the FMS's own names.
  auto resolve = [this, &ctx](std::string_view name) -> runtime::NameBinding {
    if (name == "time_in_state_s") return {nullptr, &time_in_state_s_};
    if (name == "time_s") return {nullptr, &time_s_};
    for (std::size_t i = 0; i < counter_names_.size(); ++i) {
      if (counter_names_[i] == name) return {nullptr, &counters_[i]};
    }
    if (ctx.registry == nullptr) return {nullptr, nullptr};
    // A vehicle's mission names its own variables relative to the vehicle (`wall.
    // measurement.range_m` is `uav1.wall.measurement.range_m`, `self.truth...` is
    // `uav1.truth...`), so one mission file serves every vehicle; a full path still works.
    if (!vehicle_name_.empty()) {
      const std::string rel(name);
      const std::string local = rel.rfind("self.", 0) == 0 ? vehicle_name_ + rel.substr(4) : vehicle_name_ + "." + rel;
      if (const runtime::Variable* v = ctx.registry->find(local)) return {v, nullptr};
    }
    return {ctx.registry->find(name), nullptr};
  };
  auto suggest = [&ctx](std::string_view name) { return ctx.registry != nullptr ? ctx.registry->suggest(name) : std::string(); };
  auto check_group = [&ctx, this](const runtime::Expression& e, const SourceLocation& where) {
    for (const runtime::Variable* v : e.variables()) {
      if (ctx.same_rate_group && !ctx.same_rate_group(v->owner())) {
        throw InputError(where, "'" + v->path() + "' belongs to a module in another rate group than '" + name() +
                                    "'; connect it through a port");
      }
    }
  };
  for (auto& st : states_) {
    for (auto& t : st.targets) {
      t.expr = runtime::Expression::compile(t.source.text, resolve, t.source.where, suggest);
      check_group(t.expr, t.source.where);
    }
    for (auto& t : st.transitions) {
      t.when = runtime::Expression::compile(t.source.text, resolve, t.source.where, suggest);
      check_group(t.when, t.source.where);
    }
  }
  int n = 0;
  for (const auto& st : states_) n += st.kind == Kind::kGoto && st.goto_index >= 0 ? 1 : 0;
  status_.value().waypoint_count = n;
  // Room for every state to be entered several times within one tick (repeat chains).
  pending_.reserve(4 * states_.size() + 8);
  autopilot_.value().autopilot_engaged = engaged_;
  autopilot_.value().fms_engaged = engaged_;
}

Eigen::Vector3d FmsModule::geodetic_waypoint(const config::Node& node) const {
  if (!node.is_map()) {
    throw InputError(node.location(), "expected {latitude_deg, longitude_deg, altitude_agl_m or altitude_msl_m} "
                                      "(an ENU waypoint is waypoint_enu_m: [east, north, AGL])");
  }
  const auto* world = resources_ != nullptr ? resources_->find<models::world::World>("world") : nullptr;
  const models::Geodetic* origin = resources_ != nullptr ? resources_->find<models::Geodetic>("origin") : nullptr;
  if (origin == nullptr && world != nullptr) origin = &world->origin();
  if (origin == nullptr) {
    throw InputError(node.location(), "a geodetic waypoint needs the scenario origin (`world: origin:`), "
                                      "which this scenario does not give");
  }
  models::GroundHeight ground;
  if (world != nullptr) {
    ground = [world](double east_m, double north_m) {
      return world->terrain().height_at(east_m, north_m).value_or(std::nan(""));
    };
  }
  const models::DecodedPosition p = models::decode_position(node, *origin, ground);
  if (p.height_agl_m < 0.0) {
    throw InputError(node.location(), fmt::format("the waypoint is {:.2f} m below the ground under it", -p.height_agl_m));
  }
  return {p.p_enu_m.x(), p.p_enu_m.y(), p.height_agl_m};
}

void FmsModule::enter(int index, const msg::VehicleSensors& s) {
  if (active_ >= 0) {
    const State& old = states_[static_cast<std::size_t>(active_)];
    // A land that completed leaves the vehicle on the ground until a take-off.
    if (old.kind == Kind::kLand) on_ground_ = true;
    if (old.kind == Kind::kGoto) {
      prev_wp_ = old.goto_index == -2 ? home_ : old.waypoint;
      have_prev_wp_ = true;
    }
    if (pending_.size() < pending_.capacity()) pending_.push_back({time_s_, active_, index});
    ++transitions_;
  }
  active_ = index;
  time_in_state_s_ = 0.0;
  if (states_[static_cast<std::size_t>(index)].kind == Kind::kTakeoff) on_ground_ = false;
  land_descending_ = false;
  still_while_landing_s_ = 0.0;
  entry_position_ = s.position_enu_m;
  entry_heading_rad_ = s.heading_rad;
  entry_altitude_agl_m_ = s.altitude_agl_m;
  State& st = states_[static_cast<std::size_t>(index)];
  for (int c : st.increment_index) counters_[static_cast<std::size_t>(c)] += 1.0;
  if (st.kind == Kind::kRepeat) {
    double& count = counters_[static_cast<std::size_t>(st.counter_index)];
    count += 1.0;
    enter(count < st.repeat_count ? st.body_index : st.next_index, s);
    return;
  }
  if (st.kind == Kind::kGoto && !have_prev_wp_) {
    prev_wp_ = s.position_enu_m;
    prev_wp_.z() = s.altitude_agl_m;
    have_prev_wp_ = true;
  }
}

void FmsModule::hold_position(const Eigen::Vector2d& point, const msg::VehicleSensors& s,
                              msg::AutopilotCommands& ap) const {
  // Position hold through the ground-speed modes: P law on position error, in the
  // heading frame (forward, right).
  const Eigen::Vector2d err = point - s.position_enu_m.head<2>();
  Eigen::Vector2d v = hold_gain_per_s_ * err;
  if (v.norm() > hold_max_speed_mps_) v *= hold_max_speed_mps_ / v.norm();
  const double psi = s.heading_rad;
  ap.lat_mode = static_cast<int>(LatMode::kGndSpdHold);
  ap.lon_mode = static_cast<int>(LonMode::kGndSpdHold);
  ap.forward_speed_cmd_mps = v.x() * std::sin(psi) + v.y() * std::cos(psi);
  ap.lateral_speed_cmd_mps = v.x() * std::cos(psi) - v.y() * std::sin(psi);
}

bool FmsModule::builtin_complete(const State& st, const msg::VehicleSensors& s) const {
  switch (st.kind) {
    case Kind::kTakeoff:
      return std::abs(s.altitude_agl_m - st.altitude_m) < st.tolerance && std::abs(s.velocity_enu_mps.z()) < 0.3;
    case Kind::kAltitude: {
      const double alt = st.altitude_agl ? s.altitude_agl_m : s.altitude_msl_m;
      return std::abs(alt - st.altitude_m) < st.tolerance && std::abs(s.velocity_enu_mps.z()) < 0.3;
    }
    case Kind::kGoto: {
      const Eigen::Vector2d target = st.goto_index == -2 ? Eigen::Vector2d(home_.head<2>()) : Eigen::Vector2d(st.waypoint.head<2>());
      return (target - s.position_enu_m.head<2>()).norm() < st.radius_m;
    }
    case Kind::kHold: return time_in_state_s_ >= st.duration_s;
    case Kind::kHeading:
      return std::abs(std::remainder(st.heading_rad - s.heading_rad, 2.0 * M_PI)) < st.tolerance &&
             std::abs(s.body_rate_flu_radps.z()) < 0.05;
    case Kind::kLand: return s.altitude_agl_m < 0.15 || still_while_landing_s_ >= kLandedStillS;
    case Kind::kRepeat:
    case Kind::kCustom:
    case Kind::kDone: return false;
  }
  return false;
}

void FmsModule::builtin_targets(const State& st, const msg::VehicleSensors& s, msg::AutopilotCommands& ap) {
  ap.landing = false;
  ap.hdg_mode = static_cast<int>(HdgMode::kHdgCmd);
  ap.heading_cmd_rad = entry_heading_rad_;
  ap.thr_mode = static_cast<int>(ThrMode::kAltAglHold);
  ap.altitude_cmd_m = entry_altitude_agl_m_;
  switch (st.kind) {
    case Kind::kTakeoff:
    case Kind::kAltitude:
      hold_position(entry_position_.head<2>(), s, ap);
      ap.thr_mode = static_cast<int>(st.altitude_agl ? ThrMode::kAltAglHold : ThrMode::kAltMslHold);
      ap.altitude_cmd_m = st.altitude_m;
      break;
    case Kind::kGoto: {
      Eigen::Vector3d target = st.waypoint;
      if (st.goto_index == -2) {
        target = home_;
        target.z() = st.waypoint.z() >= 0.0 ? st.waypoint.z() : entry_altitude_agl_m_;
      }
      ap.lat_mode = static_cast<int>(LatMode::kTrackToWp);
      ap.lon_mode = static_cast<int>(LonMode::kGndSpdHold);
      ap.prev_wp_enu_m = prev_wp_;
      ap.next_wp_enu_m = target;
      ap.next_wp_speed_mps = st.speed_mps;
      ap.heading_cmd_rad = bearing(prev_wp_.head<2>(), target.head<2>());
      if ((target.head<2>() - prev_wp_.head<2>()).norm() < 1e-3) ap.heading_cmd_rad = entry_heading_rad_;
      ap.altitude_cmd_m = target.z();
      status_.value().prev_wp_enu_m = prev_wp_;
      status_.value().next_wp_enu_m = target;
      status_.value().next_wp_speed_mps = st.speed_mps;
      status_.value().current_waypoint = st.goto_index;
      break;
    }
    case Kind::kHold:
      hold_position(entry_position_.head<2>(), s, ap);
      break;
    case Kind::kDone:
      hold_position(entry_position_.head<2>(), s, ap);
      if (on_ground_ || entry_altitude_agl_m_ < 0.5) {
        // After a landing, stay down: keep asking for the land command's slowest descent
        // (the ground holds the vehicle) rather than holding the AGL estimated at
        // touchdown, which may be metres off, and keep the safe-hold floor lifted.
        ap.thr_mode = static_cast<int>(ThrMode::kVspdCmd);
        ap.vertical_speed_cmd_mps = -0.3;
        ap.landing = true;
      }
      break;
    case Kind::kHeading:
      hold_position(entry_position_.head<2>(), s, ap);
      ap.heading_cmd_rad = st.heading_rad;
      break;
    case Kind::kLand:
      hold_position(entry_position_.head<2>(), s, ap);
      ap.thr_mode = static_cast<int>(ThrMode::kVspdCmd);
      // Slow down near the ground.
      ap.vertical_speed_cmd_mps = -std::clamp(0.5 * s.altitude_agl_m, 0.3, st.descent_mps);
      ap.landing = true;
      break;
    case Kind::kRepeat:
    case Kind::kCustom:
      break;
  }
}

void FmsModule::wait_for_departure(const msg::VehicleSensors& s) {
  // On the ground as after a landing: the slowest descent command (the ground holds the
  // vehicle), its present heading, the safe-hold floor lifted.
  msg::AutopilotCommands& ap = autopilot_.value();
  ap.autopilot_engaged = engaged_;
  ap.fms_engaged = engaged_;
  hold_position(s.position_enu_m.head<2>(), s, ap);
  ap.hdg_mode = static_cast<int>(HdgMode::kHdgCmd);
  ap.heading_cmd_rad = s.heading_rad;
  ap.thr_mode = static_cast<int>(ThrMode::kVspdCmd);
  ap.vertical_speed_cmd_mps = -0.3;
  ap.landing = true;
}

void FmsModule::step(const runtime::StepContext& ctx) {
  const msg::VehicleSensors& s = sensors_.get();
  time_s_ = ctx.time_s;
  // A fleet's vehicles leave one after the other: until its departure the vehicle waits on
  // the ground and the mission has not started.
  if (ctx.time_s < departure_time_s_) {
    wait_for_departure(s);
    return;
  }
  if (!started_) {
    home_ = s.position_enu_m;
    home_.z() = 0.0;
    started_ = true;
    enter(start_, s);
  } else {
    time_in_state_s_ += ctx.dt_s;
  }
  // Land detector (as autopilots do it, e.g. PX4's, without trusting the altitude): in a
  // land command, once the vehicle has been descending, it stops moving vertically for
  // kLandedStillS although the command still asks for >= 0.3 m/s down: the ground holds it.
  // A vehicle on its gear keeps its CG tens of centimetres up, and an estimated altitude is
  // off by metres (measured 3.4 m high on the ground with seed 2 of the default mission).
  if (states_[static_cast<std::size_t>(active_)].kind == Kind::kLand) {
    const double climb_mps = s.velocity_enu_mps.z();
    if (climb_mps < -kLandedDescendingMps) land_descending_ = true;
    if (land_descending_ && std::abs(climb_mps) < kLandedMaxClimbMps) {
      still_while_landing_s_ += ctx.dt_s;
    } else {
      still_while_landing_s_ = 0.0;
    }
  }
  // Transitions: the first true custom condition wins; then a built-in's completion.
  for (int guard = 0; guard < static_cast<int>(states_.size()); ++guard) {
    const State& st = states_[static_cast<std::size_t>(active_)];
    int to = -1;
    for (const auto& t : st.transitions) {
      if (t.when.truth()) {
        to = t.to_index;
        break;
      }
    }
    if (to < 0 && st.next_index >= 0 && builtin_complete(st, s)) to = st.next_index;
    if (to < 0) break;
    enter(to, s);
  }

  const State& st = states_[static_cast<std::size_t>(active_)];
  msg::AutopilotCommands& ap = autopilot_.value();
  ap.autopilot_engaged = engaged_;
  ap.fms_engaged = engaged_;
  if (st.kind != Kind::kCustom) builtin_targets(st, s, ap);
  for (int i = 0; i < 4; ++i) {
    if (!st.modes[i]) continue;
    int* slot[4] = {&ap.lat_mode, &ap.lon_mode, &ap.hdg_mode, &ap.thr_mode};
    *slot[i] = *st.modes[i];
  }
  for (const auto& t : st.targets) set_target(t.field, t.expr.evaluate(), ap);

  msg::FmsStatus& status = status_.value();
  status.state = active_;
  status.time_in_command_s = time_in_state_s_;
  status.transitions = transitions_;
  status.complete = st.kind == Kind::kDone;
}

void FmsModule::register_states(runtime::Registry& reg, const std::string& prefix) {
  for (std::size_t i = 0; i < counter_names_.size(); ++i) {
    reg.add({prefix + ".counter." + counter_names_[i], runtime::ScalarType::kDouble, runtime::VariableKind::kState,
             "1", "mission counter", -1e300, 1e300, false, &counters_[i]});
  }
}

void FmsModule::drain_events(std::vector<std::string>& out) {
  for (const auto& r : pending_) {
    out.push_back(fmt::format("t={:.2f} s: {} -> {}", r.time_s, states_[static_cast<std::size_t>(r.from)].name,
                              states_[static_cast<std::size_t>(r.to)].name));
  }
  pending_.clear();
}

void FmsModule::report_metrics(std::vector<std::pair<std::string, double>>& out) const {
  out.emplace_back("transitions", transitions_);
  out.emplace_back("complete", status_.value().complete ? 1.0 : 0.0);
  for (std::size_t i = 0; i < counter_names_.size(); ++i) out.emplace_back("counter." + counter_names_[i], counters_[i]);
}

}  // namespace canyon::gnc
