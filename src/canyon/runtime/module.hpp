#pragma once
/// Modules and typed ports: the component model (the paper's Reflection modules, seed §III).
///
/// A module declares, in its constructor, named typed inputs and outputs, parameters with
/// units and ranges, and any state it exposes. Wiring is by name from configuration
/// (`from: profile.commands, to: uav1.actuators`). The step loop reads inputs through a
/// typed pointer bound at wiring time: no string lookups after initialisation.
///
/// Exchange between rate groups is double-buffered: an output has the value its module
/// writes (`value()`) and a published copy that the scheduler refreshes after every tick
/// in which the producing group ran. Consumers in the same rate group read the live value
/// (they run after the producer, in configuration order); consumers in other groups read
/// the published copy. Groups due on the same tick therefore never see each other's
/// in-progress writes, so results do not depend on the number of worker threads.

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <typeindex>
#include <utility>
#include <vector>

#include "canyon/core/error.hpp"
#include "canyon/core/random.hpp"
#include "canyon/runtime/registry.hpp"

namespace canyon::runtime {

class Module;

/// The value a port starts with: zero for Eigen vectors and matrices (their default
/// constructor leaves them uninitialised), identity for rotations, T{} otherwise.
template <class T>
T initial_value() {
  if constexpr (requires { T::Zero(); }) {
    return T::Zero();
  } else if constexpr (requires { T::Identity(); }) {
    return T::Identity();
  } else {
    return T{};
  }
}

/// Passed to Module::step. Time is derived from the integer tick, never accumulated.
struct StepContext {
  std::int64_t tick = 0;   ///< base ticks since start
  double time_s = 0.0;     ///< tick / base rate
  double dt_s = 0.0;       ///< period of the module's rate group
};

/// Passed to Module::initialize.
struct InitContext {
  double dt_s = 0.0;             ///< period of the module's rate group
  std::uint64_t seed = 0;        ///< this module's own RNG stream seed
  /// For modules that read named variables (the FMS): the registry, and whether a
  /// variable's owner runs in this module's rate group (only those are safe to read
  /// directly; others must come through ports, which are double-buffered).
  const Registry* registry = nullptr;
  std::function<bool(const void* owner)> same_rate_group;
};

class OutputBase {
 public:
  OutputBase(Module& owner, std::string name, std::string unit, std::string description,
             std::type_index type)
      : owner_(owner), name_(std::move(name)), unit_(std::move(unit)),
        description_(std::move(description)), type_(type) {}
  virtual ~OutputBase() = default;
  const std::string& name() const { return name_; }
  const std::string& unit() const { return unit_; }
  const std::string& description() const { return description_; }
  std::type_index type() const { return type_; }
  Module& owner() const { return owner_; }
  /// Copies the live value to the published buffer (scheduler only).
  virtual void publish() = 0;
  virtual const void* live_ptr() const = 0;
  virtual const void* published_ptr() const = 0;
  virtual void register_fields(Registry& reg, const std::string& path) = 0;

 private:
  Module& owner_;
  std::string name_, unit_, description_;
  std::type_index type_;
};

template <class T>
class Output final : public OutputBase {
 public:
  Output(Module& owner, std::string name, std::string unit, std::string description)
      : OutputBase(owner, std::move(name), std::move(unit), std::move(description),
                   std::type_index(typeid(T))) {}
  T& value() { return value_; }
  const T& value() const { return value_; }
  void publish() override { published_ = value_; }
  const void* live_ptr() const override { return &value_; }
  const void* published_ptr() const override { return &published_; }
  void register_fields(Registry& reg, const std::string& path) override {
    reg.add_fields(path, value_, VariableKind::kOutput, unit(), description(), false);
  }

 private:
  T value_ = initial_value<T>();
  T published_ = initial_value<T>();
};

class InputBase {
 public:
  InputBase(std::string name, std::string unit, std::string description, std::type_index type)
      : name_(std::move(name)), unit_(std::move(unit)), description_(std::move(description)),
        type_(type) {}
  virtual ~InputBase() = default;
  const std::string& name() const { return name_; }
  const std::string& unit() const { return unit_; }
  const std::string& description() const { return description_; }
  std::type_index type() const { return type_; }
  bool connected() const { return source_ != nullptr; }
  const OutputBase* source() const { return source_; }
  /// Binds to `source`, reading its live value (same rate group) or its published copy.
  /// The caller has checked the types.
  virtual void bind(const OutputBase& source, bool live) = 0;
  virtual void register_fields(Registry& reg, const std::string& path) = 0;

 protected:
  const OutputBase* source_ = nullptr;

 private:
  std::string name_, unit_, description_;
  std::type_index type_;
};

template <class T>
class Input final : public InputBase {
 public:
  Input(std::string name, std::string unit, std::string description, T fallback)
      : InputBase(std::move(name), std::move(unit), std::move(description),
                  std::type_index(typeid(T))),
        own_(std::move(fallback)) {}
  /// The current value: the bound output's, or the input's own value when unconnected
  /// (settable through the registry, e.g. `--set uav1.actuators.motor[0]=0.5`).
  const T& get() const { return *value_; }
  void bind(const OutputBase& source, bool live) override {
    source_ = &source;
    value_ = static_cast<const T*>(live ? source.live_ptr() : source.published_ptr());
  }
  void register_fields(Registry& reg, const std::string& path) override {
    // An unconnected input owns its value and is writable; a connected one mirrors its
    // source and is listed as read-only.
    reg.add_fields(path, connected() ? const_cast<T&>(*value_) : own_, VariableKind::kInput,
                   unit(), description(), !connected());
  }

