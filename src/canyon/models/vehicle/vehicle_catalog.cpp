#include "canyon/models/vehicle/vehicle_catalog.hpp"

#include <system_error>

#include "canyon/config/config_tree.hpp"
#include "canyon/models/propulsion/motor.hpp"
#include "canyon/runtime/module_factory.hpp"

namespace canyon::models {

namespace {

std::filesystem::path canonical_path(const std::filesystem::path& file) {
  std::error_code ec;
  std::filesystem::path canonical = std::filesystem::weakly_canonical(file, ec);
  return ec ? file.lexically_normal() : canonical;
}

/// Everything that decides what load_vehicle_file returns.
std::string description_key(const std::filesystem::path& canonical,
                            const std::vector<std::filesystem::path>& search_paths,
                            const config::Node* overrides) {
  std::string key = canonical.string();
  for (const auto& p : search_paths) {
    key += '\n';
    key += p.string();
  }
  key += "\n---\n";
  if (overrides != nullptr && overrides->is_map()) key += config::to_yaml(*overrides);
  return key;
}

bool same_mass(const VehicleMass& a, const VehicleMass& b) {
  return a.airframe_kg == b.airframe_kg && a.payload_kg == b.payload_kg;
}

}  // namespace

bool operator==(const WorldParams& a, const WorldParams& b) {
  return a.earth == b.earth && a.origin.lat_rad == b.origin.lat_rad && a.origin.lon_rad == b.origin.lon_rad &&
         a.origin.alt_m == b.origin.alt_m && a.gravity == b.gravity && a.atmosphere == b.atmosphere &&
         a.temperature_offset_K == b.temperature_offset_K && a.constant_density_kgpm3 == b.constant_density_kgpm3;
}

NominalVehicle nominal_vehicle(const VehicleParams& p) {
  NominalVehicle n;
  n.airframe_mass_kg = p.airframe_mass_kg;
  n.payload_kg = p.payload_kg;
  n.inertia_kgm2 = p.total_inertia_kgm2();
  const Vec3 cg = p.cg_offset_B_m();
  n.rotors.reserve(p.rotors.size());
  for (const RotorParams& r : p.rotors) n.rotors.push_back({r.position_B_m - cg, r.axis_B, r.spin});
  n.ct0_N_per_radps2 = p.rotor_aero.ct0_N_per_radps2;
  n.ct1_N_per_radps = p.rotor_aero.ct1_N_per_radps;
  n.cq0_Nm_per_radps2 = p.rotor_aero.cq0_Nm_per_radps2;
  n.cq1_Nm_per_radps = p.rotor_aero.cq1_Nm_per_radps;
  if (p.motor_model == MotorModelKind::kElectrical) {
    n.motor = NominalVehicle::Motor{motor_torque_constant_Nm_per_A(p.motor), p.motor.resistance_ohm,
                                    p.motor.no_load_current_A};
  }
  n.nominal_voltage_V = p.has_battery ? kNominalLipoCellVoltage_V * p.battery.cells_series : p.supply_voltage_V;
  return n;
}

std::shared_ptr<const VehicleModel> make_vehicle_model(const VehicleDescription& vehicle, const VehicleMass& mass,
                                                       const WorldParams& world) {
  VehicleParams params = vehicle.params;
  params.airframe_mass_kg = mass.airframe_kg;
  params.payload_kg = mass.payload_kg;
  return std::make_shared<const VehicleModel>(std::move(params), world);
}

std::shared_ptr<const VehicleDescription> VehicleCatalog::load(const std::filesystem::path& file,
                                                               const std::vector<std::filesystem::path>& search_paths,
                                                               const config::Node* overrides) {
  const std::filesystem::path canonical = canonical_path(file);
  std::string key = description_key(canonical, search_paths, overrides);
  if (const auto it = descriptions_.find(key); it != descriptions_.end()) return it->second;
  auto description = std::make_shared<VehicleDescription>();
  description->file = canonical;
  description->params = load_vehicle_file(file, search_paths, overrides);
  description->nominal = nominal_vehicle(description->params);
  ++file_loads_;
  std::shared_ptr<const VehicleDescription> shared = std::move(description);
  descriptions_.emplace(std::move(key), shared);
  return shared;
}

std::shared_ptr<const VehicleModel> VehicleCatalog::find_model(const VehicleDescription& vehicle,
                                                               const VehicleMass& mass,
                                                               const WorldParams& world) const {
  for (const ModelEntry& e : models_) {
    if (e.vehicle.get() == &vehicle && same_mass(e.mass, mass) && e.world == world) return e.model;
  }
  return nullptr;
}

std::shared_ptr<const VehicleModel> VehicleCatalog::model(const std::shared_ptr<const VehicleDescription>& vehicle,
                                                          const VehicleMass& mass, const WorldParams& world) {
  if (auto found = find_model(*vehicle, mass, world)) return found;
  auto built = make_vehicle_model(*vehicle, mass, world);
  models_.push_back({vehicle, mass, world, built});
  return built;
}

VehicleCatalog* find_vehicle_catalog(const runtime::ModuleSpec& spec) {
  return spec.resources != nullptr ? spec.resources->find<VehicleCatalog>(kVehicleCatalogResource) : nullptr;
}

std::shared_ptr<const VehicleDescription> load_vehicle(const runtime::ModuleSpec& spec,
                                                       const std::filesystem::path& file,
                                                       const config::Node* overrides) {
  if (VehicleCatalog* catalog = find_vehicle_catalog(spec)) return catalog->load(file, spec.search_paths, overrides);
  VehicleCatalog own;
  return own.load(file, spec.search_paths, overrides);
}

}  // namespace canyon::models
