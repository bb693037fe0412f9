#pragma once
/// The vehicle dynamics model: rigid body (seed Eq. 2) + aerodynamics (Eqs. 3-13) +
/// rotors (Eqs. 14-16, 20) + brushless motors and ESCs (Eqs. 17-19, rebuilt) + battery,
/// as one pure derivative function over a flat state vector. Const after construction;
/// all mutable data is the caller's state vector (one model, many states).
///
/// State vector layout (StateLayout): position (3), velocity (3), quaternion w,x,y,z (4),
/// inertial body rate (3), rotor speeds (n), then optional: battery charge drawn [Ah],
/// battery polarization voltage [V], energy drawn [J], filtered alpha [rad].
/// Frames: see rigid_body.hpp (W = local ENU for the flat Earth, ECEF for the round one).
///
/// Derivative pipeline (named stages, as in MuJoCo): kinematics -> atmosphere and air
/// data -> aerodynamics -> rotor inflow and thrust -> electrical bus (battery, ESCs,
/// motors) -> loads -> rigid-body rates -> subsystem rates.

#include <array>
#include <span>

#include "canyon/messages/vehicle_messages.hpp"
#include "canyon/models/earth/wgs84.hpp"
#include "canyon/models/rigid_body/integrator.hpp"
#include "canyon/models/propulsion/power_bus.hpp"
#include "canyon/models/rigid_body/rigid_body.hpp"
#include "canyon/models/vehicle/vehicle_params.hpp"

namespace canyon::models {

enum class EarthKind { kFlat, kRound };
enum class GravityKind { kStandard, kWgs84 };  ///< flat Earth: 9.80665 down, or J2 at the origin
enum class AtmosphereKind { kStandard1976, kConstantDensity };

/// Where and over which Earth the vehicle flies (scenario-level, not vehicle data).
struct WorldParams {
  EarthKind earth = EarthKind::kFlat;
  Geodetic origin;  ///< geodetic origin of the local ENU frame
  GravityKind gravity = GravityKind::kStandard;
  AtmosphereKind atmosphere = AtmosphereKind::kStandard1976;
  double temperature_offset_K = 0.0;       ///< ISA + dT
  double constant_density_kgpm3 = 1.225;   ///< for kConstantDensity
};

struct StateLayout {
  int rotors = 0;
  int rotor_speed = 13;
  int battery_charge = -1;   ///< -1 when absent
  int battery_vrc = -1;
  int energy = -1;
  int alpha_filtered = -1;
  int size = 13;
};

/// Inputs held over one integration step.
struct VehicleInputs {
  std::array<double, msg::kMaxRotors> throttle{};  ///< [0, 1] per rotor
  Vec3 wind_W = Vec3::Zero();  ///< air velocity at the vehicle, in W, m/s
};

/// Algebraic quantities at one state (for outputs, trim and tests).
struct VehicleOutputs {
  Vec3 force_B = Vec3::Zero();   ///< total non-gravitational force, N
  Vec3 moment_B = Vec3::Zero();  ///< about the CG, N*m
  Vec3 angular_acceleration_B = Vec3::Zero();  ///< d(w_B)/dt, rad/s^2
  Vec3 aero_force_B = Vec3::Zero();
  Vec3 aero_moment_B = Vec3::Zero();
  double airspeed_mps = 0.0, alpha_rad = 0.0, beta_rad = 0.0, density_kgpm3 = 0.0;
  double altitude_m = 0.0;  ///< above the ellipsoid
  std::array<double, msg::kMaxRotors> thrust_N{};
  std::array<double, msg::kMaxRotors> rotor_torque_Nm{};  ///< aerodynamic drag torque
  std::array<double, msg::kMaxRotors> motor_current_A{};
  std::array<double, msg::kMaxRotors> motor_voltage_V{};
  double bus_voltage_V = 0.0, bus_current_A = 0.0;
};

class VehicleModel {
 public:
  VehicleModel(VehicleParams params, WorldParams world);

