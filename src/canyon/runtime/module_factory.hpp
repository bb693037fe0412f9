#pragma once
/// Module types by name. Built-in modules and plugin modules register here the same way;
/// a scenario names a type and the factory constructs it from its configuration block.

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "canyon/runtime/module.hpp"
#include "canyon/runtime/resources.hpp"

namespace canyon::config {
class MapReader;
class Node;
}

namespace canyon::runtime {

/// The vehicle a module belongs to, when it was instantiated from a vehicle template
/// (scenario `vehicles:` / `fleets:`, docs/scenarios.md "Vehicles"): the facts set once per
/// vehicle that several of its modules need (the plant's and the estimator's start, the
/// FMS's mission). Owned by the simulation; outlives the modules' constructors.
struct VehicleContext {
  std::string name;          ///< "uav7": the prefix of its modules' names and registry paths
  std::size_t index = 0;     ///< order of the vehicle in the scenario
  Eigen::Vector3d start_position_enu_m = Eigen::Vector3d::Zero();  ///< take-off point, local ENU
  double start_yaw_deg = 0.0;  ///< initial yaw, the plant's `initial.euler_deg[2]` convention
  double departure_time_s = 0.0;  ///< when the mission starts (the FMS waits on the ground until)
  /// The mission to fly: a scalar (mission file) or a map (an inline or generated mission);
  /// null when the vehicle entry names none.
  const config::Node* mission = nullptr;
};

/// What a module constructor receives: its instance name and its configuration block
/// (the `params:` map of the module entry). The constructor reads every key it knows;
/// unknown keys are reported by the builder afterwards.
struct ModuleSpec {
  std::string name;
  config::MapReader& params;
  std::filesystem::path base_dir;                   ///< directory of the scenario file
  std::vector<std::filesystem::path> search_paths;  ///< then these, in order
  /// Shared resources of the simulation (the world, ...); null when built outside one.
  Resources* resources = nullptr;
  /// The run's output directory (where logs and summary.json go): modules that write
  /// files (LIDAR scans, camera images) put them under it. Empty outside a simulation.
  std::filesystem::path out_dir;
  /// The vehicle this module is part of (null for scenario-level modules).
  const VehicleContext* vehicle = nullptr;
  /// Resolves a data-file path named in the configuration: absolute as is, else relative
  /// to base_dir, else to each search path. Throws InputError at `where` when not found.
  std::filesystem::path resolve(const std::string& path, const SourceLocation& where) const;
};

using ModuleCreator = std::function<std::unique_ptr<Module>(ModuleSpec&)>;

struct ModuleTypeInfo {
  std::string type;
  std::string description;
  std::string origin;  ///< "built-in" or the plugin path
  ModuleCreator create;
};

class ModuleFactory {
 public:
  /// Throws InputError when the type name is already taken (a plugin may not silently
  /// replace a built-in).
  void register_type(std::string type, std::string description, ModuleCreator create);
  const ModuleTypeInfo* find(std::string_view type) const;
  std::vector<const ModuleTypeInfo*> list() const;
  std::string suggest(std::string_view type) const;
  /// The origin recorded for types registered from now on.
  void set_origin(std::string origin) { origin_ = std::move(origin); }
  /// Removes every type registered with `origin` (a plugin that failed to load).
  void remove_origin(const std::string& origin);
  /// Plugins already loaded into this factory (canonical paths).
  std::vector<std::string>& loaded_plugins() { return loaded_; }

 private:
  std::map<std::string, ModuleTypeInfo, std::less<>> types_;
  std::string origin_ = "built-in";
  std::vector<std::string> loaded_;
};

/// Entry point a plugin shared library exports (C linkage):
///   extern "C" int canyon_plugin_register(canyon::runtime::ModuleFactory& factory);
/// returning kPluginAbiVersion. The loader rejects other versions.
inline constexpr int kPluginAbiVersion = 1;
using PluginRegisterFn = int (*)(ModuleFactory&);

/// Loads a plugin library and lets it register its module types. The handle stays open
/// for the life of the process; loading the same file into the same factory again does
/// nothing. Throws InputError naming the file and the reason when the file is missing, is
/// not a loadable library, lacks the entry point, or has another ABI; the types a rejected
/// plugin registered are removed again.
void load_plugin(const std::string& path, ModuleFactory& factory);

}  // namespace canyon::runtime
