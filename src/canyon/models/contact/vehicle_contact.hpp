#pragma once
/// Contact between two vehicles (docs/models/contact.md, "Vehicle-vehicle contact"): both
/// bodies are dynamic, unlike the world contact where the surface is static.
///
/// Narrow phase: every pair of shapes whose bounding spheres overlap is tested with FCL
/// (GJK/EPA; boxes, cylinders and spheres exact, a convex hull as its bounding sphere),
/// giving a contact point, a unit normal from body a to body b and a depth.
/// Solver: projected Gauss-Seidel over those contacts with the two-body effective mass
///     1/K(d) = 1/m_a + 1/m_b + (r_a x d) . I_a^-1 (r_a x d) + (r_b x d) . I_b^-1 (r_b x d)
/// (seed Eq. 24 with both bodies free), Newton's law v_n+ = -e v_n- for an approach faster
/// than bounce_speed_mps (seed Eq. 23) and Coulomb friction (Eq. 28); impulses are equal
/// and opposite, so linear and angular momentum are conserved. Penetration beyond the slop
/// is removed by moving both poses apart in inverse proportion to their masses (never the
/// velocities). Materials combine by contact::combine (min restitution, geometric-mean
/// friction).
///
/// Pure algorithm. Allocates (FCL's EPA) only for shape pairs whose bounding spheres
/// overlap, i.e. when vehicles are about to touch; it runs between ticks, not in step().

#include "canyon/core/frames.hpp"
#include "canyon/models/contact/collision_model.hpp"
#include "canyon/models/contact/contact_solver.hpp"

namespace canyon::models::contact {

/// One vehicle as the contact pass sees it.
struct VehicleContactBody {
  const CollisionModel* shapes = nullptr;  ///< collision volumes about `origin_W`
  Vec3 origin_W = Vec3::Zero();            ///< where the shapes are placed from (airframe CG) [m]
  ContactBody body;                        ///< mass properties and state about the CG (updated)
};

struct VehicleContactParams {
  double bounce_speed_mps = 0.2;       ///< approach below which no restitution (as ContactSolverParams)
  double penetration_slop_m = 1e-4;
  int velocity_iterations = 30;
  double velocity_tolerance_mps = 1e-6;
};

struct VehicleContactResult {
  int contacts = 0;                ///< contact points found (0: apart)
  double approach_speed_mps = 0.0; ///< largest normal approach speed before the solve (> 0 closing)
  Vec3 impulse_on_b_W_Ns = Vec3::Zero();  ///< total impulse on b (-that on a)
};

/// Detects the contacts of a and b and resolves them, updating a.body and b.body
/// (velocities, body rates, and positions for the penetration).
VehicleContactResult resolve_vehicle_contact(VehicleContactBody& a, VehicleContactBody& b,
                                             const VehicleContactParams& params = {});

}  // namespace canyon::models::contact
