#include "canyon/models/contact/contact_solver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#include <fmt/format.h>

#include "canyon/core/error.hpp"

namespace canyon::models::contact {

namespace {

/// One contact prepared for the sweeps: directions, lever-arm terms, accumulated impulses.
struct Row {
  Vec3 r, n, t1, t2;
  Vec3 in, it1, it2;             ///< I_W^-1 (r x direction)
  double k_n, k_t1, k_t2;        ///< effective mass along n, t1, t2 [kg]
  double inv_k_n, inv_k_t1, inv_k_t2;
  double target;
  double lambda_n, lambda_t1, lambda_t2, lambda_p;
  double bias;      ///< pseudo-velocity target
  double approach;  ///< -v_n before the solve
  bool sliding;
};
// Per-thread rows, so that a plant holds no solver scratch (docs/models/contact.md,
// "Memory"). Trivially destructible: a thread's copy lives in its static TLS block, never
// on the heap.
static_assert(std::is_trivially_destructible_v<Row>);
thread_local std::array<Row, kMaxSolverContacts> t_rows;

}  // namespace

ContactSolver::ContactSolver(ContactSolverParams params) : params_(params) {}

SolveStats ContactSolver::solve(ContactBody& body, std::span<const SolverContact> contacts, double h,
                                std::span<ContactImpulse> impulses) const {
  SolveStats stats;
  if (contacts.empty()) {
    stats.converged = true;
    return stats;
  }
  if (contacts.size() > kMaxSolverContacts) {
    throw InternalError(fmt::format("contact solver: {} contacts exceed the {} a solve takes", contacts.size(),
                                    kMaxSolverContacts));
  }
  std::span<Row> rows(t_rows.data(), contacts.size());
  const Mat3 R = body.q_WB.toRotationMatrix();
  const Mat3 I_inv_W = R * body.inertia_inv_B * R.transpose();
  const double inv_m = 1.0 / body.mass_kg;
  const Vec3 v_before = body.v_W;
  const Vec3 w_before = R * body.w_B;  // world axes
  Vec3 v = v_before;
  Vec3 w = w_before;

  auto inv_k = [&](const Vec3& r_x_d) { return inv_m + r_x_d.dot(I_inv_W * r_x_d); };

  bool any_bias = false;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const SolverContact& c = contacts[i];
    Row& row = rows[i];
    row.r = c.point_W - body.p_W;
    row.n = c.normal_W;
    // Tangent basis: any unit vector orthogonal to n, then n x t1.
    const Vec3 helper = std::abs(row.n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    row.t1 = row.n.cross(helper).normalized();
    row.t2 = row.n.cross(row.t1);
    const Vec3 rn = row.r.cross(row.n), rt1 = row.r.cross(row.t1), rt2 = row.r.cross(row.t2);
    row.in = I_inv_W * rn;
    row.it1 = I_inv_W * rt1;
    row.it2 = I_inv_W * rt2;
    row.inv_k_n = inv_k(rn);
    row.inv_k_t1 = inv_k(rt1);
    row.inv_k_t2 = inv_k(rt2);
    row.k_n = 1.0 / row.inv_k_n;
    row.k_t1 = 1.0 / row.inv_k_t1;
    row.k_t2 = 1.0 / row.inv_k_t2;
    const double vn = row.n.dot(v_before + w_before.cross(row.r));  // seed Eq. 22 (body B static)
    row.approach = -vn;
    row.target = vn < -params_.bounce_speed_mps ? -c.pair.restitution * vn : 0.0;  // Eq. 23
    row.bias = params_.position_correction * std::max(0.0, c.depth_m - params_.penetration_slop_m) / h;
    any_bias = any_bias || row.bias > 0.0;
    row.lambda_p = 0.0;
    row.sliding = false;
    // Warm start: begin from the previous step's impulses (a start, not a result: the
    // sweeps below project and correct them).
    row.lambda_n = std::max(0.0, c.warm_normal_Ns);
    row.lambda_t1 = row.t1.dot(c.warm_friction_W_Ns);
    row.lambda_t2 = row.t2.dot(c.warm_friction_W_Ns);
    if (row.lambda_n == 0.0) row.lambda_t1 = row.lambda_t2 = 0.0;
    v += inv_m * (row.lambda_n * row.n + row.lambda_t1 * row.t1 + row.lambda_t2 * row.t2);
    w += row.lambda_n * row.in + row.lambda_t1 * row.it1 + row.lambda_t2 * row.it2;
  }

  // Sweeps stop once no impulse changes the velocity at its contact by more than the
  // tolerance (ContactSolverParams::velocity_tolerance_mps).
  const double tolerance = params_.velocity_tolerance_mps;
  for (int it = 0; it < params_.velocity_iterations; ++it) {
    ++stats.velocity_iterations;
    double largest_change_mps = 0.0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      Row& row = rows[i];
      const PairProperties& pair = contacts[i].pair;
      // Friction (seed Eq. 28) against the current normal impulse.
      Vec3 u = v + w.cross(row.r);
      const double old1 = row.lambda_t1, old2 = row.lambda_t2;
      double new1 = old1 - row.t1.dot(u) * row.k_t1;
      double new2 = old2 - row.t2.dot(u) * row.k_t2;
      const double magnitude = std::sqrt(new1 * new1 + new2 * new2);
      row.sliding = magnitude > pair.static_friction * row.lambda_n;
      if (row.sliding && magnitude > 0.0) {
        const double scale = pair.kinetic_friction * row.lambda_n / magnitude;
        new1 *= scale;
        new2 *= scale;
      }
      row.lambda_t1 = new1;
      row.lambda_t2 = new2;
      const double d1 = new1 - old1, d2 = new2 - old2;
      v += inv_m * (d1 * row.t1 + d2 * row.t2);
      w += d1 * row.it1 + d2 * row.it2;
      // Normal (seed Eq. 24 for an isolated contact), accumulated and clamped at 0.
      u = v + w.cross(row.r);
      const double old_n = row.lambda_n;
      row.lambda_n = std::max(0.0, old_n + (row.target - row.n.dot(u)) * row.k_n);
      const double dn = row.lambda_n - old_n;
      v += (inv_m * dn) * row.n;  // seed Eqs. 25-26
      w += dn * row.in;
      largest_change_mps = std::max(
          {largest_change_mps, std::abs(dn) * row.inv_k_n, std::abs(d1) * row.inv_k_t1, std::abs(d2) * row.inv_k_t2});
    }
    if (largest_change_mps < tolerance) {
      stats.converged = true;
      break;
    }
  }

