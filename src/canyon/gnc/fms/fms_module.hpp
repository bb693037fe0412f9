#pragma once
/// Flight management system (seed §IV): a programmable state-machine engine that drives
/// the FCS through the autopilot facade. A mission is a file of states; each state sets
/// FCS modes and targets and has transitions guarded by conditions on any named variable,
/// the time in the state, and counters. Built-in commands (takeoff, altitude, goto, hold,
/// heading, land, return_home, repeat, done) are states with pre-programmed modes,
/// targets and completion conditions, so missions mix them freely with custom states.
/// Format: docs/fms.md.
///
/// Inputs:  `sensors` (msg::VehicleSensors)
/// Outputs: `autopilot` (msg::AutopilotCommands), `status` (msg::FmsStatus)
/// Parameters: `mission_file` (or inline `mission:`), `engaged` (default true).
/// Resources: "origin" (models::Geodetic; else the world's origin) and "world" (its terrain)
/// convert geodetic `goto` waypoints; neither is needed for `waypoint_enu_m`.
/// State: active state, time in state, counters, entry position, previous waypoint.
///
/// Named variables in conditions and targets are resolved once at initialisation; they
/// must belong to modules of the FMS's own rate group (reads of other groups would race
/// with their writers; bring such values in through a port instead).

#include <optional>
#include <string>
#include <vector>

#include "canyon/config/config_tree.hpp"
#include "canyon/messages/vehicle_messages.hpp"
#include "canyon/runtime/expression.hpp"
#include "canyon/runtime/module_factory.hpp"

namespace canyon::gnc {

class FmsModule final : public runtime::Module {
 public:
  explicit FmsModule(runtime::ModuleSpec& spec);
  std::string_view type_name() const override { return "flight_management_system"; }
  void initialize(const runtime::InitContext& ctx) override;
  void step(const runtime::StepContext& ctx) override;
  void drain_events(std::vector<std::string>& out) override;
  void report_metrics(std::vector<std::pair<std::string, double>>& out) const override;
  std::optional<MissionOutcome> mission_outcome() const override;

  enum class Kind { kCustom, kTakeoff, kAltitude, kGoto, kHold, kHeading, kLand, kRepeat, kDone };
  struct Text {  ///< an expression's source, compiled at initialise
    std::string text;
    SourceLocation where;
  };
  struct Target {
    int field = 0;
    Text source;
    runtime::Expression expr;
  };
  struct Transition {
    std::string to;
    SourceLocation where;
    int to_index = -1;
    Text source;
    runtime::Expression when;
  };
  struct State {
    std::string name;
    SourceLocation where;
    Kind kind = Kind::kCustom;
    std::optional<int> modes[4];     ///< lat, lon, hdg, thr
    std::vector<Target> targets;
    std::vector<Transition> transitions;
    std::string next;                ///< built-ins: where to go when complete
    SourceLocation next_where;
    int next_index = -1;
    std::vector<std::string> increments;  ///< counters incremented on entry
    std::vector<int> increment_index;
    // Built-in parameters.
    Eigen::Vector3d waypoint = Eigen::Vector3d::Zero();  ///< goto: x, y east/north, z AGL
    double speed_mps = 0.0, radius_m = 0.0, altitude_m = 0.0, duration_s = 0.0, heading_rad = 0.0;
    double tolerance = 0.0, descent_mps = 0.0;
    bool altitude_agl = true;
    int repeat_count = 0;
    std::string body;
    int body_index = -1;
    std::string counter;
    int counter_index = -1;
    int goto_index = -1;  ///< order among goto states (waypoint number)
  };

  const std::vector<State>& states() const { return states_; }

 protected:
  /// Counters are exposed as `<name>.counter.<counter>`.
  void register_states(runtime::Registry& reg, const std::string& prefix) override;

 private:
  void load(config::MapReader& mission, const std::string& file);
  /// Loads a mission file named by `file_node` (`mission_file:` or a vehicle's `mission:`).
  void load_mission_file(const config::Node& file_node, const runtime::ModuleSpec& spec);
  /// `waypoint: {latitude_deg, longitude_deg, altitude_agl_m | altitude_msl_m}` as
  /// [east, north, AGL] in the scenario origin's ENU frame (models/earth/geo_position.hpp).
  Eigen::Vector3d geodetic_waypoint(const config::Node& node) const;
  void enter(int index, const msg::VehicleSensors& s);
  bool builtin_complete(const State& st, const msg::VehicleSensors& s) const;
  void builtin_targets(const State& st, const msg::VehicleSensors& s, msg::AutopilotCommands& ap);
  void hold_position(const Eigen::Vector2d& point, const msg::VehicleSensors& s, msg::AutopilotCommands& ap) const;
  void wait_for_departure(const msg::VehicleSensors& s);

  runtime::Input<msg::VehicleSensors>& sensors_;
  runtime::Output<msg::AutopilotCommands>& autopilot_;
  runtime::Output<msg::FmsStatus>& status_;
  /// Shared resources (the scenario origin "origin", the world "world") for geodetic
  /// waypoints; read only while the mission loads.
  const runtime::Resources* resources_;

  std::vector<State> states_;
  std::vector<std::string> counter_names_;
  std::vector<double> counters_;   ///< values, addressable by expressions
  int start_ = 0;
  bool engaged_ = true;
  double default_speed_mps_ = 5.0, default_radius_m_ = 3.0, hold_gain_per_s_ = 0.6, hold_max_speed_mps_ = 2.0;
  std::string mission_name_;

  // Run-time state.
  int active_ = -1;
  double time_in_state_s_ = 0.0;
  /// Land detection: in a land command, after descending faster than
  /// kLandedDescendingMps, |climb rate| < kLandedMaxClimbMps for kLandedStillS (or below
  /// 0.15 m AGL, the CG of a vehicle without a gear model).
  static constexpr double kLandedDescendingMps = 0.2;
  static constexpr double kLandedMaxClimbMps = 0.1;
  static constexpr double kLandedStillS = 1.0;
  bool land_descending_ = false;
  bool on_ground_ = false;  ///< a land completed and no take-off since
  double departure_time_s_ = 0.0;  ///< the mission starts then; on the ground until
  std::string vehicle_name_;       ///< prefix of the names the mission's expressions use
  double still_while_landing_s_ = 0.0;
  double time_s_ = 0.0;
  Eigen::Vector3d entry_position_ = Eigen::Vector3d::Zero();
  double entry_heading_rad_ = 0.0;
  double entry_altitude_agl_m_ = 0.0;
  Eigen::Vector3d home_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d prev_wp_ = Eigen::Vector3d::Zero();
  bool have_prev_wp_ = false;
  bool started_ = false;
  int transitions_ = 0;
  /// Transitions since the last drain, formatted only when drained (step never allocates).
  struct TransitionRecord {
    double time_s;
    int from, to;
  };
  std::vector<TransitionRecord> pending_;  ///< capacity reserved at initialise
};

}  // namespace canyon::gnc
