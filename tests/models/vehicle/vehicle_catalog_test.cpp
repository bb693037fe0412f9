// The vehicle catalog: each vehicle file (+ overrides) parsed once per simulation, its
// nominal facts derived once for flight software, and one VehicleModel shared by plants
// with equal inputs. Memory per plant is printed (glibc mallinfo2), not asserted in bytes.

#include <gtest/gtest.h>

#include <malloc.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include "canyon/config/config_tree.hpp"
#include "canyon/gnc/fcs/fcs_module.hpp"
#include "canyon/models/vehicle/vehicle_catalog.hpp"
#include "canyon/runtime/module_factory.hpp"
#include "vehicle_test_util.hpp"

namespace canyon::models {
namespace {

const std::filesystem::path kRoot(CANYON_SOURCE_DIR);
const std::filesystem::path kS1000 = kRoot / "data/vehicles/dji_s1000.yaml";

constexpr const char* kS1000Plant = R"(
vehicle_file: data/vehicles/dji_s1000.yaml
initial: {position_enu_m: [0, 0, 50]}
)";

std::shared_ptr<runtime::Resources> resources_with_catalog() {
  auto resources = std::make_shared<runtime::Resources>();
  resources->put(kVehicleCatalogResource, std::make_shared<VehicleCatalog>());
  return resources;
}

TEST(VehicleCatalog, ParsesEachFileAndOverrideOnce) {
  VehicleCatalog catalog;
  const auto a = catalog.load(kS1000, {kRoot});
  // The same file by another spelling of its path.
  const auto b = catalog.load(kRoot / "data/vehicles/../vehicles/dji_s1000.yaml", {kRoot});
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(catalog.file_loads(), 1);

  const config::Node overrides = config::parse_string("mass: {payload_kg: 2.5}\n", "overrides.yaml");
  const auto c = catalog.load(kS1000, {kRoot}, &overrides);
  const config::Node same_text = config::parse_string("mass: {payload_kg: 2.5}\n", "elsewhere.yaml");
  const auto d = catalog.load(kS1000, {kRoot}, &same_text);
  EXPECT_NE(a.get(), c.get());
  EXPECT_EQ(c.get(), d.get());
  EXPECT_EQ(catalog.file_loads(), 2);
  EXPECT_DOUBLE_EQ(c->params.payload_kg, 2.5);
  EXPECT_DOUBLE_EQ(a->params.payload_kg, 1.0);

  catalog.load(kRoot / "data/vehicles/quad_1p5kg.yaml", {kRoot});
  EXPECT_EQ(catalog.file_loads(), 3);
}

TEST(VehicleCatalog, NominalFactsAreTheFilesAboutTheCombinedCg) {
  const VehicleParams p = load_vehicle_file(kS1000, {kRoot});
  const NominalVehicle n = nominal_vehicle(p);
  EXPECT_DOUBLE_EQ(n.airframe_mass_kg, 6.356);
  EXPECT_DOUBLE_EQ(n.payload_kg, 1.0);
  EXPECT_TRUE(n.inertia_kgm2.isApprox(p.total_inertia_kgm2()));
  ASSERT_EQ(n.rotors.size(), 8u);
  // Payload 1 kg at z = -0.15 m below the airframe CG of 6.356 kg: the combined CG is
  // 0.15 / 7.356 m lower, so every hub sits that much higher relative to it.
  EXPECT_NEAR(n.rotors[0].position_B_m.z(), 0.15 / 7.356, 1e-12);
  ASSERT_TRUE(n.motor.has_value());
  EXPECT_GT(n.motor->torque_constant_Nm_per_A, 0.0);
  EXPECT_DOUBLE_EQ(n.nominal_voltage_V, 6 * 3.7);  // 6S pack
}

TEST(VehicleCatalog, PlantsAndFlightSoftwareShareOneParseAndOneModel) {
  auto resources = resources_with_catalog();
  auto& catalog = *resources->find<VehicleCatalog>(kVehicleCatalogResource);
  std::vector<std::unique_ptr<test::PlantFixture>> plants;
  for (int i = 0; i < 3; ++i) plants.push_back(std::make_unique<test::PlantFixture>(kS1000Plant, 0.01, resources.get()));

  config::Node fcs_node = config::parse_string("vehicle_file: data/vehicles/dji_s1000.yaml\n", "fcs.yaml");
  config::MapReader fcs_params(fcs_node);
  runtime::ModuleSpec fcs_spec{"fcs", fcs_params, kRoot, {kRoot}};
  fcs_spec.resources = resources.get();
  gnc::FcsModule fcs(fcs_spec);

  EXPECT_EQ(catalog.file_loads(), 1);
  EXPECT_EQ(catalog.models_built(), 1);
  EXPECT_EQ(plants[0]->plant->shared_model().get(), plants[1]->plant->shared_model().get());
  EXPECT_EQ(plants[0]->plant->shared_model().get(), plants[2]->plant->shared_model().get());
  EXPECT_EQ(&plants[0]->plant->vehicle(), &plants[2]->plant->vehicle());

  // Another payload (set before initialise, as --set does) is another model of the same
  // description; scenario overrides of vehicle keys are another description.
  test::PlantFixture heavier(kS1000Plant, 0.01, resources.get(), false);
  runtime::Registry reg;
  heavier.plant->register_variables(reg);
  reg.write("uav1.payload_kg", 3.0);
  heavier.plant->initialize({0.01, 1});
  EXPECT_EQ(catalog.file_loads(), 1);
  EXPECT_EQ(catalog.models_built(), 2);
  EXPECT_NE(heavier.plant->shared_model().get(), plants[0]->plant->shared_model().get());
  EXPECT_DOUBLE_EQ(heavier.plant->model().mass_properties().mass_kg, 6.356 + 3.0);

  test::PlantFixture overridden(R"(
vehicle_file: data/vehicles/dji_s1000.yaml
vehicle: {mass: {payload_kg: 0.0}}
)",
                                0.01, resources.get());
  EXPECT_EQ(catalog.file_loads(), 2);
  EXPECT_DOUBLE_EQ(overridden.plant->model().mass_properties().mass_kg, 6.356);
}

