/// The CFD wind field of the default city (data/wind/procedural_seed1_cfd.vtk, made by
/// tools/cfd/run_city_cfd.py with OpenFOAM; docs/models/wind_cfd.md), and the wind_field
/// module's "zero wind inside the world's buildings" (a WorldBuilder box, a coarse grid).

#include <gtest/gtest.h>

#include "../../support/heap_counter.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "canyon/config/config_tree.hpp"
#include "canyon/models/wind/boundary_layer.hpp"
#include "canyon/models/wind/gridded_wind_field.hpp"
#include "canyon/models/wind/vtk_legacy.hpp"
#include "canyon/models/wind/wind_field.hpp"
#include "canyon/models/world/procedural_city.hpp"
#include "canyon/models/world/world.hpp"
#include "canyon/runtime/registry.hpp"
#include "canyon/runtime/resources.hpp"
#include "canyon/sim/simulation.hpp"

namespace canyon::models {
namespace {

namespace w = world;

// ---------------------------------------------------------------------------------------
// The module with a world: a box building 20 x 10 x 30 m at x 10..30, y 20..30.

std::shared_ptr<w::World> box_world() {
  w::WorldBuilder b(Geodetic{});
  w::ImportReport report;
  w::Footprint fp;
  fp.feature_id = "box";
  fp.polygons.push_back({{{10, 20}, {30, 20}, {30, 30}, {10, 30}}, {}});
  fp.height_m = 30.0;
  EXPECT_TRUE(b.add_building(fp, report));
  return std::make_shared<w::World>(b.build());
}

/// A wind_field module built from inline params, with or without the world resource, and
/// registered so its truth input can be written by path.
struct Rig {
  config::Node root;
  std::unique_ptr<config::MapReader> params;
  runtime::Resources resources;
  std::unique_ptr<WindField> wind;
  runtime::Registry reg;