 private:
  T own_;
  const T* value_ = &own_;
};

/// Metadata of a numeric parameter. Settable before initialise; during the run as its
/// `update` says (ParameterUpdate, registry.hpp): refused (kInitOnly, the default), read in
/// place by the module's step (kLive), or followed by Module::on_parameter_written
/// (kReconfigure), which recomputes what the module derived from it.
struct ParameterSpec {
  std::string name;
  std::string unit;
  std::string description;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  ParameterUpdate update = ParameterUpdate::kInitOnly;
};

/// Base class of every module. Algorithms live in plain classes (models/, gnc/); a module
/// adapts one to ports, parameters and a rate group.
class Module {
 public:
  explicit Module(std::string name) : name_(std::move(name)) {}
  virtual ~Module() = default;
  Module(const Module&) = delete;
  Module& operator=(const Module&) = delete;

  const std::string& name() const { return name_; }
  /// The registered type name (e.g. "multicopter_plant").
  virtual std::string_view type_name() const = 0;

  /// Called once after wiring and after `--set` overrides: allocate and derive here.
  virtual void initialize(const InitContext&) {}
  /// Called at the rate of the module's group. Must not allocate.
  virtual void step(const StepContext& ctx) = 0;
  /// Whether this module's outputs depend on its inputs within the same step. A plant
  /// whose outputs come from its state (Drake's "no direct feedthrough") returns false, so
  /// the scheduler may run its consumers before it within a rate group and run it after
  /// its producers: sensors read x(t_k), control computes u(t_k), the plant integrates.
  virtual bool direct_feedthrough() const { return true; }
  /// Human-readable events raised since the last call (impacts, depletion), drained by
  /// the run loop into the run summary.
  virtual void drain_events(std::vector<std::string>&) {}
  /// Named end-of-run figures for the run summary (energy used, minimum voltage, ...).
  virtual void report_metrics(std::vector<std::pair<std::string, double>>&) const {}
  /// For modules that fly a mission (the FMS): whether it finished and, if not, why (e.g.
  /// "in state 'corner_ne' when the run ended"). nullopt: this module flies no mission.
  struct MissionOutcome {
    bool complete = false;
    std::string detail;
  };
  virtual std::optional<MissionOutcome> mission_outcome() const { return std::nullopt; }

  /// Non-null once the module has asked to end the run (a crash the scenario treats as
  /// final, a mission that is done): the run loop stops after the current tick and
  /// records the reason in the summary. The run still counts as completed.
  const std::string* stop_request() const { return stop_requested_ ? &stop_reason_ : nullptr; }

  const std::vector<std::unique_ptr<InputBase>>& inputs() const { return inputs_; }
  const std::vector<std::unique_ptr<OutputBase>>& outputs() const { return outputs_; }
  InputBase* find_input(std::string_view port) const;
  OutputBase* find_output(std::string_view port) const;
  /// A declared parameter: its metadata and where the module stores it. The metadata is
  /// interned for the process (declare_parameter), so the modules of a fleet share one copy.
  struct DeclaredParameter {
    const ParameterSpec* spec;
    ScalarType type;
    void* data;
  };
  /// In declaration order.
  const std::vector<DeclaredParameter>& parameters() const { return parameters_; }

  /// Registers ports, parameters and exposed states under `<name>.`.
  void register_variables(Registry& reg);

 protected:
  template <class T>
  Output<T>& declare_output(std::string port, std::string unit, std::string description) {
    auto out = std::make_unique<Output<T>>(*this, std::move(port), std::move(unit),
                                           std::move(description));
    Output<T>& ref = *out;
    outputs_.push_back(std::move(out));
    return ref;
  }
  template <class T>
  Input<T>& declare_input(std::string port, std::string unit, std::string description,
                          T fallback = initial_value<T>()) {
    auto in = std::make_unique<Input<T>>(std::move(port), std::move(unit),
                                         std::move(description), std::move(fallback));
    Input<T>& ref = *in;
    inputs_.push_back(std::move(in));
    return ref;
  }
  /// A numeric parameter stored in the module (usually a field of its params struct). The
  /// spec is interned in a process-wide pool (one copy per distinct declaration, kept until
  /// exit), so a thousand vehicles declaring the same gains keep one set of strings.
  void declare_parameter(ParameterSpec spec, double* storage);
  void declare_parameter(ParameterSpec spec, int* storage);
  void declare_parameter(ParameterSpec spec, bool* storage);
  /// Extra variables (internal states worth logging) are registered here by subclasses.
  virtual void register_states(Registry&, const std::string& /*prefix*/) {}
  /// Called after a registry write to a kReconfigure parameter during the run (between
  /// ticks, never concurrently with step): recompute what depends on it (reference
  /// models, PID internals). `name_relative_to_module` is the declared name, e.g.
  /// "gains.roll.kp". To refuse the value, throw InputError before changing anything: the
  /// registry then restores the old value.
  virtual void on_parameter_written([[maybe_unused]] std::string_view name_relative_to_module) {}
  /// Asks the run loop to end the run after this tick (see stop_request). Call it from
  /// step(); the first reason is kept. Allocates once, when first called.
  void request_stop(std::string reason) {
    if (stop_requested_) return;
    stop_reason_ = std::move(reason);
    stop_requested_ = true;
  }

 private:
  /// Variable::on_written of kReconfigure parameters: forwards to on_parameter_written.
  static void dispatch_parameter_written(const void* module, std::string_view path);
  std::string name_;
  bool stop_requested_ = false;
  std::string stop_reason_;
  std::vector<std::unique_ptr<InputBase>> inputs_;
  std::vector<std::unique_ptr<OutputBase>> outputs_;
  std::vector<DeclaredParameter> parameters_;
};

}  // namespace canyon::runtime
