#pragma once
/// Positions in configuration files, given either in the scenario's local ENU frame or as
/// latitude, longitude and altitude, decoded into ENU metres (docs/fms.md, "Geodetic
/// waypoints"; docs/scenarios.md, "Positions").
///
///   [120.0, -40.0, 15.0]                                                  # ENU [m], as is
///   {latitude_deg: 60.1702, longitude_deg: 24.9410, altitude_agl_m: 20.0}  # above the ground
///   {latitude_deg: 60.1702, longitude_deg: 24.9410, altitude_msl_m: 40.0}  # above the ellipsoid
///
/// Inputs: the config node, the scenario origin (the ENU frame's geodetic origin), the
/// ground height under a point. Output: the ENU position and its height above the ground.
/// State: none. Parameters: none (kMaxDistanceFromOriginM is a sanity bound).
///
/// The ENU frame is the exact WGS-84 tangent plane at the origin (LocalTangentFrame), the
/// frame the city importers use, so a geodetic position lands where the map puts it.
/// `altitude_msl_m` is height above the WGS-84 ellipsoid, like the origin's own altitude
/// and the rest of Canyon (no geoid is modelled; docs/models/earth.md). Lives in the models
/// layer so that gnc (the FMS) can use it.

#include <functional>

#include "canyon/config/config_tree.hpp"
#include "canyon/core/frames.hpp"
#include "canyon/models/earth/wgs84.hpp"

namespace canyon::models {

/// Ground height [m, ENU z] under (east_m, north_m) of the scenario's ENU frame. An empty
/// function means flat ground at z = 0, the origin's height. A non-finite result means "no
/// ground known there" and makes a position given above the ground an error.
using GroundHeight = std::function<double(double east_m, double north_m)>;

/// How a decoded position's height was written.
enum class HeightReference {
  kEnu,  ///< `[east, north, up]`: up is ENU z
  kMsl,  ///< `altitude_msl_m`: above the WGS-84 ellipsoid
  kAgl,  ///< `altitude_agl_m`: above the ground under the point
};

struct DecodedPosition {
  Vec3 p_enu_m = Vec3::Zero();  ///< in the origin's ENU frame [m]
  double height_agl_m = 0.0;    ///< p_enu_m.z() minus the ground under it [m]
  HeightReference reference = HeightReference::kEnu;
};

/// A geodetic position farther than this from the origin [m] is an error: a multicopter
/// scenario spans kilometres, and swapped latitude and longitude land thousands of km off.
inline constexpr double kMaxDistanceFromOriginM = 100e3;

/// Decodes `node`: a 3-item sequence `[east, north, up]` [m] (returned unchanged), or a map
/// with `latitude_deg` [-90, 90], `longitude_deg` [-180, 180] and exactly one of
/// `altitude_msl_m` [-1000, 80000] or `altitude_agl_m` [-1000, 80000]. For AGL the point is
/// placed on the ellipsoid normal at (latitude, longitude) so that its ENU z is the ground
/// under it plus the altitude (solved by fixed-point iteration; the ground is evaluated
/// where the point ends up). Throws InputError naming file, line and key for a wrong kind,
/// a missing, doubled or unknown key, a value out of range, a point beyond
/// kMaxDistanceFromOriginM, or no ground height under an AGL point.
[[nodiscard]] DecodedPosition decode_position(const config::Node& node, const Geodetic& origin,
                                              const GroundHeight& ground = {});

/// The same conversion without a config node: ENU position of a geodetic point whose
/// `alt_m` is either above the ellipsoid (`above_ground` false) or above the ground under it.
[[nodiscard]] DecodedPosition enu_from_geodetic_position(const Geodetic& point, bool above_ground,
                                                         const LocalTangentFrame& frame,
                                                         const GroundHeight& ground = {});

}  // namespace canyon::models