  Rig(const std::string& yaml, std::shared_ptr<w::World> world)
      : root(config::parse_string(yaml, "inline_params.yaml")) {
    params = std::make_unique<config::MapReader>(root);
    if (world) resources.put<w::World>("world", std::move(world));
    runtime::ModuleSpec spec{"wind", *params, CANYON_SOURCE_DIR, {CANYON_SOURCE_DIR}, &resources};
    wind = std::make_unique<WindField>(spec);
    params->finish();
    wind->register_variables(reg);
    wind->initialize({0.01, 7, nullptr, {}});
  }
  Vec3 at(const Vec3& p) {
    const char* axis[] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      reg.write(std::string("wind.truth.position_enu_m.") + axis[a], p[a]);
    }
    wind->step({1, 0.01, 0.01});
    return {reg.find("wind.wind_enu_mps.x")->read(), reg.find("wind.wind_enu_mps.y")->read(),
            reg.find("wind.wind_enu_mps.z")->read()};
  }
  bool solid() const { return reg.find("wind.inside_solid")->read() != 0.0; }
};

/// A coarse field file (50 m spacing, every node fluid with wind (3, 1, 0) m/s): the grid
/// cannot see the 20 m box at all.
std::filesystem::path coarse_field_file() {
  VectorGrid g = make_uniform_grid({3, 3, 3}, Vec3(-30.0, -30.0, 0.0), Vec3(50.0, 50.0, 50.0));
  for (std::size_t n = 0; n < g.node_count(); ++n) {
    g.vectors[3 * n] = 3.0f;
    g.vectors[3 * n + 1] = 1.0f;
  }
  const auto path = std::filesystem::path(CANYON_BINARY_DIR) / "cfd_test_coarse_field.vtk";
  write_legacy_vtk(path, g, VtkEncoding::kAscii);
  return path;
}

TEST(WindFieldWorldSolids, ZeroInsideTheWorldsBuildingEvenWhereTheGridIsCoarse) {
  const std::string params =
      "{field_file: '" + coarse_field_file().string() + "', field_combine: replace}";
  Rig with_world(params, box_world());
  Rig without_world(params, nullptr);
  const Vec3 field(3.0, 1.0, 0.0);
  // Inside the box (centre, near a wall, under the roof): zero and solid with the world;
  // the grid alone calls it fluid and returns the field.
  for (const Vec3& p : {Vec3(20.0, 25.0, 15.0), Vec3(10.2, 21.0, 2.0), Vec3(29.9, 29.9, 29.9)}) {
    EXPECT_EQ(with_world.at(p), Vec3::Zero()) << p.transpose();
    EXPECT_TRUE(with_world.solid());
    EXPECT_TRUE(without_world.at(p).isApprox(field, 1e-6)) << p.transpose();
    EXPECT_FALSE(without_world.solid());
  }
  // Just outside each face and above the roof: the field, not solid.
  for (const Vec3& p : {Vec3(9.9, 25.0, 15.0), Vec3(30.1, 25.0, 15.0), Vec3(20.0, 19.9, 15.0),
                        Vec3(20.0, 30.1, 15.0), Vec3(20.0, 25.0, 30.1)}) {
    EXPECT_TRUE(with_world.at(p).isApprox(field, 1e-6)) << p.transpose();
    EXPECT_FALSE(with_world.solid());
  }
}

TEST(WindFieldWorldSolids, ProfileOnlyWindIsZeroInsideTooAndTheSwitchTurnsItOff) {
  // No field at all: the log law outside, zero inside the building.
  Rig rig("{profile: log_law, speed_mps: 5.0, from_deg: 270.0, roughness_length_m: 0.5}",
          box_world());
  EXPECT_EQ(rig.at(Vec3(20.0, 25.0, 10.0)), Vec3::Zero());
  EXPECT_TRUE(rig.solid());
  const Vec3 outside = rig.at(Vec3(0.0, 25.0, 10.0));
  EXPECT_NEAR(outside.x(), 5.0, 1e-9);  // the reference speed at the reference height
  EXPECT_FALSE(rig.solid());
  // world_solids: false ignores the world.
  Rig off("{profile: log_law, speed_mps: 5.0, from_deg: 270.0, roughness_length_m: 0.5, "
          "world_solids: false}",
          box_world());
  EXPECT_NEAR(off.at(Vec3(20.0, 25.0, 10.0)).x(), 5.0, 1e-9);
  EXPECT_FALSE(off.solid());
}

TEST(WindFieldWorldSolids, WithAWorldTheGridIsInterpolatedUpToTheWall) {
  // A grid whose node at x = 10 is solid (zero) and the others carry 4 m/s east; the world
  // has no building there, so points near that node are fluid and get the trilinear blend
  // with the solid node as zero (the grid alone would call them solid).
  VectorGrid g = make_uniform_grid({3, 1, 1}, Vec3(0.0, 0.0, 10.0), Vec3(10.0, 1.0, 1.0));
  g.vectors = {4.0f, 0, 0, 0, 0, 0, 4.0f, 0, 0};
  const auto path = std::filesystem::path(CANYON_BINARY_DIR) / "cfd_test_line_field.vtk";
  write_legacy_vtk(path, g, VtkEncoding::kAscii);
  const std::string params = "{field_file: '" + path.string() + "', field_combine: replace}";
  Rig with_world(params, box_world());  // the box is at y 20..30, away from y = 0
  Rig without_world(params, nullptr);
  EXPECT_NEAR(with_world.at(Vec3(8.0, 0.0, 10.0)).x(), 4.0 * 0.2, 1e-6);  // t = 0.8 toward 0
  EXPECT_FALSE(with_world.solid());
  EXPECT_EQ(without_world.at(Vec3(8.0, 0.0, 10.0)), Vec3::Zero());
  EXPECT_TRUE(without_world.solid());
}

TEST(WindFieldWorldSolids, StepWithTheWorldDoesNotAllocate) {
  Rig rig("{field_file: data/wind/example_field.vtk, profile: log_law, speed_mps: 4.0, "
          "roughness_length_m: 0.3}",
          box_world());
  const auto slot = [&](const char* path) {
    return static_cast<double*>(rig.reg.find(path)->data());
  };
  double* x = slot("wind.truth.position_enu_m.x");
  double* y = slot("wind.truth.position_enu_m.y");
  double* z = slot("wind.truth.position_enu_m.z");
  int solid_steps = 0;
  const long before = canyon::test::heap_calls();
  for (int k = 0; k < 1000; ++k) {
    *x = -10.0 + 0.05 * k;  // through the box (x 10..30) at y 25, z 12
    *y = 25.0;
    *z = 12.0;
    rig.wind->step({k, k * 0.01, 0.01});
    solid_steps += rig.solid() ? 1 : 0;
  }
  EXPECT_EQ(canyon::test::heap_calls() - before, 0);
  // x in [10, 30] (steps 400..800): inside, or within the 1 cm probe of the walls.
  EXPECT_EQ(solid_steps, 401);
}

// ---------------------------------------------------------------------------------------
// The shipped CFD field of the default city (procedural city, seed 1, default parameters):
// OpenFOAM simpleFoam, inflow from 247.5 deg (WSW), log law 5 m/s at 10 m, z0 0.5 m.

constexpr double kUrefMps = 5.0;
constexpr double kZrefM = 10.0;
constexpr double kZ0M = 0.5;
constexpr double kFromDeg = 247.5;

const std::filesystem::path kShipped =
    std::filesystem::path(CANYON_SOURCE_DIR) / "data/wind/procedural_seed1_cfd.vtk";

/// The inflow profile OpenFOAM's atmBoundaryLayerInletVelocity imposes:
/// U = u*/kappa ln((z + z0)/z0) with u* = kappa Uref / ln((Zref + z0)/z0).
double inflow_speed_mps(double z_m) {
  return kUrefMps * std::log((z_m + kZ0M) / kZ0M) / std::log((kZrefM + kZ0M) / kZ0M);
}

class ShippedCfdField : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    grid_ = std::make_unique<VectorGrid>(read_legacy_vtk(kShipped));
    field_ = std::make_unique<GriddedWindField>(
        GriddedWindField::load({{0.0, kShipped}}, {}, GriddedWindFieldOptions{}));
    // The buildings the CFD meshed: those of the default city (seed 1) whose bounding-box
    // centre lies within +-210 m of the origin (tools/cfd/run_city_cfd.py --extent-m 420).
    w::WorldBuilder b(Geodetic{});
    w::ImportReport report;
    for (const w::Footprint& fp : w::generate_procedural_city(w::ProceduralCityParams{})) {
      Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
      for (const auto& polygon : fp.polygons) {
        for (const auto& q : polygon.outer) {
          lo = lo.cwiseMin(Vec3(q.x(), q.y(), 0.0));
          hi = hi.cwiseMax(Vec3(q.x(), q.y(), 0.0));
        }
      }
      const Vec3 c = 0.5 * (lo + hi);
      if (std::abs(c.x()) <= 210.0 && std::abs(c.y()) <= 210.0) b.add_building(fp, report);
    }
    world_ = std::make_unique<w::World>(b.build());
    ASSERT_EQ(world_->count(w::ObjectKind::kBuilding), 81u);
  }
  static void TearDownTestSuite() {
    grid_.reset();
    field_.reset();
    world_.reset();
  }
  static Vec3 node(int i, int j, int k) {
    return {grid_->axes[0][i], grid_->axes[1][j], grid_->axes[2][k]};
  }
  static bool in_building(const Vec3& p) {
    const Vec3 h = Vec3::Constant(0.01);
    const w::BoxQuery q = world_->query_box({p - h, p + h});
    return q.occupancy != w::Occupancy::kFree && q.object &&
           world_->object(*q.object).kind == w::ObjectKind::kBuilding;
  }
  static inline std::unique_ptr<VectorGrid> grid_;
  static inline std::unique_ptr<GriddedWindField> field_;
  static inline std::unique_ptr<w::World> world_;
};

