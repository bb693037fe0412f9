#include "canyon/runtime/scheduler.hpp"

#include <atomic>
#include <barrier>
#include <cmath>
#include <exception>
#include <mutex>
#include <queue>
#include <thread>

namespace canyon::runtime {

/// Fixed pool that runs the work items (partitions of due rate groups) of one tick. Items
/// are independent within a tick (they read only their own partition live, everything else
/// published), so which worker runs which item does not affect results.
class WorkerPool {
 public:
  using Item = Scheduler::WorkItem;
  WorkerPool(int workers, std::function<void(const Item&)> run)
      : run_(std::move(run)), start_(workers + 1), done_(workers + 1) {
    for (int i = 0; i < workers; ++i) {
      threads_.emplace_back([this] { loop(); });
    }
  }
  ~WorkerPool() {
    stop_ = true;
    start_.arrive_and_wait();
    for (auto& t : threads_) t.join();
  }
  void run(const std::vector<Item>& items) {
    items_ = &items;
    next_.store(0);
    start_.arrive_and_wait();
    work();
    done_.arrive_and_wait();
    if (error_) {
      std::exception_ptr e = error_;
      error_ = nullptr;
      std::rethrow_exception(e);
    }
  }

 private:
  void loop() {
    for (;;) {
      start_.arrive_and_wait();
      if (stop_) return;
      work();
      done_.arrive_and_wait();
    }
  }
  void work() {
    for (;;) {
      const std::size_t i = next_.fetch_add(1);
      if (i >= items_->size()) return;
      try {
        run_((*items_)[i]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex_);
        if (!error_) error_ = std::current_exception();
      }
    }
  }
  std::function<void(const Item&)> run_;
  std::vector<std::jthread> threads_;
  std::barrier<> start_, done_;
  const std::vector<Item>* items_ = nullptr;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> stop_{false};
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

namespace {
std::pair<std::string_view, std::string_view> split_port(std::string_view path) {
  const auto dot = path.rfind('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == path.size()) {
    throw InputError("'" + std::string(path) + "' is not of the form module.port");
  }
  return {path.substr(0, dot), path.substr(dot + 1)};
}
}  // namespace

Scheduler::Scheduler(std::int64_t base_rate_hz) : base_rate_hz_(base_rate_hz) {
  if (base_rate_hz <= 0) throw InputError("base_rate_hz must be a positive integer");
}

Scheduler::~Scheduler() = default;

std::int64_t Scheduler::ticks_for(double seconds) const {
  return static_cast<std::int64_t>(std::llround(seconds * static_cast<double>(base_rate_hz_)));
}

RateGroup& Scheduler::add_rate_group(const std::string& name, double rate_hz,
                                     std::int64_t offset_ticks) {
  for (const auto& g : groups_) {
    if (g->name == name) throw InputError("rate group '" + name + "' is defined twice");
  }
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw InputError("rate group '" + name + "': rate_hz must be positive");
  }
  const double period = static_cast<double>(base_rate_hz_) / rate_hz;
  const auto period_ticks = static_cast<std::int64_t>(std::llround(period));
  if (period_ticks < 1 || std::abs(period - static_cast<double>(period_ticks)) > 1e-9 * period) {
    throw InputError("rate group '" + name + "': " + std::to_string(rate_hz) +
                     " Hz is not a whole number of base ticks at " +
                     std::to_string(base_rate_hz_) + " Hz (choose a rate dividing the base rate)");
  }
  if (offset_ticks < 0 || offset_ticks >= period_ticks) {
    throw InputError("rate group '" + name + "': offset_ticks must be in [0, " +
                     std::to_string(period_ticks) + ")");
  }
  auto g = std::make_unique<RateGroup>();
  g->name = name;
  g->rate_hz = rate_hz;
  g->period_ticks = period_ticks;
  g->offset_ticks = offset_ticks;
  groups_.push_back(std::move(g));
  return *groups_.back();
}

Module& Scheduler::add_module(std::unique_ptr<Module> module, const std::string& group) {
  if (initialized_) throw InternalError("Scheduler::add_module after initialize");
  if (find_module(module->name()) != nullptr) {
    throw InputError("module name '" + module->name() + "' is used twice");
  }
  RateGroup* g = nullptr;
  for (auto& candidate : groups_) {
    if (candidate->name == group) g = candidate.get();
  }
  if (g == nullptr) {
    throw InputError("module '" + module->name() + "': unknown rate group '" + group + "'");
  }
  g->modules.push_back(module.get());
  for (const auto& out : module->outputs()) g->outputs.push_back(out.get());
  by_name_.emplace(std::string_view(module->name()), module.get());
  group_by_module_.emplace(module.get(), g);
  modules_.push_back(std::move(module));
  module_group_.push_back(g);
  return *modules_.back();
}

Module* Scheduler::find_module(std::string_view name) const {
  const auto it = by_name_.find(name);
  return it == by_name_.end() ? nullptr : it->second;
}

const RateGroup* Scheduler::group_of(const Module& m) const {
  const auto it = group_by_module_.find(&m);
  return it == group_by_module_.end() ? nullptr : it->second;
}

std::size_t Scheduler::partition_of(const Module& m) const {
  const auto it = partition_by_module_.find(&m);
  return it == partition_by_module_.end() ? static_cast<std::size_t>(-1) : it->second;
}

void Scheduler::connect(std::string_view from, std::string_view to) {
  const auto [from_module, from_port] = split_port(from);
  const auto [to_module, to_port] = split_port(to);
  Module* src = find_module(from_module);
  Module* dst = find_module(to_module);
  if (src == nullptr) throw InputError("connection source: unknown module '" + std::string(from_module) + "'");
  if (dst == nullptr) throw InputError("connection target: unknown module '" + std::string(to_module) + "'");
  OutputBase* out = src->find_output(from_port);
  if (out == nullptr) {
    throw InputError("module '" + src->name() + "' (" + std::string(src->type_name()) +
                     ") has no output '" + std::string(from_port) + "'");
  }
  InputBase* in = dst->find_input(to_port);
  if (in == nullptr) {
    throw InputError("module '" + dst->name() + "' (" + std::string(dst->type_name()) +
                     ") has no input '" + std::string(to_port) + "'");
  }
  if (in->connected()) {
    throw InputError("input '" + std::string(to) + "' is already connected");
  }
  if (in->type() != out->type()) {
    throw InputError("cannot connect '" + std::string(from) + "' to '" + std::string(to) +
                     "': the ports carry different message types");
  }
  // Same group: read the live value (producer runs earlier in configuration order, or the
  // consumer sees last tick's value: deterministic either way). Other group: published.
  in->bind(*out, group_of(*src) == group_of(*dst));
}

void Scheduler::register_variables() {
  if (registered_) return;
  for (const auto& m : modules_) m->register_variables(registry_);
  registered_ = true;
}

void Scheduler::order_group(RateGroup& g) {
  // Kahn's algorithm with configuration order as the tie-break: a consumer runs after
  // every producer in its group whose outputs depend on its inputs in the same step.
  const std::size_t n = g.modules.size();
  std::unordered_map<const Module*, std::size_t> index;
  index.reserve(n);
  for (std::size_t i = 0; i < n; ++i) index.emplace(g.modules[i], i);
  std::vector<std::vector<std::size_t>> consumers(n);
  std::vector<int> pending(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& in : g.modules[i]->inputs()) {
      if (!in->connected()) continue;
      const Module& producer = in->source()->owner();
      const auto it = index.find(&producer);
      if (it == index.end() || it->second == i || !producer.direct_feedthrough()) continue;
      consumers[it->second].push_back(i);
      ++pending[i];
    }
  }
  // Ready modules by configuration index, smallest first.
  std::priority_queue<std::size_t, std::vector<std::size_t>, std::greater<>> ready;
  for (std::size_t i = 0; i < n; ++i) {
    if (pending[i] == 0) ready.push(i);
  }
  std::vector<Module*> ordered;
  ordered.reserve(n);
  std::vector<bool> done(n, false);
  while (!ready.empty()) {
    const std::size_t next = ready.top();
    ready.pop();
    done[next] = true;
    ordered.push_back(g.modules[next]);
    for (std::size_t c : consumers[next]) {
      if (--pending[c] == 0) ready.push(c);
    }
  }
  if (ordered.size() < n) {
    std::string names;
    for (std::size_t i = 0; i < n; ++i) {
      if (!done[i]) names += (names.empty() ? "" : ", ") + g.modules[i]->name();
    }
    throw InputError("rate group '" + g.name + "': algebraic loop among " + names +
                     " (every module in a feedback loop has direct feedthrough; put one in "
                     "another rate group or use a plant without feedthrough)");
  }
  g.modules = std::move(ordered);
}

