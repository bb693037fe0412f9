// The impulse solver against the closed-form single impact (seed Eqs. 22-26) and the
// conservation laws it must respect.

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "canyon/models/contact/contact_solver.hpp"

namespace canyon::models::contact {
namespace {

// An off-centre impact of a tumbling rigid body on a static surface. Newton's law
// v_rel+ = -e v_rel- with the full rigid-body effective mass gives the impulse
// A = -(1 + e) v_rel- / (1/m + n . ((I^-1 (r x n)) x r)) (seed Eq. 24); the velocity
// and angular velocity then jump by A n / m and I^-1 (r x A n) (Eqs. 25-26).
TEST(ContactSolver, IsolatedImpactMatchesTheNewtonImpulse) {
  ContactSolverParams params;
  params.bounce_speed_mps = 0.01;
  ContactSolver solver(params);
  ContactBody body;
  body.mass_kg = 2.0;
  const Mat3 I = Vec3(0.05, 0.08, 0.11).asDiagonal();
  body.inertia_inv_B = I.inverse();
  body.q_WB = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  body.v_W = Vec3(0.0, 0.0, -2.0);  // frictionless: keep tangential motion out
  body.w_B = Vec3(0.4, -0.2, 0.1);
  const Vec3 r_W(0.2, -0.1, -0.15);
  const SolverContact c{body.p_W + r_W, Vec3::UnitZ(), 0.0, {0.6, 0.0, 0.0}};

  const Mat3 R = body.q_WB.toRotationMatrix();
  const Mat3 I_inv_W = R * body.inertia_inv_B * R.transpose();
  const Vec3 n = Vec3::UnitZ();
  const double v_rel = n.dot(body.v_W + (R * body.w_B).cross(r_W));
  ASSERT_LT(v_rel, 0.0);
  const double A = -(1.0 + 0.6) * v_rel / (1.0 / body.mass_kg + n.dot((I_inv_W * r_W.cross(n)).cross(r_W)));
  const Vec3 v_expected = body.v_W + A / body.mass_kg * n;
  const Vec3 w_expected_W = R * body.w_B + I_inv_W * r_W.cross(A * n);

  std::array<ContactImpulse, 1> out;
  solver.solve(body, std::span<const SolverContact>(&c, 1), 0.001, out);
  EXPECT_NEAR(out[0].normal_impulse_Ns, A, 1e-12 * A);
  EXPECT_NEAR((body.v_W - v_expected).norm(), 0.0, 1e-12);
  EXPECT_NEAR((R * body.w_B - w_expected_W).norm(), 0.0, 1e-12);
  const double v_rel_after = n.dot(body.v_W + (R * body.w_B).cross(r_W));
  EXPECT_NEAR(v_rel_after, -0.6 * v_rel, 1e-12);
  EXPECT_NEAR(out[0].approach_speed_mps, -v_rel, 1e-12);
}

// Position correction moves the pose only: no velocity, so no kinetic energy, is added.
TEST(ContactSolver, PenetrationCorrectionInjectsNoVelocity) {
  ContactSolver solver;
  ContactBody body;
  body.mass_kg = 1.0;
  body.inertia_inv_B = Mat3::Identity() * 10.0;
  body.p_W = Vec3(0, 0, 0.09);
  std::array<SolverContact, 2> contacts{
      SolverContact{Vec3(-0.1, 0, -0.01), Vec3::UnitZ(), 0.01, {0.5, 0.5, 0.5}},
      SolverContact{Vec3(0.1, 0, -0.01), Vec3::UnitZ(), 0.01, {0.5, 0.5, 0.5}}};
  std::array<ContactImpulse, 2> out;
  solver.solve(body, contacts, 0.001, out);
  EXPECT_EQ(body.v_W, Vec3::Zero());
  EXPECT_EQ(body.w_B, Vec3::Zero());
  // The lift removes most, and never more than all, of the depth beyond the slop
  // (Gauss-Seidel on two coupled rows converges geometrically, not in one sweep).
  const double lift = body.p_W.z() - 0.09;
  EXPECT_GT(lift, 0.5 * (0.01 - 1e-4));
  EXPECT_LE(lift, 0.01 - 1e-4);
}

// A box resting on four corners (redundant contacts: the Gauss-Seidel sweeps converge
// slowly from zero). Warm-started from the previous step's converged impulses, the first
// sweep confirms them: one sweep, and the same velocities as the cold solve to the
// tolerance. Negative control: a different load (an impact) warm-started from the resting
// impulses still needs many sweeps and reaches the cold solution.
TEST(ContactSolver, WarmStartFromTheConvergedSolutionConfirmsItInOneSweep) {
  ContactSolver solver;
  auto resting_box = [](double vz) {
    ContactBody body;
    body.mass_kg = 2.0;
    body.inertia_inv_B = Vec3(1.0 / 0.033, 1.0 / 0.033, 1.0 / 0.053).asDiagonal();
    body.p_W = Vec3(0, 0, 0.1);
    body.v_W = Vec3(0.01, 0.0, vz);  // a slight slide held by static friction
    return body;
  };
  std::array<SolverContact, 4> contacts;
  int k = 0;
  for (double x : {-0.2, 0.2}) {
    for (double y : {-0.2, 0.2}) contacts[static_cast<std::size_t>(k++)] = {Vec3(x, y, 0.0), Vec3::UnitZ(), 5e-5, {0.2, 0.8, 0.6}};
  }
  const double h = 0.01;
  const double vz_resting = -9.81 * h;  // one step of gravity into the ground
  std::array<ContactImpulse, 4> cold_out;
  ContactBody cold = resting_box(vz_resting);
  const SolveStats cold_stats = solver.solve(cold, contacts, h, cold_out);
  EXPECT_TRUE(cold_stats.converged);
  EXPECT_GT(cold_stats.velocity_iterations, 3);
  EXPECT_EQ(cold_stats.position_iterations, 0);  // within the slop: nothing to correct

  std::array<SolverContact, 4> warm_contacts = contacts;
  for (std::size_t i = 0; i < 4; ++i) {
    warm_contacts[i].warm_normal_Ns = cold_out[i].normal_impulse_Ns;
    warm_contacts[i].warm_friction_W_Ns = cold_out[i].friction_impulse_W;
  }
  std::array<ContactImpulse, 4> warm_out;
  ContactBody warm = resting_box(vz_resting);
  const SolveStats warm_stats = solver.solve(warm, warm_contacts, h, warm_out);
  EXPECT_TRUE(warm_stats.converged);
  EXPECT_EQ(warm_stats.velocity_iterations, 1);
  const double tol = solver.params().velocity_tolerance_mps;
  EXPECT_NEAR((warm.v_W - cold.v_W).norm(), 0.0, 4 * tol);
  EXPECT_NEAR((warm.w_B - cold.w_B).norm(), 0.0, 4 * tol / 0.2);
  EXPECT_NEAR(warm.v_W.norm(), 0.0, 4 * tol);  // at rest: the support and friction hold it

  // Negative control: an impact at 2 m/s, warm-started from the resting impulses.
  std::array<ContactImpulse, 4> impact_cold_out, impact_warm_out;
  ContactBody impact_cold = resting_box(-2.0), impact_warm = resting_box(-2.0);
  solver.solve(impact_cold, contacts, h, impact_cold_out);
  const SolveStats impact_stats = solver.solve(impact_warm, warm_contacts, h, impact_warm_out);
  EXPECT_TRUE(impact_stats.converged);
  EXPECT_GT(impact_stats.velocity_iterations, 3);
  EXPECT_NEAR(impact_warm.v_W.z(), 0.2 * 2.0, 1e-5);  // Newton: v+ = e |v-| (level box, all four corners)
  EXPECT_NEAR((impact_warm.v_W - impact_cold.v_W).norm(), 0.0, 1e-5);
}

}  // namespace
}  // namespace canyon::models::contact