TEST_F(ShippedCfdField, IsImageDataOverTheCityCentreWithFiniteValues) {
  EXPECT_TRUE(grid_->uniform());
  EXPECT_FALSE(grid_->solid.empty());
  for (int a = 0; a < 2; ++a) {  // covers the central 4 x 4 blocks, +-210 m, and more
    EXPECT_LE(grid_->axes[a].front(), -200.0);
    EXPECT_GE(grid_->axes[a].back(), 200.0);
  }
  EXPECT_GE(grid_->axes[2].back(), 40.0);
  for (float v : grid_->vectors) ASSERT_TRUE(std::isfinite(v));
  // Nothing faster than a plausible bound: speed-up over the roofs of tall buildings in a
  // 5 m/s (at 10 m) wind stays well under 3 x the inflow speed at the top of the grid.
  const double bound = 3.0 * inflow_speed_mps(grid_->axes[2].back());
  for (std::size_t n = 0; n < grid_->node_count(); ++n) {
    ASSERT_LT(grid_->vector_at(n).norm(), bound) << n;
  }
}

TEST_F(ShippedCfdField, SolidNodesAreExactlyTheNodesInsideTheCitysBuildings) {
  // The mask comes from the city geometry the CFD meshed; check it against the World built
  // from the same generator (a different code path: Embree, not the resampler's ray parity).
  // Nodes within 0.1 m of a surface are skipped: the OBJ the tool meshed rounds vertices to
  // 6 significant digits (< 1 mm here) and the probe box is 1 cm.
  std::size_t solid = 0, checked = 0, mismatches = 0;
  for (int k = 0; k < grid_->dims[2]; ++k) {
    for (int j = 0; j < grid_->dims[1]; j += 3) {
      for (int i = 0; i < grid_->dims[0]; i += 3) {
        const std::size_t n = grid_->node_index(i, j, k);
        const bool s = grid_->solid[n] != 0;
        if (s) ASSERT_EQ(grid_->vector_at(n), Vec3::Zero());
        if (world_->nearest(node(i, j, k), 0.1)) continue;
        solid += s;
        ++checked;
        if (s != in_building(node(i, j, k))) ++mismatches;
      }
    }
  }
  EXPECT_GT(solid, checked / 20);  // the city centre is densely built
  EXPECT_EQ(mismatches, 0u);
}

