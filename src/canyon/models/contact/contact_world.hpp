#pragma once
/// Broad phase over the world geometry, and collision detection of one body's shapes
/// against it (docs/models/contact.md, "Broad phase").
///
/// ContactWorld is built once from a world::World (or from nothing: the analytic ground
/// z = 0) and is immutable, so every vehicle of a simulation shares it: a uniform grid in
/// the east-north plane whose cells list the static triangles (and so the buildings, the
/// ground and the obstacles) whose bounding boxes overlap them. A query visits only the
/// cells under a shape's bounding sphere; actors (few, moving) are tested against the
/// bounding box of their current mesh.
///
/// ContactDetector holds one body's prepared shapes; its working memory (placed vertices,
/// pair contacts) is per thread and of fixed size, so detect() does not allocate and a
/// vehicle carries no detection scratch. It reads only const members of the World (safe
/// from any worker).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "canyon/core/frames.hpp"
#include "canyon/models/contact/collision_model.hpp"
#include "canyon/models/contact/narrow_phase.hpp"
#include "canyon/models/world/world.hpp"

namespace canyon::models::contact {

/// Object id used for the analytic ground when there is no world.
inline constexpr world::ObjectId kAnalyticGround = std::numeric_limits<world::ObjectId>::max();

class ContactWorld {
 public:
  /// `world` may be null (flat ground z = 0). The world must outlive this object.
  explicit ContactWorld(const world::World* world, double cell_size_m = 10.0);

  const world::World* world() const { return world_; }

  /// Triangles of the static mesh whose bounding boxes overlap the box [lo, hi]: calls
  /// visit(triangle) once per candidate. A triangle listed in several cells of the query
  /// is visited only in the first of them (its lowest cell within the query range), so no
  /// per-query "seen" marks are needed.
  template <class Visit>
  void for_each_candidate(const Vec3& lo, const Vec3& hi, Visit&& visit) const;
  std::size_t triangle_count() const { return tri_lo_.size(); }

 private:
  /// Cell along one axis of coordinate x (clamped to the grid), as the build assigns it.
  int cell_index(double x, double origin, int cells) const {
    return std::clamp(static_cast<int>(std::floor((x - origin) / cell_)), 0, cells - 1);
  }

  const world::World* world_ = nullptr;
  double cell_ = 10.0;
  double x0_ = 0.0, y0_ = 0.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_start_;  ///< CSR offsets, nx*ny + 1
  std::vector<std::uint32_t> cell_items_;  ///< triangle indices
  std::vector<Vec3> tri_lo_, tri_hi_;      ///< per-triangle bounds
};

/// One contact of the body with the world, with what it touched.
struct BodyContact {
  ContactPoint geometry;
  int shape = 0;                       ///< index into CollisionModel::shapes
  world::ObjectId object = kAnalyticGround;
  SurfaceKind surface = SurfaceKind::kGround;
};

/// Maximum contacts kept per body per step (further ones are dropped and counted).
inline constexpr int kMaxBodyContacts = 128;

/// Upper bound of contacts of one body, from its shapes: every contact point of a shape
/// (box corners, cylinder rim points, hull points; one for a sphere) touching one surface
/// at once, plus one edge-edge contact per shape; at most kMaxBodyContacts. A body whose
/// shapes touch several surfaces at once (a corner) may have more: they are solved; a
/// plant keeps only this many for the next step's warm start and contacts().
int contact_capacity(const CollisionModel& model);

class ContactDetector {
 public:
  ContactDetector(const CollisionModel& model, const ContactWorld& world);

  /// Contacts of the body at position p_W (its reference point, the CG) and attitude R_WB
  /// (body FLU to world ENU). Writes up to out.size() contacts into `out`, sets `count`,
  /// and returns the number of contacts dropped for lack of room.
  int detect(const Vec3& p_W, const Mat3& R_WB, std::span<BodyContact> out, std::size_t& count) const;
  /// The same into a vector (cleared first; capacity kMaxBodyContacts, reserved here).
  int detect(const Vec3& p_W, const Mat3& R_WB, std::vector<BodyContact>& out) const;

  const std::vector<ShapeGeometry>& geometry() const { return geometry_; }
  const CollisionModel& model() const { return model_; }
  const ContactWorld& world() const { return world_; }
  /// Radius of a sphere about the body reference point enclosing every shape [m].
  double bounding_radius_m() const { return bounding_radius_m_; }

 private:
  const CollisionModel& model_;
  const ContactWorld& world_;
  std::vector<ShapeGeometry> geometry_;
  double bounding_radius_m_ = 0.0;
};

template <class Visit>
void ContactWorld::for_each_candidate(const Vec3& lo, const Vec3& hi, Visit&& visit) const {
  if (nx_ == 0) return;
  const int i0 = std::max(0, static_cast<int>(std::floor((lo.x() - x0_) / cell_)));
  const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((hi.x() - x0_) / cell_)));
  const int j0 = std::max(0, static_cast<int>(std::floor((lo.y() - y0_) / cell_)));
  const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((hi.y() - y0_) / cell_)));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const auto cell = static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i);
      for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
        const std::uint32_t t = cell_items_[k];
        const Vec3& tlo = tri_lo_[t];
        // Visited already in an earlier cell of this query (the build's cell range).
        if ((i > i0 && cell_index(tlo.x(), x0_, nx_) < i) || (j > j0 && cell_index(tlo.y(), y0_, ny_) < j)) continue;
        const Vec3& thi = tri_hi_[t];
        if (tlo.x() > hi.x() || thi.x() < lo.x() || tlo.y() > hi.y() || thi.y() < lo.y() || tlo.z() > hi.z() ||
            thi.z() < lo.z()) {
          continue;
        }
        visit(t);
      }
    }
  }
}

}  // namespace canyon::models::contact
