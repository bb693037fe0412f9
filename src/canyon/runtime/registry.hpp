#pragma once
/// The variable registry: every parameter, input, output and exposed state variable of
/// every module, by dotted path. It is the paper's "named variables" (Reflection, seed
/// §III): tools (CLI `--set`, logs, GCS, Python) reach variables through it; the step loop
/// does not (ports are typed pointers).
///
/// Thread rule: `write` (and the module hook it may call) runs only between scheduler
/// ticks, on the thread that steps the scheduler (a test, the run loop, a tool at a
/// pause), never while a tick's modules run. Reads of `Variable::read` are safe there too.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <iterator>
#include <limits>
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

/// What `Registry::add` takes: one scalar variable, described in full. The registry keeps
/// it in a compact form (`Variable`), so these strings may be temporaries.
struct VariableSpec {
  std::string path;
  ScalarType type = ScalarType::kDouble;
  VariableKind kind = VariableKind::kOutput;
  std::string unit;
  std::string description;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool writable = false;  ///< parameters, unconnected inputs and settable states
  void* data = nullptr;
  const void* owner = nullptr;  ///< the module that registered it (runtime::Module*); null: the registry's current owner
  /// What a write during the run does. Inputs and states are read in place (kLive);
  /// parameters carry their module's declaration (ParameterSpec::update). (Last, with
  /// on_written, so positional initializers of the fields above keep working.)
  ParameterUpdate update = ParameterUpdate::kLive;
  /// kReconfigure: called with (owner, path) after a write during the run. A plain
  /// function pointer, not std::function: fleets register many variables.
  void (*on_written)(const void* owner, std::string_view path) = nullptr;
};

namespace detail {
/// What variables share: everything but the live value and the first path segment (the
/// vehicle, or the module outside vehicles). Interned by the registry, so the 600 variables
/// of one S1000 are described once for the whole fleet.
struct VariableMeta {
  std::string_view suffix;  ///< the path after its first segment, with the leading '.' ("" if none)
  std::string_view unit;
  std::string_view description;
  double min;
  double max;
  void (*on_written)(const void* owner, std::string_view path);
  ScalarType type;
  VariableKind kind;
  ParameterUpdate update;
  bool writable;
};
/// The first path segment and the owner: one per module (and vehicle) that registers.
struct VariableScope {
  std::string_view prefix;
  const void* owner;
};
}  // namespace detail

/// One registered scalar variable: a view of the live value owned by a module, with its
/// (shared) metadata. Three pointers; stable address for the registry's lifetime.
class Variable {
 public:
  /// The dotted path (`uav1.truth.position_enu_m.x`); built on each call.
  std::string path() const;
  /// Appends the path to `out` (no allocation once `out` has grown).
  void append_path(std::string& out) const;
  std::size_t path_size() const { return scope_->prefix.size() + meta_->suffix.size(); }
  /// Whether the path is exactly `p` (no allocation).
  bool path_is(std::string_view p) const;
  ScalarType type() const { return meta_->type; }
  VariableKind kind() const { return meta_->kind; }
  std::string_view unit() const { return meta_->unit; }
  std::string_view description() const { return meta_->description; }
  double min() const { return meta_->min; }
  double max() const { return meta_->max; }
  /// Parameters, unconnected inputs and settable states.
  bool writable() const { return meta_->writable; }
  /// The live value, owned by a module.
  void* data() const { return data_; }
  /// The module that registered it (runtime::Module*), or null.
  const void* owner() const { return scope_->owner; }
  /// What a write during the run does (see ParameterUpdate).
  ParameterUpdate update() const { return meta_->update; }
  /// kReconfigure: called with (owner, path) after a write during the run.
  auto on_written() const { return meta_->on_written; }

  double read() const;

 private:
  friend class Registry;
  Variable(void* data, const detail::VariableMeta* meta, const detail::VariableScope* scope)
      : data_(data), meta_(meta), scope_(scope) {}
  void* data_;
  const detail::VariableMeta* meta_;
  const detail::VariableScope* scope_;
};

/// Owns the variable table. Not thread-safe for writes; reads of `Variable::read` are safe
/// between scheduler ticks.
///
/// Memory: a variable costs its 24-byte `Variable` and a slot of the path index; the rest
/// (path after the first segment, unit, description, range, kind) is interned, so a fleet
/// of identical vehicles pays for it once. Lookups: `find` is a hash lookup (no
/// allocation); `match` visits only the variables under the pattern's first segment when
/// that segment has no wildcard (`uav7.fcs.*`), all of them otherwise.
class Registry {
 public:
  /// Registration order; iterating yields `const Variable*`.
  class VariableList {
   public:
    class iterator {
     public:
      using iterator_category = std::forward_iterator_tag;
      using value_type = const Variable*;
      using difference_type = std::ptrdiff_t;
      using pointer = void;
      using reference = const Variable*;
      iterator() = default;
      explicit iterator(std::deque<Variable>::const_iterator it) : it_(it) {}
      const Variable* operator*() const { return &*it_; }
      iterator& operator++() { ++it_; return *this; }
      iterator operator++(int) { iterator old = *this; ++it_; return old; }
      bool operator==(const iterator& o) const { return it_ == o.it_; }
     private:
      std::deque<Variable>::const_iterator it_;
    };
    explicit VariableList(const std::deque<Variable>& vars) : vars_(&vars) {}
    iterator begin() const { return iterator(vars_->begin()); }
    iterator end() const { return iterator(vars_->end()); }
    std::size_t size() const { return vars_->size(); }
    bool empty() const { return vars_->empty(); }
    const Variable* operator[](std::size_t i) const { return &(*vars_)[i]; }
   private:
    const std::deque<Variable>* vars_;
  };

  Registry();
  ~Registry();
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  /// Adds a variable; a duplicate path is an InternalError (two modules with one name are
  /// rejected earlier, as an InputError, by the scheduler builder).
  const Variable& add(const VariableSpec& v);
  /// The same without building a VariableSpec (strings are copied into the registry's pool).
  const Variable& add(std::string_view path, ScalarType type, VariableKind kind, std::string_view unit,
                      std::string_view description, bool writable, void* data,
                      double min = -std::numeric_limits<double>::infinity(),
                      double max = std::numeric_limits<double>::infinity(),
                      ParameterUpdate update = ParameterUpdate::kLive,
                      void (*on_written)(const void*, std::string_view) = nullptr,
                      const void* owner = nullptr);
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
  VariableList all() const { return VariableList(vars_); }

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
  struct Pools;  // interned strings, metadata and scopes (registry.cpp)
  static std::uint64_t hash_path(std::string_view prefix, std::string_view suffix);
  void index_insert(std::uint32_t index, std::uint64_t hash);
  void grow_index();

  std::deque<Variable> vars_;
  /// Open-addressing hash index of vars_ by path: slot = variable index + 1, 0 = empty.
  std::vector<std::uint32_t> slots_;
  std::unique_ptr<Pools> pools_;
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
