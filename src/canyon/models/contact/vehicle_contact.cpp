#include "canyon/models/contact/vehicle_contact.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>


namespace canyon::models::contact {

namespace {

/// Contact points kept per shape pair (FCL's GJK/EPA reports one).
constexpr int kMaxPairPoints = 4;
/// Contacts kept per vehicle pair.
constexpr std::size_t kMaxVehiclePairContacts = 32;

std::shared_ptr<fcl::CollisionGeometryd> fcl_geometry(const CollisionShape& s) {
  switch (s.kind) {
    case ShapeKind::kBox:
      return std::make_shared<fcl::Boxd>(2.0 * s.half_extent_m.x(), 2.0 * s.half_extent_m.y(), 2.0 * s.half_extent_m.z());
    case ShapeKind::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.radius_m, s.length_m);
    case ShapeKind::kSphere:
      return std::make_shared<fcl::Sphered>(s.radius_m);
    case ShapeKind::kConvex:
      return std::make_shared<fcl::Sphered>(s.bounding_radius_m());
  }
  return nullptr;
}

struct Contact {
  Vec3 point_W, normal_W;  ///< normal from a to b
  double depth_m;
  PairProperties pair;
};

struct Row {
  Vec3 ra, rb, n, t1, t2;
  Vec3 ia_n, ib_n, ia_t1, ib_t1, ia_t2, ib_t2;  ///< I^-1 (r x d) per body
  double k_n, k_t1, k_t2, inv_k_n, inv_k_t1, inv_k_t2;
  double target, lambda_n, lambda_t1, lambda_t2;
};

}  // namespace

