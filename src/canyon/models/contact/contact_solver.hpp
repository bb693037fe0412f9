#pragma once
/// Contact resolution after an integration step (seed §II-F, Eqs. 22-29, rebuilt;
/// docs/models/contact.md, "Solver").
///
/// One rigid body (the vehicle) against static surfaces. Given the contacts found at the
/// end of a step of length h, the solver
///  1. solves all contacts of the body together for normal and friction impulses by
///     projected Gauss-Seidel (sequential impulses): per contact the normal impulse
///     lambda_n >= 0 drives the normal approach speed to the Newtonian target
///     v_n+ = -e v_n- (seed Eq. 23) for an impact faster than `bounce_speed_mps`, and to 0
///     otherwise (a persistent, resting contact, seed Eq. 27); the friction impulse drives
///     the tangential speed to 0 (static friction) while |lambda_t| <= mu_s lambda_n, else
///     it is mu_k lambda_n against the slip (kinetic friction, seed Eq. 28). The effective
///     mass along a unit direction d at lever arm r is the full rigid-body one,
///     1/K = 1/(1/m + (r x d) . I_W^-1 (r x d))  (seed Eq. 24 denominator).
///     An isolated impact with e gives exactly seed Eqs. 24-26.
///  2. removes penetration by pseudo-velocities (split impulse): the same PGS on separate
///     velocities that move the pose only, never the real velocity, so position correction
///     injects no energy (the paper moves the body along the normal by the depth);
///  3. when no contact is an impact, moves the pose by dv h / 2 (and the attitude by
///     dw h / 2): the displacement the contact force, constant over the step, would have
///     caused within it. This removes the sink of g h^2 / 2 per step and the creep of a
///     body held by static friction on a slope.
///
/// Warm starting (Catto 2005; Box2D, Bullet's persistent manifolds): a contact that
/// persists from the previous step may carry that step's impulses (SolverContact::warm_*),
/// applied before the sweeps. A resting body then starts at the previous solution, which
/// still satisfies its contacts, and the first sweep confirms it (docs/models/contact.md,
/// "Resting contact is cheap"). The converged impulses are the same either way, to the
/// velocity tolerance.
///
/// Pure algorithm; no allocation: the rows live in per-thread storage of fixed size
/// (kMaxSolverContacts), so the solver object holds only its parameters.

#include <cstddef>
#include <span>

#include "canyon/core/frames.hpp"
#include "canyon/models/contact/collision_model.hpp"

namespace canyon::models::contact {

struct ContactSolverParams {
  int velocity_iterations = 30;
  int position_iterations = 10;
  /// Approach speed below which a contact is resting: no restitution (seed Eq. 27's v_rel*).
  double bounce_speed_mps = 0.2;
  /// Penetration left uncorrected, so resting contacts persist from step to step [m].
  double penetration_slop_m = 1e-4;
  /// Fraction of the penetration beyond the slop removed per step.
  double position_correction = 0.8;
  /// Sweeps stop once no impulse of a sweep changes the velocity at its contact by more
  /// than this [m/s]. 1 um/s: over one step h it moves the contact by 1e-6 h (1e-8 m at
  /// h = 10 ms, 1e-4 of the penetration slop); as a force it is m 1e-6 / h, an acceleration
  /// error of 1e-4 m/s^2 at h = 10 ms, below an accelerometer's resolution (~1e-3 g); held
  /// by static friction for 60 s it would drift 60 um, under the 1 mm the resting test
  /// allows; against the smallest bounce (bounce_speed_mps = 0.2 m/s) it is 5e-6.
  double velocity_tolerance_mps = 1e-6;
};

/// Largest number of contacts one solve() takes.
inline constexpr std::size_t kMaxSolverContacts = 128;

/// The body: mass properties about the CG (body axes) and its state in the world frame.
struct ContactBody {
  double mass_kg = 1.0;
  Mat3 inertia_inv_B = Mat3::Identity();
  Vec3 p_W = Vec3::Zero();       ///< CG position [m]
  Quat q_WB = Quat::Identity();  ///< attitude
  Vec3 v_W = Vec3::Zero();       ///< CG velocity [m/s]
  Vec3 w_B = Vec3::Zero();       ///< angular velocity, body axes [rad/s]
};

/// One contact handed to the solver.
struct SolverContact {
  Vec3 point_W = Vec3::Zero();
  Vec3 normal_W = Vec3::UnitZ();  ///< from the surface toward the body
  double depth_m = 0.0;
  PairProperties pair;
  /// Warm start: the impulses this contact received in the previous step (persistent
  /// contacts; zero for a new one) [N s]. Only where the iterations start, not the result.
  double warm_normal_Ns = 0.0;
  Vec3 warm_friction_W_Ns = Vec3::Zero();
};

/// What the solver did at one contact.
struct ContactImpulse {
  double approach_speed_mps = 0.0;  ///< -v_n before the solve (> 0 approaching)
  double normal_impulse_Ns = 0.0;
  Vec3 friction_impulse_W = Vec3::Zero();
  bool sliding = false;
};

/// How much work a solve took (the velocity sweeps stop at convergence).
struct SolveStats {
  int velocity_iterations = 0;  ///< Gauss-Seidel sweeps over the real velocities
  int position_iterations = 0;  ///< sweeps over the pseudo-velocities (0: no penetration beyond the slop)
  bool converged = false;       ///< the velocity sweeps met velocity_tolerance_mps
};

class ContactSolver {
 public:
  explicit ContactSolver(ContactSolverParams params = {});
  const ContactSolverParams& params() const { return params_; }

  /// Resolves `contacts` on `body` over a step of h seconds. Writes one ContactImpulse per
  /// contact into `impulses` (same size). Precondition: contacts.size() <=
  /// kMaxSolverContacts (checked: InternalError). Thread-safe for distinct bodies.
  SolveStats solve(ContactBody& body, std::span<const SolverContact> contacts, double h,
                   std::span<ContactImpulse> impulses) const;

 private:
  ContactSolverParams params_;
};

}  // namespace canyon::models::contact
