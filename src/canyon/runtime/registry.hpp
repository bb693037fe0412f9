#pragma once
/// The variable registry: every parameter, input, output and exposed state variable of
/// every module, by dotted path. It is the paper's "named variables" (Reflection, seed
/// §III): tools (CLI `--set`, logs, GCS, Python) reach variables through it; the step loop
/// does not (ports are typed pointers).
///
/// Thread rule: `write` (and the module hook it may call) runs only between scheduler
/// ticks, on the thread that steps the scheduler (a test, the run loop, a tool at a
/// pause), never while a tick's modules run. Reads of `Variable::read` are safe there too.

#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "canyon/runtime/fields.hpp"

namespace canyon::runtime {

enum class VariableKind : std::uint8_t { kParameter, kInput, kOutput, kState };

/// When a parameter's new value reaches its module, once the run has started
/// (`Registry::begin_run`). Before it, every writable variable is simply stored.
enum class ParameterUpdate : std::uint8_t {
  kInitOnly,     ///< read at initialise; a write after it is refused (InputError naming the variable)
  kLive,         ///< the module reads the storage in place every step; a write takes effect next step
  kReconfigure,  ///< after the write, Module::on_parameter_written(name) is called (between ticks)
};

std::string_view to_string(VariableKind kind);
std::string_view to_string(ScalarType type);

/// One scalar variable. `data` points at the live value owned by a module.
struct Variable {
  std::string path;
  ScalarType type = ScalarType::kDouble;
  VariableKind kind = VariableKind::kOutput;
  std::string unit;
  std::string description;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool writable = false;  ///< parameters, unconnected inputs and settable states
  void* data = nullptr;
  const void* owner = nullptr;  ///< the module that registered it (runtime::Module*)
  /// What a write during the run does. Inputs and states are read in place (kLive);
  /// parameters carry their module's declaration (ParameterSpec::update). (Last, with
  /// on_written, so positional initializers of the fields above keep working.)
  ParameterUpdate update = ParameterUpdate::kLive;
  /// kReconfigure: called with (owner, path) after a write during the run. A plain
  /// function pointer, not std::function: fleets register many variables.
  void (*on_written)(const void* owner, std::string_view path) = nullptr;

  double read() const;
};

/// Owns the variable table. Not thread-safe for writes; reads of `Variable::read` are safe
/// between scheduler ticks.
class Registry {
 public:
  /// Adds a variable; a duplicate path is an InternalError (two modules with one name are
  /// rejected earlier, as an InputError, by the scheduler builder).
  const Variable& add(Variable v);
  /// Variables added from now on are stamped with this owner (set by Module).
  void set_owner(const void* owner) { owner_ = owner; }

  /// Registers every scalar field of `value` under `path` (see Fields<T>).
  template <class T>
  void add_fields(const std::string& path, T& value, VariableKind kind, std::string_view unit,
                  std::string_view description, bool writable);

  const Variable* find(std::string_view path) const;
  /// Variables whose path matches a glob pattern (`*` matches any run of characters,
  /// `?` one character), in registration order.
  std::vector<const Variable*> match(std::string_view pattern) const;
  const std::vector<std::unique_ptr<Variable>>& all() const { return ordered_; }

  /// Writes a value by path. Throws InputError when the path is unknown (with a
  /// suggestion), not writable, out of range, not finite, or not representable (an int
  /// or bool given a fractional value). Once the run has started, a kInitOnly parameter
  /// is refused and a kReconfigure one calls its module's hook after the store (if the
  /// hook throws, the old value is restored and the error passed on). Between ticks only.
  void write(std::string_view path, double value);
  /// Marks the start of the run (end of Scheduler::initialize): from now on writes follow
  /// each variable's ParameterUpdate.
  void begin_run() { running_ = true; }
  bool running() const { return running_; }
  /// Closest registered paths to `path` (edit distance), for error messages.
  std::string suggest(std::string_view path) const;

 private:
  std::vector<std::unique_ptr<Variable>> ordered_;
  std::map<std::string, Variable*, std::less<>> by_path_;
  const void* owner_ = nullptr;
  bool running_ = false;
};

namespace detail {
class RegistryVisitor final : public FieldVisitor {
 public:
  RegistryVisitor(Registry& reg, std::string base, VariableKind kind, std::string_view description,
                  bool writable)
      : reg_(reg), prefix_{std::move(base)}, kind_(kind), description_(description),
        writable_(writable) {}
  void scalar(std::string_view name, ScalarType type, void* data, std::string_view unit) override;
  void push(std::string_view name) override;
  void pop() override;

 private:
  std::string join(std::string_view name) const;
  Registry& reg_;
  std::vector<std::string> prefix_;
  VariableKind kind_;
  std::string_view description_;
  bool writable_;
};
}  // namespace detail

template <class T>
void Registry::add_fields(const std::string& path, T& value, VariableKind kind,
                          std::string_view unit, std::string_view description, bool writable) {
  detail::RegistryVisitor visitor(*this, path, kind, description, writable);
  Fields<T>::visit(value, visitor, unit);
}

}  // namespace canyon::runtime
