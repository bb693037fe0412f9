#pragma once
/// The mode-based flight control system (seed §IV, Figs. 7 and 9) as a plain class: reads
/// only the vehicle-sensor facade and the autopilot facade, writes only actuator commands.
///
/// Channels and modes (names as in the seed):
///   lateral   LATMODE_STICKCMD (stick -> roll rate), ROLLZERO, ROLLSTICKCMD (stick ->
///             roll angle), ROLLCMD, GNDSPDHOLD (lateral ground speed -> roll), TRACKTOWP
///             (cross-track error -> lateral speed -> roll, previous -> next waypoint)
///   longitudinal LONMODE_STICKCMD (stick -> pitch rate), PITCHCMD, GNDSPDHOLD
///   heading   HDGMODE_STICK_N_CMD (stick -> yaw rate), HDG_ZERO (yaw rate zero: hold the
///             heading held when engaged), STICK_HDG_CMD (stick slews the heading
///             command), HDG_CMD
///   thrust    THRMODE_STICK_THR_CMD (stick -> collective), VSPD_CMD, ALT_AGL_HOLD,
///             ALT_MSL_HOLD, with a safe-hold minimum AGL that no mode descends below
/// Each loop (Fig. 9): command limiter -> second-order reference filter -> PID with
/// anti-windup -> moment/force limiter; sticks pass a first-order filter and a gain.
/// Moments are commanded as angular accelerations times the inertia, so gains carry over
/// between vehicles of different size. Allocation: ControlAllocator. Output shaping: thrust
/// -> rotor speed -> throttle through the propeller and motor model with the measured
/// battery voltage, then rate limiter, first-order filter, [0,1] ESC throttle, [-1,1] and
/// PWM outputs, landing-gear servo PWM.
/// Autopilot disengaged: the stick modes of every channel (manual flight through the same
/// inner loops). Bypass engaged: external motor commands pass straight through.
/// Unknown mass: the collective feed-forward is the nominal weight times the hover-thrust
/// estimate (hover_thrust_estimator.hpp), which runs only in flight. On the ground (own
/// detector: commanded down yet still; lift-off when climbing) the vertical integrators
/// and the altitude reference are held at the vehicle, the rotors idle unless commanded
/// to climb, and a climb that does not lift the vehicle ramps the hover estimate up.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "canyon/gnc/control/control_allocation.hpp"
#include "canyon/gnc/control/filters.hpp"
#include "canyon/gnc/fcs/hover_thrust_estimator.hpp"
#include "canyon/messages/vehicle_messages.hpp"

namespace canyon::gnc {

/// Mode names (seed spelling) by channel, index = enum value.
const std::vector<std::string>& lat_mode_names();
const std::vector<std::string>& lon_mode_names();
const std::vector<std::string>& hdg_mode_names();
const std::vector<std::string>& thr_mode_names();

struct AxisGains {
  double kp = 0.0, ki = 0.0, kd = 0.0;     ///< per unit error, in the loop's output units
  double integrator_limit = 1e300;
  double ref_natural_frequency_radps = 4.0;  ///< second-order reference filter
  double ref_damping = 1.0;
};

/// What the flight software knows of its vehicle (from the vehicle file: geometry and a
/// propulsion model for thrust-to-throttle inversion) and its tuning.
struct FcsParams {
  // Vehicle knowledge.
  double mass_kg = 1.0;
  Eigen::Vector3d inertia_diag_kgm2 = Eigen::Vector3d::Ones();
  std::vector<RotorGeometry> rotors;
  double ct0 = 1e-5, ct1 = 0.0;   ///< static thrust model T = ct0 w^2 + ct1 w
  double cq0 = 1e-7, cq1 = 0.0;   ///< static torque model
  double motor_ke = 0.02, motor_resistance_ohm = 0.1, motor_no_load_current_A = 0.0;
  double nominal_voltage_V = 22.2;  ///< used when the sensed battery voltage is absent
  double min_rotor_thrust_N = 0.0, max_rotor_thrust_N = 20.0;
  double gravity_mps2 = 9.80665;