  const VehicleParams& params() const { return params_; }
  const WorldParams& world() const { return world_; }
  const StateLayout& layout() const { return layout_; }
  const LocalTangentFrame& local_frame() const { return local_; }
  const MassProperties& mass_properties() const { return mass_; }
  /// Position of the combined CG (the state's reference point) relative to the airframe
  /// CG, body FLU, m (the payload pulls it).
  const Vec3& cg_offset_B() const { return cg_offset_B_; }
  int rotor_count() const { return layout_.rotors; }
  /// Angular velocity of W relative to inertial space (zero for the flat Earth).
  const Vec3& omega_W() const { return omega_W_; }

  /// x_dot = f(x, u). `outputs` may be null. Does not allocate.
  void derivative(const StateVector& x, const VehicleInputs& u, StateVector& x_dot,
                  VehicleOutputs* outputs = nullptr) const;

  /// A state at rest-in-air: position (local ENU, m), Earth-relative velocity (local ENU,
  /// m/s), attitude (aircraft Euler, FRD in local NED at that point), body rate relative to
  /// the Earth (FLU), rotor speeds, full battery.
  StateVector make_state(const Vec3& position_enu_m, const Vec3& velocity_enu_mps,
                         const EulerAngles& attitude, const Vec3& body_rate_wrt_earth_flu,
                         double rotor_speed_radps, double battery_soc = 1.0) const;

  RigidBodyState rigid_body(const StateVector& x) const;
  /// Writes a rigid-body state into its slots of `x` (the inverse of rigid_body()): the
  /// contact solvers hand back the body they changed.
  static void set_rigid_body(StateVector& x, const Vec3& p_W, const Vec3& v_W, const Quat& q_WB, const Vec3& w_B);
  /// Renormalizes the quaternion (after each integration step).
  static void normalize(StateVector& x);

  /// Rotation from local-level ENU at point p_W to W (identity for the flat Earth).
  Mat3 R_W_local_enu(const Vec3& p_W) const;
  Geodetic geodetic(const Vec3& p_W) const;
  Vec3 position_enu(const Vec3& p_W) const;
  Vec3 wind_to_W(const Vec3& wind_enu, const Vec3& p_W) const;

  /// Fills the ground-truth message from a state and its outputs.
  void fill_truth(const StateVector& x, const VehicleOutputs& out, msg::VehicleTruth& truth) const;

  /// Per-rotor throttles that hold every rotor at its current speed (rotor acceleration
  /// zero) at state x: the motors' steady state. Fixed-point iteration on the bus voltage.
  std::array<double, msg::kMaxRotors> steady_throttle(const StateVector& x, const Vec3& wind_W) const;

  double battery_soc(const StateVector& x) const;
  BatteryState battery_state(const StateVector& x) const;
  double battery_open_circuit_voltage(const StateVector& x) const;

 private:
  VehicleParams params_;
  WorldParams world_;
  StateLayout layout_;
  MassProperties mass_;
  LocalTangentFrame local_;
  Vec3 omega_W_ = Vec3::Zero();
  Vec3 flat_gravity_W_ = Vec3::Zero();
  Vec3 cg_offset_B_ = Vec3::Zero();
  /// Rotor geometry relative to the combined CG, precomputed, one array per coordinate (the
  /// derivative's per-rotor loops are faster on coordinates than on Vec3s).
  struct RotorGeometry {
    std::array<double, msg::kMaxRotors> px{}, py{}, pz{};  ///< hub position, body FLU, m
    std::array<double, msg::kMaxRotors> ax{}, ay{}, az{};  ///< unit thrust axis, body FLU
    std::array<double, msg::kMaxRotors> spin{};            ///< +1 ccw about the axis, -1 cw
    std::array<double, msg::kMaxRotors> spin_inertia{};    ///< spin x rotor inertia, kg m^2
  };
  RotorGeometry rotors_;
  std::array<MotorParams, msg::kMaxRotors> motors_{};
  EscParams esc_;
};

}  // namespace canyon::models
