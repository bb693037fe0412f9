#include "canyon/models/contact/contact_world.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#include <fmt/format.h>

#include "canyon/core/error.hpp"

namespace canyon::models::contact {

namespace {
/// Grid cells are capped so that a huge world with a tiny cell cannot exhaust memory.
constexpr double kMaxCells = 4.0e6;
}  // namespace

ContactWorld::ContactWorld(const world::World* world, double cell_size_m) : world_(world), cell_(cell_size_m) {
  if (world_ == nullptr) return;
  const world::TriangleMesh& mesh = world_->static_mesh();
  const std::size_t n = mesh.triangles.size();
  if (n == 0) return;
  tri_lo_.resize(n);
  tri_hi_.resize(n);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t t = 0; t < n; ++t) {
    const auto& tri = mesh.triangles[t];
    Vec3 a = mesh.vertices_m[tri[0]], b = a;
    for (int k = 1; k < 3; ++k) {
      a = a.cwiseMin(mesh.vertices_m[tri[static_cast<std::size_t>(k)]]);
      b = b.cwiseMax(mesh.vertices_m[tri[static_cast<std::size_t>(k)]]);
    }
    tri_lo_[t] = a;
    tri_hi_[t] = b;
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(b);
  }
  const double area = (hi.x() - lo.x() + cell_) * (hi.y() - lo.y() + cell_);
  if (area / (cell_ * cell_) > kMaxCells) cell_ = std::sqrt(area / kMaxCells);
  x0_ = lo.x();
  y0_ = lo.y();
  nx_ = static_cast<int>(std::floor((hi.x() - x0_) / cell_)) + 1;
  ny_ = static_cast<int>(std::floor((hi.y() - y0_) / cell_)) + 1;
  const auto cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  // Two passes (count, then fill) build the compressed rows.
  std::vector<std::uint32_t> counts(cells + 1, 0);
  auto cell_range = [this](const Vec3& a, const Vec3& b, int& i0, int& i1, int& j0, int& j1) {
    i0 = cell_index(a.x(), x0_, nx_);
    i1 = cell_index(b.x(), x0_, nx_);
    j0 = cell_index(a.y(), y0_, ny_);
    j1 = cell_index(b.y(), y0_, ny_);
  };
  for (std::size_t t = 0; t < n; ++t) {
    int i0, i1, j0, j1;
    cell_range(tri_lo_[t], tri_hi_[t], i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) ++counts[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i)];
    }
  }
  cell_start_.assign(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] = cell_start_[c] + counts[c];
  cell_items_.resize(cell_start_[cells]);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t t = 0; t < n; ++t) {
    int i0, i1, j0, j1;
    cell_range(tri_lo_[t], tri_hi_[t], i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        cell_items_[fill[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i)]++] =
            static_cast<std::uint32_t>(t);
      }
    }
  }
}

namespace {
/// Vertices of a shape placed in W: a convex hull has at most 64, a cylinder 2 kRimPoints.
constexpr std::size_t kMaxShapeVertices = 64;
static_assert(2 * kRimPoints <= static_cast<int>(kMaxShapeVertices));
/// Per-thread working memory of detect(): fixed size and trivially destructible, so it
/// lives in the thread's static TLS block, never on the heap, and no body carries it.
struct DetectScratch {
  std::array<Vec3, kMaxShapeVertices> placed;
  std::array<ContactPoint, kMaxPairContacts> pair;
};
static_assert(std::is_trivially_destructible_v<DetectScratch>);
thread_local DetectScratch t_scratch;

/// Appends `points` of one shape-surface pair to out[0, count), skipping duplicates.
void add(const ContactPoint* points, int n, int shape, world::ObjectId object, SurfaceKind surface,
         std::span<BodyContact> out, std::size_t& count, int& dropped) {
  for (int k = 0; k < n; ++k) {
    const ContactPoint& c = points[k];
    // Coplanar neighbouring triangles both report a vertex on their shared edge: keep one.
    const bool duplicate = std::any_of(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(count), [&](const BodyContact& o) {
      return o.shape == shape && (o.geometry.point_W - c.point_W).squaredNorm() < 1e-12 &&
             o.geometry.normal_W.dot(c.normal_W) > 1.0 - 1e-6;
    });
    if (duplicate) continue;
    if (count >= out.size()) {
      ++dropped;
      continue;
    }
    out[count++] = {c, shape, object, surface};
  }
}
}  // namespace