  // Limits.
  double max_roll_rad = 0.5, max_pitch_rad = 0.5;
  double max_roll_rate_radps = 2.0, max_pitch_rate_radps = 2.0, max_yaw_rate_radps = 1.0;
  double max_climb_mps = 3.0, max_descent_mps = 2.0;
  double max_vertical_accel_mps2 = 4.0;
  double max_forward_speed_mps = 15.0, max_lateral_speed_mps = 10.0;
  double max_horizontal_accel_mps2 = 4.0;
  double min_safe_agl_m = 1.0;  ///< safe-hold: no mode commands below this height
  double max_moment_accel_radps2 = 20.0;  ///< |commanded roll/pitch angular acceleration| limit
  /// Yaw is the weakest axis (drag torque only): a lower limit keeps heading changes from
  /// saturating the allocation (all rotors at full or idle, current spikes).
  double max_yaw_accel_radps2 = 2.0;

  // Loops.
  AxisGains roll, pitch, yaw;         ///< angle -> angular acceleration (kd on body rate)
  AxisGains roll_rate, pitch_rate, yaw_rate;  ///< rate -> angular acceleration (stick modes)
  AxisGains altitude;                 ///< m -> m/s^2 (kd on vertical speed)
  AxisGains vertical_speed;           ///< m/s -> m/s^2
  AxisGains ground_speed;             ///< m/s -> m/s^2, forward and lateral
  double cross_track_gain_per_s = 0.5;      ///< lateral speed command per metre of cross-track error
  double max_intercept_speed_mps = 3.0;
  double heading_ref_max_rate_radps = 1.0;  ///< HDG_CMD reference slew limit

  // Sticks (seed: stick paths with first-order filters and gains).
  double stick_filter_tau_s = 0.1;
  double stick_roll_rad = 0.5, stick_pitch_rad = 0.5;  ///< full-stick attitude
  double stick_rate_radps = 1.5;                       ///< full-stick roll/pitch rate
  double stick_yaw_rate_radps = 1.0;
  double stick_vertical_speed_mps = 2.0;

  // Output shaping.
  double throttle_rate_limit_per_s = 1e3;  ///< slew limit of each ESC throttle command
  double throttle_filter_tau_s = 0.0;
  double min_throttle = 0.0, max_throttle = 1.0;

  // Unknown mass: hover-thrust estimate, in units of the nominal weight mass_kg * g.
  HoverThrustEstimatorParams hover_thrust{.initial_std = 0.3, .min_hover_thrust = 0.3, .max_hover_thrust = 3.0};
  bool use_hover_thrust_estimate = true;   ///< false: the feed-forward is the nominal weight
  double hover_accel_filter_tau_s = 0.1;   ///< low-pass on measured acceleration and collective
  /// On the ground, commanded to climb, not rising: the hover estimate rises this fast (per
  /// second, in nominal weights) until the vehicle lifts off.
  double ground_hover_ramp_per_s = 0.3;

  // Ground contact (the FCS's own detector; altitude is not trusted).
  double liftoff_climb_mps = 0.3;          ///< climbing faster than this: in flight
  double landed_max_climb_mps = 0.1;       ///< |climb| below this while commanded down ...
  double landed_still_s = 1.0;             ///< ... for this long: on the ground
  /// "Commanded down": a descent at least this fast (a land command's slowest is 0.3 m/s;
  /// the safe-hold taper above the floor, slower, is not a landing).
  double landed_descent_cmd_mps = 0.25;
  double start_landed_max_agl_m = 1.0;     ///< at the first step, on the ground below this AGL
};

/// What the FCS knows of its ground contact and mass (diagnostics, logged by the module).
struct FcsMassState {
  double hover_thrust = 1.0;      ///< hover collective / nominal weight (true mass / nominal)
  double hover_thrust_std = 0.0;  ///< its standard deviation
  double innovation_mps2 = 0.0;   ///< last innovation of the estimator
  bool landed = false;            ///< on the ground (vertical integrators held, estimator frozen)
};

class FlightControlSystem {
 public:
  FlightControlSystem(FcsParams params, double dt_s);

