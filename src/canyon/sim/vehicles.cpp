#include "canyon/sim/vehicles.hpp"

#include <cmath>
#include <optional>
#include <unordered_set>

#include <fmt/format.h>

#include "canyon/core/error.hpp"
#include "canyon/core/random.hpp"

namespace canyon::sim {

namespace {

using config::MapReader;
using config::Node;

/// Largest fleet one entry may generate (a typo of a few zeros is an error, not an hour of
/// building).
constexpr int kMaxFleetCount = 100000;
/// Rejection-sampling attempts per vehicle for random placement with a minimum spacing.
constexpr int kPlacementAttempts = 1000;

struct Template {
  std::string name;
  const Node* modules = nullptr;
  const Node* connections = nullptr;
  const Node* logs = nullptr;
  const Node* set = nullptr;
  double start_height_m = 0.0;  ///< CG height above the ground when standing on its gear
};

/// One vehicle to instantiate, before expansion.
struct Instance {
  std::string name;
  const Template* tmpl = nullptr;
  Eigen::Vector3d position_enu_m = Eigen::Vector3d::Zero();
  double yaw_deg = 0.0;
  double departure_time_s = 0.0;
  std::unique_ptr<Node> mission;
  const Node* modules = nullptr;      ///< per-vehicle overrides of template modules
  const Node* connections = nullptr;  ///< per-vehicle rewiring
  const Node* set = nullptr;          ///< per-vehicle registry writes
  bool logs = true;
  std::string fleet;
  SourceLocation where;
};

const std::vector<Node::Entry>& entries_of(const Node* node) {
  static const std::vector<Node::Entry> kNone;
  return node != nullptr && node->is_map() ? node->entries() : kNone;
}

void expect_map(const Node& node, std::string_view what) {
  if (!node.is_map() && !node.is_null()) throw InputError(node.location(), std::string(what) + ": expected a map");
}

std::unordered_map<std::string, Template> read_templates(const Node* section) {
  std::unordered_map<std::string, Template> out;
  if (section == nullptr) return out;
  expect_map(*section, "templates");
  for (const auto& [name, node] : entries_of(section)) {
    MapReader r(node);
    Template t;
    t.name = name;
    if (!r.has("modules")) throw InputError(node.location(), "template '" + name + "': missing required key 'modules'");
    t.modules = &r.node("modules");
    expect_map(*t.modules, "modules");
    if (r.has("connections")) {
      t.connections = &r.node("connections");
      expect_map(*t.connections, "connections");
    }
    if (r.has("logs")) {
      t.logs = &r.node("logs");
      expect_map(*t.logs, "logs");
    }
    if (r.has("set")) {
      t.set = &r.node("set");
      expect_map(*t.set, "set");
    }
    t.start_height_m = r.optional<double>("start_height_m", 0.0, {.min = 0.0, .max = 100.0});
    r.optional<std::string>("description", "");
    r.finish();
    out.emplace(name, std::move(t));
  }
  return out;
}

const Template& find_template(const std::unordered_map<std::string, Template>& templates, MapReader& r) {
  const std::string name = r.required<std::string>("template");
  const auto it = templates.find(name);
  if (it == templates.end()) {
    std::string known;
    for (const auto& [k, v] : templates) known += (known.empty() ? "" : ", ") + k;
    throw InputError(r.location(), "unknown vehicle template '" + name + "'" +
                                       (known.empty() ? " (the scenario defines no `templates:`)"
                                                      : " (defined: " + known + ")"));
  }
  return it->second;
}

/// Named sites: ground points (`[x, y]` or `[x, y, z]` local ENU, or latitude/longitude).
struct Site {
  std::string name;
  const Node* node = nullptr;
};

std::vector<Site> read_sites(const Node* section) {
  std::vector<Site> out;
  if (section == nullptr) return out;
  expect_map(*section, "sites");
  for (const auto& [name, node] : entries_of(section)) out.push_back({name, &node});
  return out;
}

/// A ground point of a site, plus `height_m` (the vehicle's CG above the ground).
Eigen::Vector3d site_position(const Site& site, double height_m, const PositionDecoder& decode) {
  return decode(*site.node, height_m);
}

std::unique_ptr<Node> copy_mission(const Node& node) {
  if (!node.is_scalar() && !node.is_map()) {
    throw InputError(node.location(), "mission: expected a mission file name or an inline mission map");
  }
  return std::make_unique<Node>(node);
}

void read_common(MapReader& r, Instance& v) {
  v.yaw_deg = r.optional<double>("yaw_deg", v.yaw_deg, {.min = -360.0, .max = 360.0});
  if (r.has("modules")) {
    v.modules = &r.node("modules");
    expect_map(*v.modules, "modules");
  }
  if (r.has("connections")) {
    v.connections = &r.node("connections");
    expect_map(*v.connections, "connections");
  }
  if (r.has("set")) {
    v.set = &r.node("set");
    expect_map(*v.set, "set");
  }
  v.logs = r.optional<bool>("logs", v.logs);
}

Instance read_explicit(const std::string& name, const Node& node,
                       const std::unordered_map<std::string, Template>& templates,
                       const std::vector<Site>& sites, const PositionDecoder& decode) {
  MapReader r(node);
  Instance v;
  v.name = name;
  v.where = node.location();
  v.tmpl = &find_template(templates, r);
  const int given = (r.has("position_enu_m") ? 1 : 0) + (r.has("position") ? 1 : 0) + (r.has("site") ? 1 : 0);
  if (given > 1) {
    throw InputError(node.location(), "vehicle '" + name + "': give one of position_enu_m (CG, local ENU), "
                                      "position (latitude/longitude) or site (a name under `sites:`), not several");
  }
  if (given == 0) {
    // At the origin, standing on the ground (or where the template's plant params say).
    v.position_enu_m = Eigen::Vector3d(0.0, 0.0, v.tmpl->start_height_m);
  } else if (r.has("position_enu_m")) {
    v.position_enu_m = r.required<Eigen::Vector3d>("position_enu_m");
  } else if (r.has("position")) {
    v.position_enu_m = decode(r.node("position"), v.tmpl->start_height_m);
  } else {
    const std::string site = r.required<std::string>("site");
    const Site* found = nullptr;
    for (const auto& s : sites) {
      if (s.name == site) found = &s;
    }
    if (found == nullptr) throw InputError(r.node("site").location(), "unknown site '" + site + "' (see `sites:`)");
    v.position_enu_m = site_position(*found, v.tmpl->start_height_m, decode);
  }
  if (r.has("mission")) v.mission = copy_mission(r.node("mission"));
  v.departure_time_s = r.optional<double>("departure_time_s", 0.0, {.min = 0.0});
  read_common(r, v);
  r.finish();
  return v;
}

// ---- fleets -------------------------------------------------------------------------

struct Placement {
  std::vector<Eigen::Vector3d> positions;  ///< CG start positions
  std::vector<int> site_of;                ///< index into sites per vehicle, -1 if none
  int per_site = 0;                        ///< site placement: pads per site
  double spacing_m = 0.0;                  ///< site placement: pad spacing
};

/// Offset of pad `slot` of a site with `per_site` pads `spacing_m` apart: a small square
/// grid centred on the site (departure and arrival pads are the same).
Eigen::Vector2d pad_offset(int slot, int per_site, double spacing_m) {
  const int side = static_cast<int>(std::ceil(std::sqrt(per_site)));
  return {spacing_m * ((slot % side) - 0.5 * (side - 1)), spacing_m * ((slot / side) - 0.5 * (side - 1))};
}

/// The CG position `height_m` above the ground at (x, y): the decoder finds the ground.
Eigen::Vector3d ground_point(double x, double y, double height_m, const SourceLocation& where,
                             const PositionDecoder& decode) {
  Node xy = Node::sequence(where);
  xy.append(Node::scalar(fmt::format("{:.17g}", x), false, where));
  xy.append(Node::scalar(fmt::format("{:.17g}", y), false, where));
  return decode(xy, height_m);
}

Placement place_grid(MapReader& g, int count, double height_m, const PositionDecoder& decode) {
  const auto origin = g.required<std::array<double, 2>>("origin_enu_m");
  const double spacing = g.required<double>("spacing_m", {.min = 0.0, .min_exclusive = true});
  const int columns = g.optional<int>("columns", static_cast<int>(std::ceil(std::sqrt(count))), {.min = 1});
  Placement p;
  for (int i = 0; i < count; ++i) {
    const double x = origin[0] + spacing * (i % columns);
    const double y = origin[1] + spacing * (i / columns);
    p.positions.push_back(ground_point(x, y, height_m, g.location(), decode));
    p.site_of.push_back(-1);
  }
  return p;
}

Placement place_random(MapReader& a, int count, double height_m, std::uint64_t seed, const PositionDecoder& decode) {
  const auto lo = a.required<std::array<double, 2>>("min_enu_m");
  const auto hi = a.required<std::array<double, 2>>("max_enu_m");
  if (!(hi[0] > lo[0]) || !(hi[1] > lo[1])) throw InputError(a.location(), "max_enu_m must exceed min_enu_m on both axes");
  const double spacing = a.optional<double>("min_spacing_m", 3.0, {.min = 0.0});
  RandomEngine rng(seed);
  Placement p;
  for (int i = 0; i < count; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < kPlacementAttempts && !placed; ++attempt) {
      const double x = lo[0] + (hi[0] - lo[0]) * uniform01(rng);
      const double y = lo[1] + (hi[1] - lo[1]) * uniform01(rng);
      bool clear = true;
      for (const auto& q : p.positions) {
        if (std::hypot(q.x() - x, q.y() - y) < spacing) {
          clear = false;
          break;
        }
      }
      if (!clear) continue;
      p.positions.push_back(ground_point(x, y, height_m, a.location(), decode));
      p.site_of.push_back(-1);
      placed = true;
    }
    if (!placed) {
      throw InputError(a.location(), fmt::format("cannot place {} vehicles {} m apart in this area (placed {})",
                                                 count, spacing, i));
    }
  }
  return p;
}

std::vector<int> site_indices(MapReader& r, std::string_view key, const std::vector<Site>& sites) {
  std::vector<int> out;
  if (!r.has(key)) {
    for (std::size_t i = 0; i < sites.size(); ++i) out.push_back(static_cast<int>(i));
    return out;
  }
  for (const Node& item : r.sequence(key)) {
    const std::string name = config::decode<std::string>(item);
    int found = -1;
    for (std::size_t i = 0; i < sites.size(); ++i) {
      if (sites[i].name == name) found = static_cast<int>(i);
    }
    if (found < 0) throw InputError(item.location(), "unknown site '" + name + "' (see `sites:`)");
    out.push_back(found);
  }
  return out;
}

Placement place_at_sites(MapReader& s, int count, double height_m, const std::vector<Site>& sites,
                         const PositionDecoder& decode) {
  const std::vector<int> chosen = site_indices(s, "names", sites);
  if (chosen.empty()) throw InputError(s.location(), "placement at sites needs `sites:` in the scenario");
  const int per_site = s.optional<int>("per_site", 1, {.min = 1, .max = 10000});
  const double spacing = s.optional<double>("spacing_m", 4.0, {.min = 0.0, .min_exclusive = true});
  const std::size_t slots = chosen.size() * static_cast<std::size_t>(per_site);
  if (static_cast<std::size_t>(count) > slots) {
    throw InputError(s.location(), fmt::format("{} vehicles but only {} placement slots ({} sites x {} per site)",
                                               count, slots, chosen.size(), per_site));
  }
  // Vehicles fill site after site; the ones sharing a site stand on its pads, a small
  // square grid centred on it, `spacing_m` apart.
  Placement p;
  p.per_site = per_site;
  p.spacing_m = spacing;
  for (int i = 0; i < count; ++i) {
    const int site = chosen[static_cast<std::size_t>(i / per_site)];
    Eigen::Vector3d q = site_position(sites[static_cast<std::size_t>(site)], height_m, decode);
    q.head<2>() += pad_offset(i % per_site, per_site, spacing);
    p.positions.push_back(q);
    p.site_of.push_back(site);
  }
  return p;
}

/// Vehicles per site of a site placement (they fill site after site).
int slots_per_site(const Placement& p) { return std::max(p.per_site, 1); }

Placement read_placement(MapReader& f, int count, double height_m, std::uint64_t seed,
                         const std::vector<Site>& sites, const PositionDecoder& decode) {
  MapReader pl = f.map("placement");
  const int kinds = (pl.has("grid") ? 1 : 0) + (pl.has("random") ? 1 : 0) + (pl.has("sites") ? 1 : 0);
  if (kinds != 1) throw InputError(pl.location(), "placement: give exactly one of grid, random or sites");
  if (pl.has("grid")) {
    MapReader g = pl.map("grid");
    return place_grid(g, count, height_m, decode);
  }
  if (pl.has("random")) {
    MapReader a = pl.map("random");
    return place_random(a, count, height_m, seed, decode);
  }
  MapReader s = pl.map("sites");
  return place_at_sites(s, count, height_m, sites, decode);
}

/// A mission generated for one vehicle: take off, cruise to the destination, land.
std::unique_ptr<Node> origin_destination_mission(const std::string& vehicle, const Eigen::Vector3d& start,
                                                 const Eigen::Vector3d& destination, double cruise_agl_m,
                                                 double speed_mps, double hold_s) {
  // Flat ground is z = 0 in the shipped worlds; the cruise altitude is above the higher of
  // the two ground points (waypoint heights are local ENU, docs/fms.md).
  const double ground_m = std::max(start.z(), destination.z());
  const double cruise_z = ground_m + cruise_agl_m;
  const std::string text = fmt::format(
      "name: {0}_delivery\n"
      "defaults: {{speed_mps: {1:.17g}, acceptance_radius_m: 3.0}}\n"
      "start: takeoff\n"
      "states:\n"
      "  takeoff: {{command: takeoff, altitude_agl_m: {2:.17g}, next: cruise}}\n"
      "  cruise: {{command: goto, waypoint_enu_m: [{3:.17g}, {4:.17g}, {5:.17g}], next: settle}}\n"
      "  settle: {{command: hold, duration_s: {6:.17g}, next: land}}\n"
      "  land: {{command: land, next: done}}\n"
      "  done: {{command: done}}\n",
      vehicle, speed_mps, cruise_agl_m, destination.x(), destination.y(), cruise_z, hold_s);
  return std::make_unique<Node>(config::parse_string(text, "<mission generated for " + vehicle + ">"));
}

void assign_missions(MapReader& f, std::vector<Instance>& fleet, const Placement& placement,
                     const std::vector<Site>& sites, std::uint64_t seed, const PositionDecoder& decode) {
  if (!f.has("missions")) return;
  const Node& node = f.node("missions");
  if (node.is_sequence()) {
    const auto& items = node.items();
    if (items.empty()) throw InputError(node.location(), "missions: the list is empty");
    for (std::size_t i = 0; i < fleet.size(); ++i) fleet[i].mission = copy_mission(items[i % items.size()]);
    return;
  }
  MapReader m = f.map("missions");
  MapReader od = m.map("origin_destination");
  if (placement.site_of.empty() || placement.site_of.front() < 0) {
    throw InputError(od.location(), "origin_destination missions need the fleet placed at sites (placement: sites)");
  }
  const std::vector<int> destinations = site_indices(od, "destinations", sites);
  const auto agl = od.optional<std::array<double, 2>>("cruise_agl_m", {40.0, 60.0}, {.min = 1.0, .max = 5000.0});
  if (agl[1] < agl[0]) throw InputError(od.location(), "cruise_agl_m: [min, max] with min <= max");
  const double speed = od.optional<double>("speed_mps", 8.0, {.min = 0.0, .max = 100.0, .min_exclusive = true});
  const double hold_s = od.optional<double>("hold_s", 3.0, {.min = 0.0});
  RandomEngine rng(stream_seed(seed, "missions"));
  // Arrivals land on the destination's pads in turn (its departures have left by then:
  // the fleet's departures from one site are over within per_site x the interval).
  std::vector<int> arrivals(sites.size(), 0);
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    const int origin = placement.site_of[i];
    std::vector<int> choices;
    for (int d : destinations) {
      if (d != origin) choices.push_back(d);
    }
    if (choices.empty()) throw InputError(od.location(), "origin_destination: no destination other than the origin site");
    const int d = choices[static_cast<std::size_t>(uniform01(rng) * static_cast<double>(choices.size())) % choices.size()];
    const double cruise = agl[0] + (agl[1] - agl[0]) * uniform01(rng);
    Eigen::Vector3d dest = site_position(sites[static_cast<std::size_t>(d)], 0.0, decode);
    dest.head<2>() += pad_offset(arrivals[static_cast<std::size_t>(d)]++ % placement.per_site, placement.per_site,
                                 placement.spacing_m);
    fleet[i].mission = origin_destination_mission(fleet[i].name, placement.positions[i], dest, cruise, speed, hold_s);
  }
  m.finish();
}

