#pragma once
/// Vehicles as units (docs/scenarios.md, "Vehicles and fleets"). A scenario's `templates:`
/// define a vehicle once: its modules, their internal wiring and its logs, with no instance
/// names. `vehicles:` instantiates templates by name; `fleets:` generates many from a count,
/// a placement (grid, seeded random within an area, named sites) and a mission per vehicle
/// (a list, or a seeded origin/destination pattern between sites). Expansion rewrites the
/// tree into scenario-level `modules:`, `connections:`, `set:` and `logs:` before the
/// simulation is built, so everything downstream sees plain modules. `vehicle_logs:` are
/// logs every logging vehicle writes (a template's `logs:` only its own vehicles), to
/// `<out>/<vehicle>/<file>`.
///
/// Names inside a template: `self` is the vehicle itself (its plant, registered as `uav7`);
/// any other module `m` becomes `uav7.m`. A connection end, log variable or `set:` path
/// `m.rest` becomes `uav7.m.rest` (`self.rest` becomes `uav7.rest`); `/name.rest` names a
/// scenario-level module. Registry paths therefore carry the vehicle name:
/// `uav7.fcs.gains.roll.kp`, `uav7.truth.position_enu_m.x`.
///
/// Inputs: the loaded scenario tree, the scenario seed, a position decoder (local ENU or
/// latitude/longitude). Outputs: the rewritten tree and one VehicleContext per vehicle.
/// Errors: InputError naming file, line and key (unknown template, duplicate name, more
/// vehicles than sites, bad placement).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "canyon/config/config_tree.hpp"
#include "canyon/runtime/module_factory.hpp"

namespace canyon::sim {

/// Decodes a position node (`[x, y, z]` local ENU, or a latitude/longitude map) to local
/// ENU metres; `height_above_ground_m` is added to the ground height where the node gives
/// a ground-relative altitude (or none).
using PositionDecoder =
    std::function<Eigen::Vector3d(const config::Node& node, double height_above_ground_m)>;

struct VehicleSet {
  /// One per vehicle in scenario order (explicit vehicles first, then fleets); stable
  /// addresses, because modules keep pointers to their context.
  std::vector<std::unique_ptr<runtime::VehicleContext>> vehicles;
  std::vector<std::string> template_of;  ///< parallel to vehicles
  std::vector<std::string> fleet_of;     ///< parallel; "" for an explicit vehicle
  /// Module name -> index into `vehicles`, for every module a template created.
  std::unordered_map<std::string, std::size_t> module_vehicle;
  /// Missions the vehicles point to (VehicleContext::mission): owned here.
  std::vector<std::unique_ptr<config::Node>> missions;

  const runtime::VehicleContext* vehicle_of(const std::string& module) const {
    const auto it = module_vehicle.find(module);
    return it == module_vehicle.end() ? nullptr : vehicles[it->second].get();
  }
};

/// Top-level keys the expansion reads (they stay in the tree; the builder skips them).
inline const std::vector<std::string>& vehicle_section_keys() {
  static const std::vector<std::string> kKeys = {"templates", "vehicles", "fleets", "sites", "vehicle_logs"};
  return kKeys;
}

/// Expands `templates:`, `vehicles:`, `fleets:`, `sites:` and `vehicle_logs:` of `root` into
/// its `modules:`, `connections:`, `set:` and `logs:` maps, which must exist already.
VehicleSet expand_vehicles(config::Node& root, std::uint64_t scenario_seed,
                           const PositionDecoder& decode_position);

/// The name a template-relative path takes in vehicle `vehicle` (see the header comment).
std::string vehicle_path(const std::string& vehicle, const std::string& relative);

}  // namespace canyon::sim