  /// One control step. `bypass_motors` is the external (Simulink-path) command.
  void update(const msg::VehicleSensors& s, const msg::AutopilotCommands& ap,
              const msg::ActuatorCommands& bypass_motors, double landing_gear_cmd,
              msg::ActuatorCommands& out, msg::FcsStatus& status);

  /// Retunes between steps (a live parameter write): loops, limits, filters and the
  /// estimator take `params`' tuning; their states (references, integrators, the hover
  /// estimate) carry over, except that a new nominal mass restarts the hover estimate at
  /// it. Rotor geometry and thrust range stay as constructed.
  void retune(const FcsParams& params);

  const FcsParams& params() const { return p_; }
  const FcsMassState& mass_state() const { return mass_; }
  const ControlAllocator& allocator() const { return allocator_; }
  /// Throttle that makes one rotor produce `thrust_N` at battery voltage `bus_voltage_V`
  /// in still air (inverse of the static propeller and motor model).
  double throttle_for_thrust(double thrust_N, double bus_voltage_V) const;

 private:
  void engage_transients(const msg::VehicleSensors& s, const msg::AutopilotCommands& ap, bool engaged);
  double lateral_roll_command(const msg::VehicleSensors& s, const msg::AutopilotCommands& ap,
                              msg::LatMode mode, msg::FcsStatus& status, double* roll_rate_cmd);
  double longitudinal_pitch_command(const msg::VehicleSensors& s, const msg::AutopilotCommands& ap,
                                    msg::LonMode mode, msg::FcsStatus& status, double* pitch_rate_cmd);

  void configure_loops();
  /// Ground contact and the hover-thrust estimate, before the thrust channel runs.
  void update_ground_and_mass(const msg::VehicleSensors& s);

  FcsParams p_;
  double dt_;
  // Unknown mass and ground contact.
  HoverThrustEstimatorState hover_;
  FcsMassState mass_;
  FirstOrderFilter accel_filter_, collective_filter_;
  double last_vz_ = 0.0;
  double last_collective_ratio_ = 1.0;  ///< vertical collective of the last step / nominal weight
  double still_commanded_down_s_ = 0.0;
  bool commanded_down_ = false;         ///< last step's vertical channel asked to descend
  bool ground_known_ = false;
  ControlAllocator allocator_;
  // Reference filters and PIDs (state).
  ReferenceFilter2 roll_ref_, pitch_ref_, heading_ref_, altitude_ref_;
  Pid roll_pid_, pitch_pid_, yaw_pid_, roll_rate_pid_, pitch_rate_pid_, yaw_rate_pid_;
  Pid altitude_pid_, vspeed_pid_, fwd_speed_pid_, lat_speed_pid_;
  FirstOrderFilter stick_filter_[4];
  /// Track-to's commanded ground velocity (east, north), slewed at the horizontal
  /// acceleration limit so a new leg is a ramp, not a step, of the velocity command.
  Eigen::Vector2d track_velocity_cmd_ = Eigen::Vector2d::Zero();
  std::array<RateLimiter, msg::kMaxRotors> throttle_limiter_;
  std::array<FirstOrderFilter, msg::kMaxRotors> throttle_filter_;
  // Mode bookkeeping.
  int last_modes_[4] = {-1, -1, -1, -1};
  bool was_engaged_ = false;
  bool initialized_ = false;
  double held_heading_rad_ = 0.0;
  double stick_heading_rad_ = 0.0;
};

}  // namespace canyon::gnc
