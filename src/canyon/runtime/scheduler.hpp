#pragma once
/// Rate-group scheduler: deterministic multi-rate execution in integer ticks.
///
/// The base rate (e.g. 1000 Hz) defines one tick; every rate group runs every
/// `period_ticks` ticks (a whole number, checked when the group is added), at an optional
/// offset. Within a tick, the due groups run, each running its modules in data-flow order
/// (producers before consumers, configuration order otherwise; modules without direct
/// feedthrough, such as plants, do not constrain their consumers); then the outputs of the
/// groups that ran are published. Simulated time is tick / base_rate: never accumulated.
///
/// Parallelism: every due group is split into partitions that share no live value (a
/// vehicle's modules form one; see RateGroup::partitions), and the worker pool runs the
/// partitions of all due groups, thousands of vehicles spread over the workers. A module
/// reads only its own partition live and everything else as published at the end of the
/// previous tick, so results do not depend on the number of workers.
///
/// The scheduler is stepped from outside (`step()`): a run loop, a test, Python or a
/// lockstep peer owns time; pausing is simply not stepping.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "canyon/runtime/module.hpp"
#include "canyon/runtime/registry.hpp"

namespace canyon::runtime {

class WorkerPool;

struct RateGroup {
  std::string name;
  double rate_hz = 0.0;
  std::int64_t period_ticks = 1;
  std::int64_t offset_ticks = 0;
  std::vector<Module*> modules;      ///< in data-flow order after initialise
  std::vector<OutputBase*> outputs;  ///< outputs of its modules, published after it runs
  /// The group split into independent partitions (set at initialise): modules that read
  /// each other's live values within the group, or belong to one unit (a vehicle: the
  /// name before the first '.', `uav7` for `uav7.fcs`), share a partition; partitions share
  /// nothing live, so the workers may run them in any order with the same result.
  std::vector<std::vector<Module*>> partitions;
};

class Scheduler {
 public:
  /// One partition of one due group: the unit of work the workers share.
  struct WorkItem {
    RateGroup* group = nullptr;
    const std::vector<Module*>* modules = nullptr;
  };

  explicit Scheduler(std::int64_t base_rate_hz);
  ~Scheduler();
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  /// Throws InputError when rate_hz does not divide the base rate into whole ticks, the
  /// name repeats, or the offset is not within one period.
  RateGroup& add_rate_group(const std::string& name, double rate_hz, std::int64_t offset_ticks = 0);
  /// Takes ownership; throws InputError for a repeated module name or unknown group.
  Module& add_module(std::unique_ptr<Module> module, const std::string& group);
  /// Connects "module.port" outputs to "module.port" inputs. Throws InputError naming both
  /// ends when either is unknown, the input is already connected, or the types differ.
  void connect(std::string_view from, std::string_view to);

  /// Registers variables (after wiring), so `--set` can write parameters before init.
  void register_variables();
  /// Initialises every module (in configuration order) and publishes initial outputs.
  void initialize(std::uint64_t seed, int worker_threads);

  /// A function run serially at the start of every tick, before any rate group and
  /// with no module running: the one place where shared resources may change (the world
  /// moves its actors here). Hooks run in the order added; time is that of the tick.
  using TickHook = std::function<void(std::int64_t tick, double time_s)>;
  void add_tick_hook(TickHook hook) { tick_hooks_.push_back(std::move(hook)); }

  /// Advances one base tick.
  void step();
  /// Advances until tick() == end_tick.
  void step_until(std::int64_t end_tick);

  std::int64_t tick() const { return tick_; }
  /// Whether the last step() ran any module (some group was due): only then can modules
  /// have raised events or asked to stop.
  bool last_step_ran_modules() const { return !work_.empty(); }
  double time_s() const { return static_cast<double>(tick_) / static_cast<double>(base_rate_hz_); }
  std::int64_t base_rate_hz() const { return base_rate_hz_; }
  std::int64_t ticks_for(double seconds) const;

  Registry& registry() { return registry_; }
  const Registry& registry() const { return registry_; }
  Module* find_module(std::string_view name) const;
  const std::vector<std::unique_ptr<Module>>& modules() const { return modules_; }
  const std::vector<std::unique_ptr<RateGroup>>& rate_groups() const { return groups_; }
  const RateGroup* group_of(const Module& m) const;

 private:
  void run_item(const WorkItem& item);
  void order_group(RateGroup& g);
  void partition_group(RateGroup& g);
  std::size_t partition_of(const Module& m) const;
  std::int64_t base_rate_hz_;
  std::int64_t tick_ = 0;
  bool initialized_ = false;
  bool registered_ = false;
  std::vector<std::unique_ptr<RateGroup>> groups_;
  std::vector<std::unique_ptr<Module>> modules_;
  std::vector<RateGroup*> module_group_;  ///< parallel to modules_
  std::vector<RateGroup*> due_;           ///< scratch, reserved at initialise
  std::vector<WorkItem> work_;            ///< scratch: the due partitions of a tick
  std::unordered_map<std::string_view, Module*> by_name_;     ///< keys view Module::name()
  std::unordered_map<const Module*, RateGroup*> group_by_module_;
  std::unordered_map<const Module*, std::size_t> partition_by_module_;  ///< set at initialise
  Registry registry_;
  std::unique_ptr<WorkerPool> pool_;
  std::vector<TickHook> tick_hooks_;
};

}  // namespace canyon::runtime
