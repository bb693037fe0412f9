#pragma once
/// Vehicle files loaded once per simulation and shared read-only: a fleet of 1,000 S1000s
/// parses dji_s1000.yaml once (not twice per vehicle, plant and flight software) and its
/// plants share one VehicleModel.
///
/// Who may touch it when: the simulation `put`s one catalog as the shared resource
/// "vehicle_catalog" (runtime/resources.hpp); module constructors and initialize() fill it
/// (the simulation is built and initialised on one thread); once stepping starts it is
/// read-only (find_model only). What it hands out is immutable, so any worker may read it.
/// Without a catalog (unit tests) a module parses privately (load_vehicle below).

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "canyon/models/vehicle/vehicle_model.hpp"
#include "canyon/models/vehicle/vehicle_params.hpp"

namespace canyon::config {
class Node;
}
namespace canyon::runtime {
struct ModuleSpec;
}

namespace canyon::models {

/// Name of the catalog resource.
inline constexpr const char* kVehicleCatalogResource = "vehicle_catalog";

/// What flight software may know of a vehicle from its file: the nominal mass properties,
/// rotor geometry and a static propulsion model (no battery state, no aerodynamics).
struct NominalVehicle {
  double airframe_mass_kg = 0.0;  ///< everything but payload, battery included
  double payload_kg = 0.0;        ///< the file's payload
  Mat3 inertia_kgm2 = Mat3::Identity();  ///< airframe + the file's payload, about the combined CG, body FLU
  /// Rotor hubs relative to the combined CG (file payload), unit thrust axes, spin signs.
  std::vector<RotorParams> rotors;
  double ct0_N_per_radps2 = 0.0, ct1_N_per_radps = 0.0;     ///< static thrust T = ct0 w^2 + ct1 w
  double cq0_Nm_per_radps2 = 0.0, cq1_Nm_per_radps = 0.0;   ///< static drag torque, same form
  struct Motor {
    double torque_constant_Nm_per_A = 0.0;  ///< = back-EMF constant, V s/rad
    double resistance_ohm = 0.0;
    double no_load_current_A = 0.0;
  };
  std::optional<Motor> motor;  ///< electrical motors only (nullopt: first-order motors)
  /// Battery: cells in series x 3.7 V (LiPo nominal); else the ideal supply voltage.
  double nominal_voltage_V = 0.0;
};

/// Nominal cell voltage of the lithium-polymer packs the vehicle files describe [V].
inline constexpr double kNominalLipoCellVoltage_V = 3.7;

/// Derives the nominal facts from parsed vehicle parameters. Pure.
[[nodiscard]] NominalVehicle nominal_vehicle(const VehicleParams& p);

/// One vehicle file (with its scenario overrides), parsed. Immutable once made.
struct VehicleDescription {
  std::filesystem::path file;  ///< canonical path of the vehicle file
  VehicleParams params;        ///< as parsed, overrides merged
  NominalVehicle nominal;      ///< derived from params
};

/// Masses a plant may set for its vehicle (registry parameters), replacing the file's.
struct VehicleMass {
  double airframe_kg = 0.0;
  double payload_kg = 0.0;
};

/// A model of `vehicle` with `mass` over `world` (not cached; VehicleCatalog::model caches).
[[nodiscard]] std::shared_ptr<const VehicleModel> make_vehicle_model(const VehicleDescription& vehicle,
                                                                     const VehicleMass& mass,
                                                                     const WorldParams& world);

class VehicleCatalog {
 public:
  /// The description of `file` with `overrides` (a `vehicle:` map merged over the file's,
  /// or null) as load_vehicle_file parses it, data files resolving next to the file and
  /// then in `search_paths`. Parsed on the first request for this (canonical file, search
  /// paths, overrides serialized as YAML); later requests share it. Throws InputError as
  /// load_vehicle_file does (nothing is cached then).
  std::shared_ptr<const VehicleDescription> load(const std::filesystem::path& file,
                                                 const std::vector<std::filesystem::path>& search_paths,
                                                 const config::Node* overrides = nullptr);

  /// The model of `vehicle` (from this catalog or not) with `mass` over `world`, built on
  /// the first request for equal inputs, shared afterwards. Keeps `vehicle` alive.
  std::shared_ptr<const VehicleModel> model(const std::shared_ptr<const VehicleDescription>& vehicle,
                                            const VehicleMass& mass, const WorldParams& world);
  /// The cached model for these inputs, or null. Read-only: safe while the run steps.
  std::shared_ptr<const VehicleModel> find_model(const VehicleDescription& vehicle, const VehicleMass& mass,
                                                 const WorldParams& world) const;

  /// Vehicle files parsed so far (one per distinct file + search paths + overrides).
  int file_loads() const { return file_loads_; }
  /// Models built so far (one per distinct description + mass + world).
  int models_built() const { return static_cast<int>(models_.size()); }

 private:
  struct ModelEntry {
    std::shared_ptr<const VehicleDescription> vehicle;
    VehicleMass mass;
    WorldParams world;
    std::shared_ptr<const VehicleModel> model;
  };
  std::map<std::string, std::shared_ptr<const VehicleDescription>, std::less<>> descriptions_;
  std::vector<ModelEntry> models_;
  int file_loads_ = 0;
};

/// The simulation's catalog (resource kVehicleCatalogResource of spec.resources), or null.
[[nodiscard]] VehicleCatalog* find_vehicle_catalog(const runtime::ModuleSpec& spec);

/// Loads `file` through the simulation's catalog, or privately when `spec` has none.
[[nodiscard]] std::shared_ptr<const VehicleDescription> load_vehicle(const runtime::ModuleSpec& spec,
                                                                     const std::filesystem::path& file,
                                                                     const config::Node* overrides = nullptr);

/// Value equality of every field (the model cache's key).
[[nodiscard]] bool operator==(const WorldParams& a, const WorldParams& b);

}  // namespace canyon::models
