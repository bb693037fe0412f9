#include "canyon/models/earth/geo_position.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "../../support/input_error.hpp"
#include "canyon/core/units.hpp"

namespace canyon::models {
namespace {

using canyon::test::input_error_message;
using ::testing::HasSubstr;
using units::deg_to_rad;

// The default city's origin (central Helsinki), 20 m above the ellipsoid.
constexpr double kLat0Deg = 60.1699, kLon0Deg = 24.9384, kAlt0M = 20.0;
const Geodetic kOrigin{deg_to_rad(kLat0Deg), deg_to_rad(kLon0Deg), kAlt0M};

/// The node under `p:` in `yaml` (a document `p: ...`), kept alive in a static.
const config::Node& position_node(const std::string& value) {
  static config::Node root = config::Node::null({});
  root = config::parse_string("p: " + value + "\n", "pos.yaml");
  return *root.find("p");
}

DecodedPosition decode(const std::string& value, const GroundHeight& ground = {}) {
  return decode_position(position_node(value), kOrigin, ground);
}

TEST(GeoPosition, EnuSequenceIsReturnedUnchanged) {
  const DecodedPosition p = decode("[12.5, -40.0, 15.0]", [](double, double) { return 3.0; });
  EXPECT_EQ(p.p_enu_m, Vec3(12.5, -40.0, 15.0));
  EXPECT_DOUBLE_EQ(p.height_agl_m, 12.0);
  EXPECT_EQ(p.reference, HeightReference::kEnu);
}

// Oracle: GeographicLib's LocalCartesian (its own ENU implementation) at the same origin.
TEST(GeoPosition, MslMatchesGeographicLibLocalCartesian) {
  const GeographicLib::LocalCartesian oracle(kLat0Deg, kLon0Deg, kAlt0M);
  const double points[][3] = {{60.1702, 24.9410, 45.0},
                              {60.1650, 24.9300, 0.0},
                              {60.2000, 25.0000, 300.0},
                              {60.1699, 24.9384, 20.0}};
  for (const auto& q : points) {
    const DecodedPosition p = decode(fmt::format(
        "{{latitude_deg: {}, longitude_deg: {}, altitude_msl_m: {}}}", q[0], q[1], q[2]));
    double x = 0, y = 0, z = 0;
    oracle.Forward(q[0], q[1], q[2], x, y, z);
    EXPECT_NEAR(p.p_enu_m.x(), x, 1e-6) << q[0] << ", " << q[1];
    EXPECT_NEAR(p.p_enu_m.y(), y, 1e-6);
    EXPECT_NEAR(p.p_enu_m.z(), z, 1e-6);
    EXPECT_NEAR(p.height_agl_m, z, 1e-6);  // flat ground at z = 0
    EXPECT_EQ(p.reference, HeightReference::kMsl);
  }
}

// Second oracle, by hand: a small offset (dlat, dlon) moves the point M dlat north and
// N cos(lat) dlon east (M, N the WGS-84 meridian and prime-vertical radii of curvature);
// the neglected second-order terms are ~2 mm at 150 m. Negative control: the same offsets
// on a sphere of R = 6371 km miss by ~0.4 m, so the 1 cm tolerance tells them apart.
TEST(GeoPosition, SmallOffsetMatchesHandComputedRadiiOfCurvature) {
  const double dlat_deg = 0.001, dlon_deg = 0.002, dh_m = 5.0;
  const DecodedPosition p =
      decode(fmt::format("{{latitude_deg: {}, longitude_deg: {}, altitude_msl_m: {}}}",
                         kLat0Deg + dlat_deg, kLon0Deg + dlon_deg, kAlt0M + dh_m));
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
  const double s = std::sin(kOrigin.lat_rad);
  const double w = std::sqrt(1.0 - e2 * s * s);
  const double N = a / w, M = a * (1.0 - e2) / (w * w * w);
  const double north = (M + kAlt0M) * deg_to_rad(dlat_deg);
  const double east = (N + kAlt0M) * std::cos(kOrigin.lat_rad) * deg_to_rad(dlon_deg);
  EXPECT_NEAR(p.p_enu_m.x(), east, 0.01);
  EXPECT_NEAR(p.p_enu_m.y(), north, 0.01);
  EXPECT_NEAR(p.p_enu_m.z(), dh_m, 0.01);

  const double r_sphere = 6371000.0;
  const double east_sphere = r_sphere * std::cos(kOrigin.lat_rad) * deg_to_rad(dlon_deg);
  const double north_sphere = r_sphere * deg_to_rad(dlat_deg);
  EXPECT_GT(std::hypot(p.p_enu_m.x() - east_sphere, p.p_enu_m.y() - north_sphere), 0.1);
}

TEST(GeoPosition, AglIsAboveTheGroundUnderThePoint) {
  const GroundHeight slope = [](double east_m, double north_m) {
    return 10.0 + 0.1 * east_m - 0.05 * north_m;
  };
  const DecodedPosition p =
      decode("{latitude_deg: 60.1710, longitude_deg: 24.9420, altitude_agl_m: 20.0}", slope);
  EXPECT_EQ(p.reference, HeightReference::kAgl);
  EXPECT_NEAR(p.p_enu_m.z(), slope(p.p_enu_m.x(), p.p_enu_m.y()) + 20.0, 1e-6);
  EXPECT_NEAR(p.height_agl_m, 20.0, 1e-6);
  // The point is on the normal through the given latitude and longitude (oracle: reverse).
  const GeographicLib::LocalCartesian oracle(kLat0Deg, kLon0Deg, kAlt0M);
  double lat = 0, lon = 0, h = 0;
  oracle.Reverse(p.p_enu_m.x(), p.p_enu_m.y(), p.p_enu_m.z(), lat, lon, h);
  EXPECT_NEAR(lat, 60.1710, 1e-10);
  EXPECT_NEAR(lon, 24.9420, 1e-10);
  EXPECT_GT(p.p_enu_m.x(), 100.0);  // about 200 m east, 120 m north: ground ~24 m
  // Without a ground function the ground is flat at z = 0.
  const DecodedPosition flat =
      decode("{latitude_deg: 60.1710, longitude_deg: 24.9420, altitude_agl_m: 20.0}");
  EXPECT_NEAR(flat.p_enu_m.z(), 20.0, 1e-6);
  EXPECT_NEAR(flat.p_enu_m.x(), p.p_enu_m.x(), 0.01);
}

TEST(GeoPosition, ErrorsNameFileLineAndKey) {
  const auto error = [](const std::string& value, const GroundHeight& ground = {}) {
    return input_error_message([&] { (void)decode(value, ground); });
  };
  EXPECT_THAT(
      error("{latitude_deg: 60.17, longitude_deg: 24.94, altitude_msl_m: 30, altitude_agl_m: 10}"),
      HasSubstr("pos.yaml:1:1: p: give altitude_msl_m or altitude_agl_m, not both"));
  EXPECT_THAT(error("{latitude_deg: 60.17, longitude_deg: 24.94}"),
              HasSubstr("pos.yaml:1:1: p: missing the altitude: give altitude_msl_m"));
  EXPECT_THAT(error("{latitude_deg: 91, longitude_deg: 24.94, altitude_msl_m: 30}"),
              HasSubstr("pos.yaml:1:19: p.latitude_deg: 91 is out of range"));
  EXPECT_THAT(error("{latitude_deg: 60.17, longitude_deg: 240, altitude_msl_m: 30}"),
              HasSubstr("p.longitude_deg: 240 is out of range"));
  EXPECT_THAT(error("{latitude_deg: 60.17, longitude_deg: 24.94, altitude_agl_m: 30, alt_m: 1}"),
              HasSubstr("p.alt_m: unknown key 'alt_m'"));
  EXPECT_THAT(error("{longitude_deg: 24.94, altitude_msl_m: 30}"),
              HasSubstr("missing required key 'latitude_deg'"));
  EXPECT_THAT(error("[1, 2]"), HasSubstr("pos.yaml:1:1: p: expected a sequence of 3 items, got 2"));
  EXPECT_THAT(error("here"), HasSubstr("pos.yaml:1:4: p: expected a position: [east, north, up]"));
  EXPECT_THAT(error("{latitude_deg: 24.94, longitude_deg: 60.17, altitude_msl_m: 30}"),
              HasSubstr("p: the position is 4"));  // swapped: ~4000 km away
  EXPECT_THAT(error("{latitude_deg: 60.17, longitude_deg: 24.94, altitude_agl_m: 30}",
                    [](double, double) { return std::numeric_limits<double>::quiet_NaN(); }),
              HasSubstr("pos.yaml:1:1: p: no ground height known at east"));
}

}  // namespace
}  // namespace canyon::models