VehicleContactResult resolve_vehicle_contact(VehicleContactBody& a, VehicleContactBody& b,
                                             const VehicleContactParams& params) {
  VehicleContactResult result;
  const Mat3 Ra = a.body.q_WB.toRotationMatrix(), Rb = b.body.q_WB.toRotationMatrix();
  std::array<Contact, kMaxVehiclePairContacts> contacts;
  std::size_t n = 0;
  // Narrow phase over shape pairs whose bounding spheres overlap.
  for (const CollisionShape& sa : a.shapes->shapes) {
    const Vec3 ca = a.origin_W + Ra * sa.position_B_m;
    const double ra_m = sa.bounding_radius_m();
    for (const CollisionShape& sb : b.shapes->shapes) {
      const Vec3 cb = b.origin_W + Rb * sb.position_B_m;
      if ((cb - ca).norm() > ra_m + sb.bounding_radius_m()) continue;
      fcl::Transform3d ta = fcl::Transform3d::Identity(), tb = fcl::Transform3d::Identity();
      ta.linear() = Ra * sa.R_BS;
      ta.translation() = ca;
      tb.linear() = Rb * sb.R_BS;
      tb.translation() = cb;
      fcl::CollisionObjectd oa(fcl_geometry(sa), ta), ob(fcl_geometry(sb), tb);
      fcl::CollisionRequestd request(kMaxPairPoints, true);
      fcl::CollisionResultd found;
      fcl::collide(&oa, &ob, request, found);
      const PairProperties pair = combine(a.shapes->materials[static_cast<std::size_t>(sa.material)],
                                          b.shapes->materials[static_cast<std::size_t>(sb.material)]);
      for (std::size_t k = 0; k < found.numContacts() && n < contacts.size(); ++k) {
        const fcl::Contactd& c = found.getContact(k);
        if (!(c.penetration_depth >= 0.0) || c.normal.squaredNorm() < 0.5) continue;
        contacts[n++] = {c.pos, c.normal.normalized(), c.penetration_depth, pair};
      }
    }
  }
  result.contacts = static_cast<int>(n);
  if (n == 0) return result;

  // Two-body projected Gauss-Seidel (the ContactSolver's sweeps with both bodies free).
  const double inv_ma = 1.0 / a.body.mass_kg, inv_mb = 1.0 / b.body.mass_kg;
  const Mat3 Ia = Ra * a.body.inertia_inv_B * Ra.transpose(), Ib = Rb * b.body.inertia_inv_B * Rb.transpose();
  Vec3 va = a.body.v_W, vb = b.body.v_W, wa = Ra * a.body.w_B, wb = Rb * b.body.w_B;
  std::array<Row, kMaxVehiclePairContacts> rows;
  auto relative = [&](const Row& row) -> Vec3 { return (vb + wb.cross(row.rb)) - (va + wa.cross(row.ra)); };
  for (std::size_t i = 0; i < n; ++i) {
    const Contact& c = contacts[i];
    Row& row = rows[i];
    row.ra = c.point_W - a.body.p_W;
    row.rb = c.point_W - b.body.p_W;
    row.n = c.normal_W;
    const Vec3 helper = std::abs(row.n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    row.t1 = row.n.cross(helper).normalized();
    row.t2 = row.n.cross(row.t1);
    auto prepare = [&](const Vec3& d, Vec3& ia, Vec3& ib, double& k, double& inv_k) {
      const Vec3 rad = row.ra.cross(d), rbd = row.rb.cross(d);
      ia = Ia * rad;
      ib = Ib * rbd;
      inv_k = inv_ma + inv_mb + rad.dot(ia) + rbd.dot(ib);
      k = 1.0 / inv_k;
    };
    prepare(row.n, row.ia_n, row.ib_n, row.k_n, row.inv_k_n);
    prepare(row.t1, row.ia_t1, row.ib_t1, row.k_t1, row.inv_k_t1);
    prepare(row.t2, row.ia_t2, row.ib_t2, row.k_t2, row.inv_k_t2);
    const double vn = row.n.dot(relative(row));  // < 0: closing (seed Eq. 22, both bodies moving)
    result.approach_speed_mps = std::max(result.approach_speed_mps, -vn);
    row.target = vn < -params.bounce_speed_mps ? -c.pair.restitution * vn : 0.0;  // Eq. 23
    row.lambda_n = row.lambda_t1 = row.lambda_t2 = 0.0;
  }
  // An impulse j along d on b (and -j on a).
  auto apply = [&](const Vec3& d, const Vec3& ia, const Vec3& ib, double j) {
    vb += (inv_mb * j) * d;
    va -= (inv_ma * j) * d;
    wb += j * ib;
    wa -= j * ia;
  };
  for (int it = 0; it < params.velocity_iterations; ++it) {
    double largest_mps = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      Row& row = rows[i];
      const PairProperties& pair = contacts[i].pair;
      Vec3 u = relative(row);
      const double old1 = row.lambda_t1, old2 = row.lambda_t2;
      double new1 = old1 - row.t1.dot(u) * row.k_t1, new2 = old2 - row.t2.dot(u) * row.k_t2;
      const double magnitude = std::hypot(new1, new2);
      if (magnitude > pair.static_friction * row.lambda_n && magnitude > 0.0) {
        const double scale = pair.kinetic_friction * row.lambda_n / magnitude;
        new1 *= scale;
        new2 *= scale;
      }
      row.lambda_t1 = new1;
      row.lambda_t2 = new2;
      apply(row.t1, row.ia_t1, row.ib_t1, new1 - old1);
      apply(row.t2, row.ia_t2, row.ib_t2, new2 - old2);
      u = relative(row);
      const double old_n = row.lambda_n;
      row.lambda_n = std::max(0.0, old_n + (row.target - row.n.dot(u)) * row.k_n);
      apply(row.n, row.ia_n, row.ib_n, row.lambda_n - old_n);
      largest_mps = std::max({largest_mps, std::abs(row.lambda_n - old_n) * row.inv_k_n,
                              std::abs(new1 - old1) * row.inv_k_t1, std::abs(new2 - old2) * row.inv_k_t2});
    }
    if (largest_mps < params.velocity_tolerance_mps) break;
  }
  double depth = 0.0;
  Vec3 separation_dir = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Row& row = rows[i];
    result.impulse_on_b_W_Ns += row.lambda_n * row.n + row.lambda_t1 * row.t1 + row.lambda_t2 * row.t2;
    if (contacts[i].depth_m > depth) {
      depth = contacts[i].depth_m;
      separation_dir = row.n;
    }
  }
  a.body.v_W = va;
  b.body.v_W = vb;
  a.body.w_B = Ra.transpose() * wa;
  b.body.w_B = Rb.transpose() * wb;
  // Penetration beyond the slop: both poses move apart, inversely to their masses (the
  // centre of mass stays where it is; no velocity, so no energy, is added).
  const double excess = depth - params.penetration_slop_m;
  if (excess > 0.0) {
    const double share_a = inv_ma / (inv_ma + inv_mb);
    a.body.p_W -= (excess * share_a) * separation_dir;
    b.body.p_W += (excess * (1.0 - share_a)) * separation_dir;
    a.origin_W -= (excess * share_a) * separation_dir;
    b.origin_W += (excess * (1.0 - share_a)) * separation_dir;
  }
  return result;
}

}  // namespace canyon::models::contact
