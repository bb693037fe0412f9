#pragma once
/// What a scenario sees of its fleet as a whole (docs/scenarios.md, "Fleet outputs"): every
/// vehicle's track in one long-format CSV (`fleet_tracks.csv`: time_s, vehicle, x_m, y_m,
/// z_m, speed_mps) for the combined plan view, and the separation monitor
/// (models/fleet/separation.hpp: closest approaches, loss of well clear, NMAC) over all
/// vehicles through its hash-grid broad phase.
///
/// Runs in a scheduler tick hook (serial, before any rate group), reading each vehicle's
/// truth as published at the end of the previous tick: no module is running, so it may
/// read every vehicle whatever the number of workers, and its results do not depend on it.
///
/// Only airborne vehicles take part in separation: a vehicle more than kAirborneHeightM above
/// its start height (flat ground: parked, waiting or landed vehicles are not traffic).
///
/// Scenario keys: `separation:` (read_separation_params; `enabled: false` turns it off; on
/// by default with two or more vehicles) and `tracks: {rate_hz: 1.0, enabled: true}` (on by
/// default with one or more vehicles).

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "canyon/config/config_tree.hpp"
#include "canyon/messages/vehicle_messages.hpp"
#include "canyon/models/fleet/separation.hpp"

namespace canyon::sim {

struct FleetMonitorConfig {
  bool separation = true;
  models::fleet::SeparationParams separation_params;
  bool tracks = true;
  double tracks_rate_hz = 1.0;
};

/// Reads `separation:` and `tracks:` (either may be absent: null nodes).
FleetMonitorConfig read_fleet_monitor_config(const config::Node* separation, const config::Node* tracks);

class FleetMonitor {
 public:
  /// `truths` are the vehicles' published truth messages (stable for the run), `names`
  /// parallel. `tracks_file` empty: no track file.
  FleetMonitor(const FleetMonitorConfig& config, std::vector<const msg::VehicleTruth*> truths,
               std::vector<std::string> names, std::vector<double> start_z_m, std::int64_t base_rate_hz,
               std::filesystem::path tracks_file);

  /// Height above its start at which a vehicle counts as airborne [m].
  static constexpr double kAirborneHeightM = 1.0;

  /// Called at every base tick (cheap when nothing is due).
  void on_tick(std::int64_t tick, double time_s);
  /// Renames the track file from *.partial when the run completed; keeps it otherwise.
  void finish(bool completed);

  /// `separation` block of summary.json (null without the monitor).
  nlohmann::ordered_json separation_summary() const;
  /// Per-vehicle minimum separation to any other [m] (infinity if never close).
  std::optional<double> vehicle_min_separation_m(std::size_t vehicle) const;
  /// NMAC events that started since the last call ("NMAC uav3 / uav7: ..."), for the run's
  /// event list.
  void drain_events(std::vector<std::string>& out);
  const models::fleet::SeparationMonitor* separation() const { return separation_.get(); }

 private:
  void write_tracks(double time_s);

  std::vector<const msg::VehicleTruth*> truths_;
  std::vector<std::string> names_;
  std::vector<double> start_z_m_;
  std::vector<Vec3> positions_, velocities_;
  std::vector<std::uint8_t> active_;
  std::unique_ptr<models::fleet::SeparationMonitor> separation_;
  std::int64_t separation_period_ticks_ = 0;
  std::int64_t tracks_period_ticks_ = 0;
  std::filesystem::path tracks_file_;
  std::ofstream tracks_;
  std::string line_;
  std::size_t reported_events_ = 0;
};

}  // namespace canyon::sim