  // Penetration correction by pseudo-velocities (moves the pose only). Without
  // penetration beyond the slop every pseudo-impulse stays 0: nothing to sweep.
  Vec3 vp = Vec3::Zero(), wp = Vec3::Zero();
  for (int it = 0; any_bias && it < params_.position_iterations; ++it) {
    ++stats.position_iterations;
    double largest_change_mps = 0.0;
    for (Row& row : rows) {
      const double vpn = row.n.dot(vp + wp.cross(row.r));
      const double old = row.lambda_p;
      row.lambda_p = std::max(0.0, old + (row.bias - vpn) * row.k_n);
      const double d = row.lambda_p - old;
      vp += (inv_m * d) * row.n;
      wp += d * row.in;
      largest_change_mps = std::max(largest_change_mps, std::abs(d) * row.inv_k_n);
    }
    if (largest_change_mps < tolerance) break;
  }

  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    ContactImpulse& out = impulses[i];
    out.approach_speed_mps = row.approach;
    out.normal_impulse_Ns = row.lambda_n;
    out.friction_impulse_W = row.lambda_t1 * row.t1 + row.lambda_t2 * row.t2;
    out.sliding = row.sliding;
  }

  // Resting and sliding contacts stand for forces held over the step: a constant force
  // whose impulse is dv would also have moved the body by dv h / 2 within the step, which
  // the unconstrained integration did not do (the free fall of g h^2 / 2 into the
  // surface, the creep down a slope held by static friction). Impacts are instantaneous
  // and move nothing.
  const bool impact = std::any_of(rows.begin(), rows.end(), [](const Row& row) { return row.target > 0.0; });
  Vec3 shift = vp * h;
  Vec3 rotation = wp * h;
  if (!impact) {
    shift += 0.5 * h * (v - v_before);
    rotation += 0.5 * h * (w - w_before);
  }
  body.v_W = v;
  body.w_B = R.transpose() * w;
  body.p_W += shift;
  const double angle = rotation.norm();
  if (angle > 0.0) {
    body.q_WB = (Quat(Eigen::AngleAxisd(angle, rotation / angle)) * body.q_WB).normalized();
  }
  return stats;
}

}  // namespace canyon::models::contact