namespace {
/// Union-find over module indices (path halving, union by index: deterministic).
struct DisjointSets {
  explicit DisjointSets(std::size_t n) : parent(n) {
    for (std::size_t i = 0; i < n; ++i) parent[i] = i;
  }
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::vector<std::size_t> parent;
};

/// The unit a module belongs to: its name up to the first '.' (`uav7` for `uav7.fcs`).
std::string_view unit_of(const Module& m) {
  const std::string_view name = m.name();
  return name.substr(0, name.find('.'));
}
}  // namespace

void Scheduler::partition_group(RateGroup& g) {
  const std::size_t n = g.modules.size();
  std::unordered_map<const Module*, std::size_t> index;
  index.reserve(n);
  for (std::size_t i = 0; i < n; ++i) index.emplace(g.modules[i], i);
  DisjointSets sets(n);
  std::unordered_map<std::string_view, std::size_t> first_of_unit;
  for (std::size_t i = 0; i < n; ++i) {
    const auto [it, inserted] = first_of_unit.emplace(unit_of(*g.modules[i]), i);
    if (!inserted) sets.unite(i, it->second);
    for (const auto& in : g.modules[i]->inputs()) {
      if (!in->connected()) continue;
      const auto p = index.find(&in->source()->owner());
      if (p != index.end()) sets.unite(i, p->second);  // a live read within the group
    }
  }
  // Partitions in order of their first module; each keeps the group's data-flow order.
  std::unordered_map<std::size_t, std::size_t> partition_of_root;
  g.partitions.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t root = sets.find(i);
    const auto [it, inserted] = partition_of_root.emplace(root, g.partitions.size());
    if (inserted) g.partitions.emplace_back();
    g.partitions[it->second].push_back(g.modules[i]);
    partition_by_module_[g.modules[i]] = it->second;
  }
}