std::vector<Instance> read_fleet(const std::string& fleet_name, const Node& node,
                                 const std::unordered_map<std::string, Template>& templates,
                                 const std::vector<Site>& sites, std::uint64_t scenario_seed,
                                 const PositionDecoder& decode) {
  MapReader f(node);
  const Template& tmpl = find_template(templates, f);
  const int count = f.required<int>("count", {.min = 1, .max = kMaxFleetCount});
  const std::string prefix = f.optional<std::string>("name_prefix", fleet_name);
  const auto seed = f.maybe<int>("seed", {.min = 0});
  const std::uint64_t fleet_seed = stream_seed(seed ? static_cast<std::uint64_t>(*seed) : scenario_seed, "fleet:" + fleet_name);
  const Placement placement = read_placement(f, count, tmpl.start_height_m, fleet_seed, sites, decode);
  std::vector<Instance> out(static_cast<std::size_t>(count));
  // Vehicles sharing a site leave one after the other (by slot); without sites, in order.
  const double interval_s = f.optional<double>("departure_interval_s", 0.0, {.min = 0.0, .max = 3600.0});
  const int per_site = placement.site_of.empty() || placement.site_of.front() < 0 ? 0 : slots_per_site(placement);
  Instance common;
  common.logs = false;  // a fleet logs its tracks (fleet_tracks.csv); per-vehicle logs on request
  read_common(f, common);
  for (int i = 0; i < count; ++i) {
    Instance& v = out[static_cast<std::size_t>(i)];
    v.name = fmt::format("{}{}", prefix, i + 1);
    v.tmpl = &tmpl;
    v.position_enu_m = placement.positions[static_cast<std::size_t>(i)];
    v.yaw_deg = common.yaw_deg;
    v.modules = common.modules;
    v.connections = common.connections;
    v.set = common.set;
    v.logs = common.logs;
    v.fleet = fleet_name;
    v.where = node.location();
    v.departure_time_s = interval_s * (per_site > 0 ? i % per_site : i);
  }
  assign_missions(f, out, placement, sites, fleet_seed, decode);
  f.finish();
  return out;
}

