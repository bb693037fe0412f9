#include "canyon/models/earth/geo_position.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <string>

#include "canyon/core/error.hpp"
#include "canyon/core/units.hpp"

namespace canyon::models {

namespace {

/// Ground under (east, north); nullopt when the function knows none there.
std::optional<double> ground_at(const GroundHeight& ground, double east_m, double north_m) {
  if (!ground) return 0.0;
  const double z = ground(east_m, north_m);
  return std::isfinite(z) ? std::optional<double>(z) : std::nullopt;
}

// Moving the point by dh along its own ellipsoid normal moves its ENU z by dh cos(theta),
// theta the angle between that normal and the origin's up (1 - cos < 1e-6 within 100 km),
// so each step cuts the z error by that factor; the ground seen from the new east/north
// changes only by the slope times a horizontal shift of dh sin(theta).
constexpr int kAglIterations = 8;
constexpr double kAglToleranceM = 1e-9;

}  // namespace

DecodedPosition enu_from_geodetic_position(const Geodetic& point, bool above_ground,
                                           const LocalTangentFrame& frame,
                                           const GroundHeight& ground) {
  DecodedPosition out;
  if (!above_ground) {
    out.reference = HeightReference::kMsl;
    out.p_enu_m = frame.enu_from_geodetic(point);
    const std::optional<double> z_ground = ground_at(ground, out.p_enu_m.x(), out.p_enu_m.y());
    out.height_agl_m = z_ground ? out.p_enu_m.z() - *z_ground : std::nan("");
    return out;
  }
  out.reference = HeightReference::kAgl;
  Geodetic g = point;
  g.alt_m = frame.origin().alt_m;  // first guess: at the origin's height
  for (int i = 0; i < kAglIterations; ++i) {
    out.p_enu_m = frame.enu_from_geodetic(g);
    const std::optional<double> z_ground = ground_at(ground, out.p_enu_m.x(), out.p_enu_m.y());
    if (!z_ground) {
      throw InputError(fmt::format("no ground height known at east {:.1f} m, north {:.1f} m",
                                   out.p_enu_m.x(), out.p_enu_m.y()));
    }
    const double error_m = *z_ground + point.alt_m - out.p_enu_m.z();
    out.height_agl_m = out.p_enu_m.z() - *z_ground;
    if (std::abs(error_m) < kAglToleranceM) break;
    g.alt_m += error_m;
  }
  return out;
}

DecodedPosition decode_position(const config::Node& node, const Geodetic& origin,
                                const GroundHeight& ground) {
  if (node.is_sequence()) {
    DecodedPosition out;
    out.p_enu_m = config::decode<Vec3>(node);
    const std::optional<double> z_ground = ground_at(ground, out.p_enu_m.x(), out.p_enu_m.y());
    out.height_agl_m = z_ground ? out.p_enu_m.z() - *z_ground : std::nan("");
    return out;
  }
  if (!node.is_map()) {
    throw InputError(
        node.location(),
        "expected a position: [east, north, up] in metres, or {latitude_deg, longitude_deg, "
        "altitude_msl_m or altitude_agl_m}");
  }
  config::MapReader r(node);
  Geodetic point;
  point.lat_rad =
      units::deg_to_rad(r.required<double>("latitude_deg", {.min = -90.0, .max = 90.0}));
  point.lon_rad =
      units::deg_to_rad(r.required<double>("longitude_deg", {.min = -180.0, .max = 180.0}));
  const bool msl = r.has("altitude_msl_m");
  const bool agl = r.has("altitude_agl_m");
  if (msl == agl) {
    throw InputError(node.location(),
                     msl ? "give altitude_msl_m or altitude_agl_m, not both"
                         : "missing the altitude: give altitude_msl_m (above the WGS-84 "
                           "ellipsoid) or altitude_agl_m (above the ground)");
  }
  const config::Range altitude{.min = -1000.0, .max = 80000.0};
  point.alt_m = r.required<double>(msl ? "altitude_msl_m" : "altitude_agl_m", altitude);
  r.finish();

  const LocalTangentFrame frame(origin);
  const double distance_m = frame.enu_from_geodetic(point).head<2>().norm();
  if (!(distance_m <= kMaxDistanceFromOriginM)) {
    throw InputError(
        node.location(),
        fmt::format(
            "the position is {:.0f} km from the scenario origin (lat {:.6f}, lon {:.6f} deg; "
            "more than {:.0f} km: latitude and longitude swapped?)",
            distance_m / 1000.0, units::rad_to_deg(origin.lat_rad),
            units::rad_to_deg(origin.lon_rad), kMaxDistanceFromOriginM / 1000.0));
  }
  try {
    return enu_from_geodetic_position(point, agl, frame, ground);
  } catch (const InputError& e) {
    throw InputError(node.location(), e.what());
  }
}

}  // namespace canyon::models