int contact_capacity(const CollisionModel& model) {
  int total = 0;
  for (const CollisionShape& s : model.shapes) {
    total += std::max<int>(1, static_cast<int>(s.contact_points_S_m().size())) + 1;
  }
  return std::min(total, kMaxBodyContacts);
}

ContactDetector::ContactDetector(const CollisionModel& model, const ContactWorld& world)
    : model_(model), world_(world) {
  for (const CollisionShape& s : model_.shapes) {
    geometry_.push_back(ShapeGeometry::make(s));
    if (geometry_.back().vertices_S.size() > kMaxShapeVertices) {
      throw InternalError(fmt::format("shape '{}': {} vertices exceed the {} of the detector", s.name,
                                      geometry_.back().vertices_S.size(), kMaxShapeVertices));
    }
    bounding_radius_m_ = std::max(bounding_radius_m_, s.position_B_m.norm() + geometry_.back().bounding_radius_m);
  }
}

int ContactDetector::detect(const Vec3& p_W, const Mat3& R_WB, std::vector<BodyContact>& out) const {
  out.resize(kMaxBodyContacts);
  std::size_t count = 0;
  const int dropped = detect(p_W, R_WB, out, count);
  out.resize(count);
  return dropped;
}

int ContactDetector::detect(const Vec3& p_W, const Mat3& R_WB, std::span<BodyContact> out, std::size_t& count) const {
  count = 0;
  int dropped = 0;
  const world::World* world = world_.world();
  if (world == nullptr && p_W.z() > bounding_radius_m_) return 0;  // high above the analytic ground
  DetectScratch& scratch = t_scratch;

  for (std::size_t i = 0; i < model_.shapes.size(); ++i) {
    const CollisionShape& shape = model_.shapes[i];
    const ShapeGeometry& g = geometry_[i];
    PlacedShape placed;
    placed.geometry = &g;
    placed.R_WS = R_WB * shape.R_BS;
    placed.center_W = p_W + R_WB * shape.position_B_m;
    for (std::size_t k = 0; k < g.vertices_S.size(); ++k) {
      scratch.placed[k] = placed.center_W + placed.R_WS * g.vertices_S[k];
    }
    placed.vertices_W = std::span<const Vec3>(scratch.placed.data(), g.vertices_S.size());
    const int shape_index = static_cast<int>(i);
    const std::span<ContactPoint> pair(scratch.pair);

    if (world == nullptr) {
      add(pair.data(), shape_ground_contacts(placed, pair), shape_index, kAnalyticGround, SurfaceKind::kGround, out,
          count, dropped);
      continue;
    }
    const Vec3 r = Vec3::Constant(g.bounding_radius_m);
    const Vec3 lo = placed.center_W - r, hi = placed.center_W + r;
    const world::TriangleMesh& mesh = world->static_mesh();
    const std::vector<world::ObjectId>& owner = world->triangle_objects();
    world_.for_each_candidate(lo, hi, [&](std::uint32_t t) {
      const auto& tri = mesh.triangles[t];
      const int n = shape_triangle_contacts(placed, mesh.vertices_m[tri[0]], mesh.vertices_m[tri[1]],
                                            mesh.vertices_m[tri[2]], pair);
      if (n > 0) {
        const world::ObjectId object = owner[t];
        add(pair.data(), n, shape_index, object, static_cast<SurfaceKind>(static_cast<int>(world->object(object).kind)),
            out, count, dropped);
      }
    });
    for (std::size_t a = 0; a < world->actor_count(); ++a) {
      const auto actor = static_cast<world::ActorId>(a);
      const world::TriangleMesh& am = world->actor_mesh(actor);
      for (const auto& tri : am.triangles) {
        const Vec3& va = am.vertices_m[tri[0]];
        const Vec3& vb = am.vertices_m[tri[1]];
        const Vec3& vc = am.vertices_m[tri[2]];
        const Vec3 tlo = va.cwiseMin(vb).cwiseMin(vc), thi = va.cwiseMax(vb).cwiseMax(vc);
        if ((tlo.array() > hi.array()).any() || (thi.array() < lo.array()).any()) continue;
        const int n = shape_triangle_contacts(placed, va, vb, vc, pair);
        if (n > 0) add(pair.data(), n, shape_index, world->actor_object(actor), SurfaceKind::kActor, out, count, dropped);
      }
    }
  }
  return dropped;
}

}  // namespace canyon::models::contact