// ---- expansion ----------------------------------------------------------------------

Node& section(Node& root, const std::string& key) {
  if (Node* n = root.find(key); n != nullptr && n->is_map()) return *n;
  if (Node* n = root.find(key); n != nullptr && !n->is_null()) throw InputError(n->location(), key + ": expected a map");
  root.set(key, Node::map(SourceLocation{"<vehicles>", 0, 0, key}));
  return *root.find(key);
}

std::string map_path(const std::string& vehicle, const Node& node) {
  return vehicle_path(vehicle, config::decode<std::string>(node));
}

/// Rewrites one template log for a vehicle: file under the vehicle's directory, variables
/// and columns under its prefix.
Node instantiate_log(const std::string& vehicle, const Node& log) {
  Node out = log;
  if (!out.is_map()) throw InputError(log.location(), "log: expected a map");
  const Node* file = out.find("file");
  const std::string name = file != nullptr ? config::decode<std::string>(*file) : "";
  if (!name.empty()) out.set("file", Node::scalar(vehicle + "/" + name, true, file->location()));
  if (Node* vars = out.find("variables"); vars != nullptr && vars->is_sequence()) {
    Node mapped = Node::sequence(vars->location());
    for (const Node& item : vars->items()) mapped.append(Node::scalar(map_path(vehicle, item), true, item.location()));
    out.set("variables", std::move(mapped));
  }
  if (Node* cols = out.find("columns"); cols != nullptr && cols->is_sequence()) {
    Node mapped = Node::sequence(cols->location());
    for (const Node& item : cols->items()) {
      Node c = item;
      if (const Node* var = c.find("variable"); var != nullptr) {
        c.set("variable", Node::scalar(map_path(vehicle, *var), true, var->location()));
      }
      mapped.append(std::move(c));
    }
    out.set("columns", std::move(mapped));
  }
  return out;
}

