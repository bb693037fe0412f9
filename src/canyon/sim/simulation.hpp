#pragma once
/// A simulation assembled from a scenario file: rate groups, modules (built-in or from
/// plugins), connections, variable settings and logs (the paper's configuration scripts,
/// seed §III and Fig. 4). The scenario format is documented in docs/scenarios.md.
///
/// Life cycle: build (parse, load plugins, construct modules, wire, register variables,
/// apply `set:` and `--set`) -> initialise -> step / run -> finish (logs renamed to their
/// final names, summary JSON written). Any InputError during build names file, line, key.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "canyon/config/config_tree.hpp"
#include "canyon/io/csv_logger.hpp"
#include "canyon/runtime/module_factory.hpp"
#include "canyon/runtime/resources.hpp"
#include "canyon/runtime/scheduler.hpp"
#include "canyon/sim/fleet_monitor.hpp"
#include "canyon/sim/vehicles.hpp"

namespace canyon::models::world {
class World;
}

namespace canyon::sim {

/// Command-line style overrides of a scenario.
struct RunOptions {
  std::vector<std::string> sets;  ///< "path=value": variables, or config keys (docs/scenarios.md)
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
  std::optional<std::filesystem::path> out_dir;
  std::optional<int> workers;
  bool realtime = false;
  double realtime_factor = 1.0;  ///< simulated seconds per wall second when realtime
  bool write_outputs = true;     ///< false: no log files or summary (tests, trim, Python)
};

struct SimEvent {
  double time_s;
  std::string text;
};

enum class RunStatus { kNotRun, kCompleted, kFailed };

class Simulation {
 public:
  /// Builds from a scenario file. `factory` must hold the built-in types already; plugins
  /// named by the scenario are loaded into it.
  static std::unique_ptr<Simulation> from_file(const std::filesystem::path& file,
                                               const RunOptions& options,
                                               runtime::ModuleFactory& factory);
  /// Same for inline YAML (tests); `name` stands for the file name in messages.
  static std::unique_ptr<Simulation> from_string(std::string_view yaml, const std::string& name,
                                                 const RunOptions& options,
                                                 runtime::ModuleFactory& factory);
  ~Simulation();

  /// Steps to the scenario's end (or until a module fails), then finishes.
  RunStatus run();
  /// One base tick, with logging. Initialises on first use.
  void step();
  /// Renames logs and writes the summary. Called by run(); call it yourself after stepping.
  void finish(RunStatus status, const std::string& diagnostic = "");

  runtime::Scheduler& scheduler() { return *scheduler_; }
  const std::string& name() const { return name_; }
  double duration_s() const { return duration_s_; }
  std::int64_t end_tick() const { return end_tick_; }
  const std::filesystem::path& out_dir() const { return out_dir_; }
  const std::vector<SimEvent>& events() const { return events_; }
  const config::Node& config() const { return root_; }
  /// Shared resources ("world" when the scenario has a `world:` section).
  runtime::Resources& resources() { return resources_; }
  RunStatus status() const { return status_; }
  /// The world section's source and size (and how many import warnings it had).
  struct WorldInfo {
    std::string source;
    std::size_t buildings = 0, objects = 0, warnings = 0;
    double load_time_s = 0.0;
  };
  const std::optional<WorldInfo>& world_info() const { return world_info_; }
  /// Import warnings listed in summary.json (all of them: `canyon world FILE --warnings`).
  static constexpr std::size_t kMaxListedWarnings = 20;
  /// Missions flown (modules reporting a mission outcome: the FMSs) and how they ended.
  struct MissionSummary {
    std::size_t missions = 0, complete = 0;
    std::vector<std::string> incomplete;  ///< "uav3.fms: mission 'x' was in state 'y' ..."
  };
  MissionSummary mission_summary() const;
  /// The scenario's vehicles (templates instantiated by `vehicles:` and `fleets:`).
  const VehicleSet& vehicles() const { return vehicles_; }
  /// "module: reason" when a module ended the run before its duration (Module::request_stop).
  const std::optional<std::string>& ended_by() const { return stopped_by_; }

 private:
  Simulation() = default;
  void build(config::Node root, const std::filesystem::path& base_dir, const RunOptions& options,
             runtime::ModuleFactory& factory);
  void read_scenario_section(config::MapReader& top, const RunOptions& options);
  void load_plugins(config::MapReader& top, const std::filesystem::path& base_dir,
                    const std::vector<std::filesystem::path>& search, runtime::ModuleFactory& factory);
  void build_world_section(config::MapReader& world, const std::filesystem::path& base_dir,
                           const std::vector<std::filesystem::path>& search);
  PositionDecoder position_decoder() const;
  void build_rate_groups(config::MapReader& top);
  void build_modules(const std::filesystem::path& base_dir, const std::vector<std::filesystem::path>& search,
                     runtime::ModuleFactory& factory);
  void build_connections(config::MapReader& top);
  void apply_sets(config::MapReader& top, const std::vector<std::pair<std::string, SourceLocation>>& variable_sets);
  void build_logs(config::MapReader& logs);
  void initialize();
  void collect_events();
  void write_footprints(const models::world::World& world) const;
  void write_summary(RunStatus status, const std::string& diagnostic) const;
  void write_vehicle_summaries(nlohmann::ordered_json& j, const MissionSummary& missions) const;
  void start_fleet_monitor();

  config::Node root_ = config::Node::null({});
  std::string name_;
  double duration_s_ = 0.0;
  std::int64_t end_tick_ = 0;
  std::uint64_t seed_ = 0;
  int workers_ = 1;
  bool realtime_ = false;
  double realtime_factor_ = 1.0;
  bool write_outputs_ = true;
  bool initialized_ = false;
  bool previous_tick_ran_modules_ = true;  ///< events of the hooks after a step (see step())
  std::filesystem::path out_dir_;
  runtime::Resources resources_;  ///< before the scheduler: modules may keep pointers into it
  VehicleSet vehicles_;           ///< before the scheduler: modules keep their VehicleContext
  FleetMonitorConfig fleet_config_;
  std::unique_ptr<FleetMonitor> fleet_;  ///< tracks and separation, from initialise
  std::unique_ptr<runtime::Scheduler> scheduler_;
  std::vector<std::unique_ptr<io::CsvLogger>> loggers_;
  std::vector<SimEvent> events_;
  std::vector<std::string> event_scratch_;
  RunStatus status_ = RunStatus::kNotRun;
  std::optional<std::string> stopped_by_;
  std::vector<std::string> world_warnings_;  ///< the first kMaxListedWarnings
  std::optional<WorldInfo> world_info_;
  std::chrono::steady_clock::time_point wall_start_;
  double wall_time_s_ = 0.0;
};

/// Registers every module type that ships with Canyon.
void register_builtin_modules(runtime::ModuleFactory& factory);

/// Directories searched for relative paths in scenarios (repository root and its data/).
std::vector<std::filesystem::path> default_search_paths();

}  // namespace canyon::sim