TEST(VehicleCatalog, WithoutACatalogEachPlantParsesItsOwn) {
  test::PlantFixture a(kS1000Plant, 0.01);
  test::PlantFixture b(kS1000Plant, 0.01);
  EXPECT_NE(a.plant->shared_model().get(), b.plant->shared_model().get());
  EXPECT_NE(&a.plant->vehicle(), &b.plant->vehicle());
}

/// Heap bytes in use (glibc), for per-plant figures.
double heap_in_use() { return static_cast<double>(mallinfo2().uordblks); }

TEST(VehicleCatalog, PlantMemoryWithAndWithoutSharing) {
  constexpr int kPlants = 50;
  // The fixture keeps its parsed `params:` tree; measured alone and subtracted.
  double params_tree = 0.0;
  {
    std::vector<config::Node> nodes;
    nodes.reserve(kPlants);
    const double start = heap_in_use();
    for (int i = 0; i < kPlants; ++i) nodes.push_back(config::parse_string(kS1000Plant, "inline_plant.yaml"));
    params_tree = (heap_in_use() - start) / kPlants;
  }

  auto per_plant = [&](runtime::Resources* resources, const std::string& yaml) {
    std::vector<std::unique_ptr<test::PlantFixture>> plants;
    plants.reserve(kPlants);
    const double start = heap_in_use();
    for (int i = 0; i < kPlants; ++i) plants.push_back(std::make_unique<test::PlantFixture>(yaml, 0.01, resources));
    return (heap_in_use() - start) / kPlants - params_tree;
  };
  const std::string no_contact = std::string(kS1000Plant) + "contact: {enabled: false}\n";
  const double private_heap = per_plant(nullptr, kS1000Plant);
  const double private_heap_no_contact = per_plant(nullptr, no_contact);
  auto resources = resources_with_catalog();
  per_plant(resources.get(), kS1000Plant);  // the catalog's one description and model are made here
  const double shared_heap = per_plant(resources.get(), kS1000Plant);
  const double shared_heap_no_contact = per_plant(resources.get(), no_contact);
  std::printf("S1000 plant: sizeof(MulticopterPlant) = %zu B, sizeof(VehicleModel) = %zu B; heap per plant: "
              "private parse + model %.0f B (contact off %.0f B), shared catalog %.0f B (contact off %.0f B)\n",
              sizeof(MulticopterPlant), sizeof(VehicleModel), private_heap, private_heap_no_contact, shared_heap,
              shared_heap_no_contact);
  EXPECT_LT(shared_heap, private_heap);
  EXPECT_LT(shared_heap_no_contact, private_heap_no_contact);
}

}  // namespace
}  // namespace canyon::models