class Expander {
 public:
  Expander(Node& root, VehicleSet& set, const Node* vehicle_logs)
      : root_(root), set_(set), vehicle_logs_(vehicle_logs) {
    // Scenario-level names already taken (modules written directly under `modules:`).
    for (const auto& [name, node] : entries_of(root.find("modules"))) taken_.insert(name);
  }

  void add(Instance v) {
    if (v.name.empty() || v.name.find_first_of("./* ?[]") != std::string::npos) {
      throw InputError(v.where, "vehicle name '" + v.name + "' must be non-empty without '.', '/', '*', '?', '[', ']' or spaces");
    }
    if (!names_.insert(v.name).second) throw InputError(v.where, "vehicle name '" + v.name + "' is used twice");
    const std::size_t index = set_.vehicles.size();
    auto ctx = std::make_unique<runtime::VehicleContext>();
    ctx->name = v.name;
    ctx->index = index;
    ctx->start_position_enu_m = v.position_enu_m;
    ctx->start_yaw_deg = v.yaw_deg;
    ctx->departure_time_s = v.departure_time_s;
    if (v.mission) {
      ctx->mission = v.mission.get();
      set_.missions.push_back(std::move(v.mission));
    }
    set_.vehicles.push_back(std::move(ctx));
    set_.template_of.push_back(v.tmpl->name);
    set_.fleet_of.push_back(v.fleet);
    add_modules(v, index);
    add_connections(v);
    add_sets(v);
    if (v.logs) add_logs(v);
  }