void Scheduler::initialize(std::uint64_t seed, int worker_threads) {
  register_variables();
  for (auto& g : groups_) {
    order_group(*g);
    partition_group(*g);
  }
  for (std::size_t i = 0; i < modules_.size(); ++i) {
    InitContext ctx;
    ctx.dt_s = static_cast<double>(module_group_[i]->period_ticks) /
               static_cast<double>(base_rate_hz_);
    ctx.seed = stream_seed(seed, modules_[i]->name());
    ctx.registry = &registry_;
    const RateGroup* own = module_group_[i];
    // Read directly (live) only within one's own partition: anything else may be written
    // by another worker in the same tick.
    const std::size_t partition = partition_of(*modules_[i]);
    ctx.same_rate_group = [this, own, partition](const void* owner) {
      const auto* m = static_cast<const Module*>(owner);
      return m != nullptr && group_of(*m) == own && partition_of(*m) == partition;
    };
    modules_[i]->initialize(ctx);
  }
  for (auto& g : groups_) {
    for (OutputBase* out : g->outputs) out->publish();
  }
  due_.reserve(groups_.size());
  std::size_t items = 0;
  for (const auto& g : groups_) items += g->partitions.size();
  work_.reserve(items);
  if (worker_threads > 1 && items > 1) {
    pool_ = std::make_unique<WorkerPool>(worker_threads - 1,
                                         [this](const WorkItem& item) { run_item(item); });
  }
  registry_.begin_run();  // from here on, writes follow each parameter's ParameterUpdate
  initialized_ = true;
}

void Scheduler::run_item(const WorkItem& item) {
  StepContext ctx;
  ctx.tick = tick_;
  ctx.time_s = time_s();
  ctx.dt_s = static_cast<double>(item.group->period_ticks) / static_cast<double>(base_rate_hz_);
  for (Module* m : *item.modules) m->step(ctx);
}

void Scheduler::step() {
  if (!initialized_) throw InternalError("Scheduler::step before initialize");
  for (const TickHook& hook : tick_hooks_) hook(tick_, time_s());
  due_.clear();
  for (auto& g : groups_) {
    if ((tick_ - g->offset_ticks) % g->period_ticks == 0 && tick_ >= g->offset_ticks) {
      due_.push_back(g.get());
    }
  }
  work_.clear();
  for (RateGroup* g : due_) {
    for (const auto& partition : g->partitions) work_.push_back({g, &partition});
  }
  if (pool_ && work_.size() > 1) {
    pool_->run(work_);
  } else {
    for (const WorkItem& item : work_) run_item(item);
  }
  for (RateGroup* g : due_) {
    for (OutputBase* out : g->outputs) out->publish();
  }
  ++tick_;
}

void Scheduler::step_until(std::int64_t end_tick) {
  while (tick_ < end_tick) step();
}

}  // namespace canyon::runtime