/// Index of the lattice level at the reference height (a node: the lattice starts at 2 m
/// with 4 m steps).
int reference_level(const VectorGrid& g) {
  const int k = static_cast<int>(std::lround((kZrefM - g.axes[2].front()) / (g.axes[2][1] - g.axes[2][0])));
  EXPECT_NEAR(g.axes[2][k], kZrefM, 1e-9);
  return k;
}

/// The speeds at the reference height on the lattice's most upwind nodes: along-wind
/// coordinate s = p . e_toward within 20 m of its minimum (the south-west corner, which the
/// tool placed 130 m upwind of the meshed square, in the approach flow).
std::vector<Vec3> upwind_corner_winds(const VectorGrid& g) {
  const int k = reference_level(g);
  const Vec3 toward = wind_toward_enu(kFromDeg);
  double s_min = 1e9;
  for (int j = 0; j < g.dims[1]; ++j) {
    for (int i = 0; i < g.dims[0]; ++i) {
      s_min = std::min(s_min, Vec3(g.axes[0][i], g.axes[1][j], 0.0).dot(toward));
    }
  }
  std::vector<Vec3> winds;
  for (int j = 0; j < g.dims[1]; ++j) {
    for (int i = 0; i < g.dims[0]; ++i) {
      if (Vec3(g.axes[0][i], g.axes[1][j], 0.0).dot(toward) <= s_min + 20.0) {
        winds.push_back(g.vector_at(g.node_index(i, j, k)));
      }
    }
  }
  return winds;
}

TEST_F(ShippedCfdField, InflowAtTheUpstreamBoundaryFollowsTheLogLaw) {
  // At the reference height on the upstream corner of the lattice, the speed is the log law
  // the CFD inlet imposed (5 m/s at 10 m) within 15 % (the flow has crossed ~40 m of rough
  // fetch and feels the city's blockage ahead), and it blows from the inflow direction
  // within 15 deg.
  const Vec3 toward = wind_toward_enu(kFromDeg);
  const std::vector<Vec3> winds = upwind_corner_winds(*grid_);
  ASSERT_GE(winds.size(), 20u);
  double sum = 0.0;
  for (const Vec3& u : winds) {
    sum += u.norm();
    EXPECT_GT(u.dot(toward), std::cos(15.0 * std::numbers::pi / 180.0) * u.norm());
    EXPECT_LT(std::abs(u.z()), 0.1 * u.norm());
  }
  EXPECT_NEAR(sum / winds.size() / inflow_speed_mps(kZrefM), 1.0, 0.15);
}

TEST_F(ShippedCfdField, WindIsReducedInTheLeeOfBuildings) {
  // At 10 m, the fluid nodes 4 m downwind of a building wall (building upwind of them) are
  // sheltered: their mean speed is well below the approach flow's at the upwind corner and
  // below the inflow log law's 5 m/s (the wake's recirculation, RANS or measured, has
  // mean speeds of a fraction of the approach flow).
  const int k = reference_level(*grid_);
  const Vec3 toward = wind_toward_enu(kFromDeg);
  double lee_sum = 0.0;
  int lee_n = 0;
  for (int j = 0; j < grid_->dims[1]; ++j) {
    for (int i = 0; i < grid_->dims[0]; ++i) {
      const std::size_t n = grid_->node_index(i, j, k);
      if (grid_->solid[n] != 0) continue;
      if (in_building(node(i, j, k) - 4.0 * toward)) {
        lee_sum += grid_->vector_at(n).norm();
        ++lee_n;
      }
    }
  }
  ASSERT_GT(lee_n, 100);
  double open = 0.0;
  const std::vector<Vec3> winds = upwind_corner_winds(*grid_);
  for (const Vec3& u : winds) open += u.norm() / winds.size();
  const double lee = lee_sum / lee_n;
  EXPECT_LT(lee, 0.6 * open) << "lee " << lee << " m/s, upwind corner " << open << " m/s";
  EXPECT_LT(lee, 0.6 * inflow_speed_mps(kZrefM));
}