 private:
  void add_modules(const Instance& v, std::size_t index) {
    Node modules = *v.tmpl->modules;
    if (v.modules != nullptr && v.modules->is_map()) config::merge_into(modules, *v.modules);
    Node& out = section(root_, "modules");
    for (auto& [rel, node] : modules.entries()) {
      const std::string name = rel == "self" ? v.name : v.name + "." + rel;
      if (!taken_.insert(name).second) {
        throw InputError(node.location(), "module name '" + name + "' of vehicle '" + v.name + "' is already used");
      }
      out.set(name, node);
      set_.module_vehicle.emplace(name, index);
    }
  }

  void add_connections(const Instance& v) {
    Node conns = v.tmpl->connections != nullptr ? *v.tmpl->connections : Node::map({});
    if (conns.is_null()) conns = Node::map({});
    if (v.connections != nullptr && v.connections->is_map()) config::merge_into(conns, *v.connections);
    Node& out = section(root_, "connections");
    for (const auto& [input, source] : conns.entries()) {
      out.set(vehicle_path(v.name, input), Node::scalar(map_path(v.name, source), true, source.location()));
    }
  }

  void add_sets(const Instance& v) {
    for (const Node* s : {v.tmpl->set, v.set}) {
      if (s == nullptr) continue;
      for (const auto& [path, value] : entries_of(s)) section(root_, "set").set(vehicle_path(v.name, path), value);
    }
  }

