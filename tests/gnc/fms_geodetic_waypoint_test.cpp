// FMS goto waypoints given as latitude, longitude and altitude: converted into the scenario
// origin's ENU frame (models/earth/geo_position.hpp) when the mission loads, checked against
// GeographicLib's LocalCartesian, with the errors a mission author can make.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <memory>
#include <string>

#include "../support/input_error.hpp"
#include "canyon/config/config_tree.hpp"
#include "canyon/core/units.hpp"
#include "canyon/gnc/fms/fms_module.hpp"
#include "canyon/models/world/world.hpp"
#include "canyon/runtime/resources.hpp"

namespace canyon::gnc {
namespace {

using canyon::test::input_error_message;
using ::testing::HasSubstr;

constexpr double kLat0Deg = 60.1699, kLon0Deg = 24.9384, kAlt0M = 20.0;
const models::Geodetic kOrigin{units::deg_to_rad(kLat0Deg), units::deg_to_rad(kLon0Deg), kAlt0M};

std::string mission(const std::string& goto_state) {
  return R"(mission:
  name: geo
  states:
    takeoff: {command: takeoff, altitude_agl_m: 10, next: a}
    a: )" +
         goto_state + R"(
    done: {command: done}
)";
}

/// The FMS built from `yaml` (its params) with `resources`.
std::unique_ptr<FmsModule> make_fms(const std::string& yaml, runtime::Resources* resources) {
  const config::Node params_node = config::parse_string(yaml, "fms.yaml");
  config::MapReader params(params_node);
  runtime::ModuleSpec spec{.name = "fms", .params = params, .resources = resources};
  auto fms = std::make_unique<FmsModule>(spec);
  params.finish();
  return fms;
}

const FmsModule::State& state(const FmsModule& fms, const std::string& name) {
  for (const auto& st : fms.states()) {
    if (st.name == name) return st;
  }
  throw std::runtime_error("no state " + name);
}

TEST(FmsGeodeticWaypoint, ConvertedIntoTheOriginsEnuFrame) {
  runtime::Resources resources;
  resources.put("origin", std::make_shared<models::Geodetic>(kOrigin));
  const GeographicLib::LocalCartesian oracle(kLat0Deg, kLon0Deg, kAlt0M);
  double x = 0, y = 0, z = 0;

  // Above the ground: z is the AGL as given (flat ground at z = 0 without a world).
  auto agl =
      make_fms(mission("{command: goto, waypoint: {latitude_deg: 60.1710, longitude_deg: 24.9360, "
                       "altitude_agl_m: 25.0}, next: done}"),
               &resources);
  const Eigen::Vector3d& a = state(*agl, "a").waypoint;
  oracle.Forward(60.1710, 24.9360, kAlt0M + 25.0, x, y, z);
  EXPECT_NEAR(a.x(), x, 1e-3);
  EXPECT_NEAR(a.y(), y, 1e-3);
  EXPECT_NEAR(a.z(), 25.0, 1e-6);
  EXPECT_LT(a.x(), -100.0);  // west of the origin
  EXPECT_GT(a.y(), 100.0);   // and north

  // Above the ellipsoid: the AGL is the ENU height above the ground.
  auto msl =
      make_fms(mission("{command: goto, waypoint: {latitude_deg: 60.1690, longitude_deg: 24.9400, "
                       "altitude_msl_m: 50.0}, next: done}"),
               &resources);
  const Eigen::Vector3d& b = state(*msl, "a").waypoint;
  oracle.Forward(60.1690, 24.9400, 50.0, x, y, z);
  EXPECT_NEAR(b.x(), x, 1e-6);
  EXPECT_NEAR(b.y(), y, 1e-6);
  EXPECT_NEAR(b.z(), z, 1e-6);
  EXPECT_NEAR(b.z(), 30.0, 0.01);  // 50 m MSL over an origin 20 m up

  // Negative control: the ENU key is unchanged.
  auto enu =
      make_fms(mission("{command: goto, waypoint_enu_m: [10, 20, 15], next: done}"), &resources);
  EXPECT_EQ(state(*enu, "a").waypoint, Eigen::Vector3d(10, 20, 15));
}

TEST(FmsGeodeticWaypoint, UsesTheWorldsTerrainAndOriginWithoutAnOriginResource) {
  models::world::WorldBuilder builder(kOrigin);
  builder.set_terrain(models::world::Terrain::flat(4.0));
  runtime::Resources resources;
  resources.put("world", std::make_shared<models::world::World>(builder.build()));
  auto fms =
      make_fms(mission("{command: goto, waypoint: {latitude_deg: 60.1690, longitude_deg: 24.9400, "
                       "altitude_msl_m: 50.0}, next: done}"),
               &resources);
  const GeographicLib::LocalCartesian oracle(kLat0Deg, kLon0Deg, kAlt0M);
  double x = 0, y = 0, z = 0;
  oracle.Forward(60.1690, 24.9400, 50.0, x, y, z);
  EXPECT_NEAR(state(*fms, "a").waypoint.z(), z - 4.0, 1e-6);
}

TEST(FmsGeodeticWaypoint, ErrorsNameFileLineAndKey) {
  runtime::Resources with_origin;
  with_origin.put("origin", std::make_shared<models::Geodetic>(kOrigin));
  runtime::Resources empty;
  const auto error = [](const std::string& goto_state, runtime::Resources* resources) {
    return input_error_message([&] { (void)make_fms(mission(goto_state), resources); });
  };
  EXPECT_THAT(error("{command: goto, waypoint: {latitude_deg: 60.17, longitude_deg: 24.94, "
                    "altitude_agl_m: 20}, "
                    "next: done}",
                    &empty),
              HasSubstr("fms.yaml:5:24: mission.states.a.waypoint: a geodetic waypoint needs the "
                        "scenario origin"));
  EXPECT_THAT(error("{command: goto, waypoint: {latitude_deg: 60.17, longitude_deg: 24.94, "
                    "altitude_agl_m: 20}, "
                    "waypoint_enu_m: [1, 2, 3], next: done}",
                    &with_origin),
              HasSubstr("give waypoint_enu_m or waypoint, not both"));
  EXPECT_THAT(
      error("{command: goto, waypoint: [1, 2, 3], next: done}", &with_origin),
      HasSubstr(
          "mission.states.a.waypoint: expected {latitude_deg, longitude_deg, altitude_agl_m or "
          "altitude_msl_m} (an ENU waypoint is waypoint_enu_m"));
  EXPECT_THAT(
      error("{command: goto, waypoint: {latitude_deg: 60.17, longitude_deg: 24.94}, next: done}",
            &with_origin),
      HasSubstr("mission.states.a.waypoint: missing the altitude"));
  EXPECT_THAT(error("{command: goto, waypoint: {latitude_deg: 60.17, longitude_deg: 24.94, "
                    "altitude_msl_m: 5}, "
                    "next: done}",
                    &with_origin),
              HasSubstr("mission.states.a.waypoint: the waypoint is 15.00 m below the ground"));
  EXPECT_THAT(error("{command: goto, waypoint: {latitude_deg: 60.17, longitude_deg: 24.94, "
                    "altitude_agl_m: 20, "
                    "speed_mps: 3}, next: done}",
                    &with_origin),
              HasSubstr("mission.states.a.waypoint.speed_mps: unknown key 'speed_mps'"));
}

}  // namespace
}  // namespace canyon::gnc