TEST_F(ShippedCfdField, SamplesAreZeroInsideBuildingsAndSmoothOutside) {
  // Through GriddedWindField (what the module uses without a world): a point whose nearest
  // node is solid is zero; the roofs of the tallest buildings are solid at mid-height.
  std::size_t inside = 0;
  for (int j = 0; j + 1 < grid_->dims[1]; j += 5) {
    for (int i = 0; i + 1 < grid_->dims[0]; i += 5) {
      const Vec3 p = node(i, j, 1) + Vec3(0.3, 0.4, 0.2);
      const FieldSample s = field_->sample(p, 0.0);
      if (s.region == FieldRegion::kSolid) {
        ++inside;
        EXPECT_EQ(s.wind_enu_mps, Vec3::Zero());
      } else {
        ASSERT_EQ(s.region, FieldRegion::kFluid);
        EXPECT_TRUE(s.wind_enu_mps.allFinite());
      }
    }
  }
  EXPECT_GT(inside, 0u);
  // The module with the world: zero inside a building wherever the grid is, e.g. at the
  // centre of each solid node's voxel.
  int checked = 0;
  for (std::size_t n = 0; n < grid_->node_count() && checked < 50; n += 997) {
    if (grid_->solid[n] == 0) continue;
    const int i = static_cast<int>(n % grid_->dims[0]);
    const int j = static_cast<int>((n / grid_->dims[0]) % grid_->dims[1]);
    const int kk = static_cast<int>(n / (static_cast<std::size_t>(grid_->dims[0]) * grid_->dims[1]));
    EXPECT_TRUE(in_building(node(i, j, kk)));
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST_F(ShippedCfdField, DefaultMissionFliesThroughTheFieldInTheScenario) {
  // scenarios/wind/default_city_cfd.yaml: while the S1000 cruises at 20 m through the
  // streets, the wind it receives is the CFD field at its position (field_combine: replace;
  // read one tick later, so within what 5 m/s x 10 ms of travel changes: 0.1 m/s), and the
  // city shelters it: on average slower than the open log law at 20 m (the mission's
  // streets include one along the wind, which channels the flow, so only a modest
  // reduction is asserted: measured 0.87 of the log law on the default mission).
  runtime::ModuleFactory factory;
  sim::register_builtin_modules(factory);
  sim::RunOptions options;
  options.write_outputs = false;
  options.duration_s = 60.0;
  auto s = sim::Simulation::from_file("scenarios/wind/default_city_cfd.yaml", options, factory);
  auto& reg = s->scheduler().registry();
  const auto vec = [&](const std::string& path) {
    return Vec3(reg.find(path + ".x")->read(), reg.find(path + ".y")->read(),
                reg.find(path + ".z")->read());
  };
  int cruising = 0;
  double speed_sum = 0.0;
  while (s->scheduler().tick() < s->end_tick()) {
    s->step();
    if (s->scheduler().tick() % 100 != 0) continue;
    const Vec3 p = vec("uav1.truth.position_enu_m");
    if (p.z() < 15.0) continue;
    const Vec3 wind = vec("uav1.wind.wind_enu_mps");
    const FieldSample expected = field_->sample(p, 0.0, SolidTest::kCaller);
    ASSERT_EQ(expected.region, FieldRegion::kFluid);
    EXPECT_LT((wind - expected.wind_enu_mps).norm(), 0.1) << "at " << p.transpose();
    speed_sum += wind.norm();
    ++cruising;
  }
  ASSERT_GT(cruising, 20);
  EXPECT_LT(speed_sum / cruising, 0.95 * inflow_speed_mps(20.0));
  EXPECT_LT(std::abs(reg.find("uav1.truth.roll_rad")->read()), 0.5);
}

}  // namespace
}  // namespace canyon::models