  void add_logs(const Instance& v) {
    for (const Node* logs : {vehicle_logs_, v.tmpl->logs}) {
      for (const auto& [name, log] : entries_of(logs)) {
        section(root_, "logs").set(v.name + "." + name, instantiate_log(v.name, log));
      }
    }
  }

  Node& root_;
  VehicleSet& set_;
  const Node* vehicle_logs_;
  std::unordered_set<std::string> names_;
  std::unordered_set<std::string> taken_;
};

}  // namespace

std::string vehicle_path(const std::string& vehicle, const std::string& relative) {
  if (!relative.empty() && relative.front() == '/') return relative.substr(1);
  if (relative == "self") return vehicle;
  if (relative.rfind("self.", 0) == 0) return vehicle + relative.substr(4);
  return vehicle + "." + relative;
}

VehicleSet expand_vehicles(Node& root, std::uint64_t scenario_seed, const PositionDecoder& decode_position) {
  VehicleSet set;
  // Copies: the expansion writes into `root`, which may move the nodes these point into.
  auto copy_of = [&root](const char* key) -> std::optional<Node> {
    const Node* n = root.find(key);
    return n != nullptr ? std::optional<Node>(*n) : std::nullopt;
  };
  const std::optional<Node> templates_node = copy_of("templates");
  const std::optional<Node> sites_node = copy_of("sites");
  const std::optional<Node> vehicles_node = copy_of("vehicles");
  const std::optional<Node> fleets_node = copy_of("fleets");
  const std::optional<Node> vehicle_logs_node = copy_of("vehicle_logs");
  if (vehicle_logs_node) expect_map(*vehicle_logs_node, "vehicle_logs");
  const auto templates = read_templates(templates_node ? &*templates_node : nullptr);
  const std::vector<Site> sites = read_sites(sites_node ? &*sites_node : nullptr);
  std::vector<Instance> instances;
  if (const Node* vehicles = vehicles_node ? &*vehicles_node : nullptr; vehicles != nullptr) {
    expect_map(*vehicles, "vehicles");
    for (const auto& [name, node] : entries_of(vehicles)) {
      instances.push_back(read_explicit(name, node, templates, sites, decode_position));
    }
  }
  if (const Node* fleets = fleets_node ? &*fleets_node : nullptr; fleets != nullptr) {
    expect_map(*fleets, "fleets");
    for (const auto& [name, node] : entries_of(fleets)) {
      auto fleet = read_fleet(name, node, templates, sites, scenario_seed, decode_position);
      for (auto& v : fleet) instances.push_back(std::move(v));
    }
  }
  // The sections stay in the tree (the builder allows them; `canyon describe` shows them):
  // erasing would move the nodes that readers of the tree already point to.
  Expander expander(root, set, vehicle_logs_node ? &*vehicle_logs_node : nullptr);
  for (auto& v : instances) expander.add(std::move(v));
  return set;
}

}  // namespace canyon::sim
