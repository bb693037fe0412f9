#include "canyon/runtime/registry.hpp"

#include <cmath>
#include <limits>

#include "canyon/core/error.hpp"
#include "canyon/core/text.hpp"

namespace canyon::runtime {

std::string_view to_string(VariableKind kind) {
  switch (kind) {
    case VariableKind::kParameter: return "parameter";
    case VariableKind::kInput: return "input";
    case VariableKind::kOutput: return "output";
    case VariableKind::kState: return "state";
  }
  return "?";
}

std::string_view to_string(ScalarType type) {
  switch (type) {
    case ScalarType::kDouble: return "double";
    case ScalarType::kInt: return "int";
    case ScalarType::kBool: return "bool";
  }
  return "?";
}

double Variable::read() const {
  switch (type) {
    case ScalarType::kDouble: return *static_cast<const double*>(data);
    case ScalarType::kInt: return static_cast<double>(*static_cast<const int*>(data));
    case ScalarType::kBool: return *static_cast<const bool*>(data) ? 1.0 : 0.0;
  }
  return 0.0;
}

const Variable& Registry::add(Variable v) {
  if (by_path_.count(v.path) != 0) {
    throw InternalError("registry: variable '" + v.path + "' registered twice");
  }
  if (v.owner == nullptr) v.owner = owner_;
  ordered_.push_back(std::make_unique<Variable>(std::move(v)));
  Variable* stored = ordered_.back().get();
  by_path_.emplace(stored->path, stored);
  return *stored;
}

const Variable* Registry::find(std::string_view path) const {
  const auto it = by_path_.find(path);
  return it == by_path_.end() ? nullptr : it->second;
}

std::vector<const Variable*> Registry::match(std::string_view pattern) const {
  std::vector<const Variable*> out;
  for (const auto& v : ordered_) {
    if (glob_match(pattern, v->path)) out.push_back(v.get());
  }
  return out;
}

std::string Registry::suggest(std::string_view path) const {
  std::vector<std::string> paths;
  paths.reserve(ordered_.size());
  for (const auto& v : ordered_) paths.push_back(v->path);
  return closest_match(path, paths);
}

namespace {

/// Stores `value` (already range-checked) in the variable's own representation.
void store(const Variable& v, double value) {
  switch (v.type) {
    case ScalarType::kDouble: *static_cast<double*>(v.data) = value; break;
    case ScalarType::kInt: *static_cast<int*>(v.data) = static_cast<int>(value); break;
    case ScalarType::kBool: *static_cast<bool*>(v.data) = value != 0.0; break;
  }
}

}  // namespace

void Registry::write(std::string_view path, double value) {
  const Variable* found = find(path);
  if (found == nullptr) {
    const std::string hint = suggest(path);
    throw InputError("unknown variable '" + std::string(path) + "'" +
                     (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
  }
  const Variable& v = *found;
  if (!v.writable) {
    throw InputError("variable '" + v.path + "' is a " + std::string(to_string(v.kind)) +
                     " computed by its module and cannot be set");
  }
  if (running_ && v.update == ParameterUpdate::kInitOnly) {
    throw InputError("parameter '" + v.path +
                     "' is read only at initialisation and cannot change during the run; "
                     "set it before the run (--set " + v.path + "=... or the scenario's set:)");
  }
  if (!std::isfinite(value)) {
    throw InputError("variable '" + v.path + "': value must be finite");
  }
  if (value < v.min || value > v.max) {
    throw InputError("variable '" + v.path + "': " + std::to_string(value) +
                     " is outside its range [" + std::to_string(v.min) + ", " +
                     std::to_string(v.max) + "]" + (v.unit.empty() ? "" : " " + v.unit));
  }
  switch (v.type) {
    case ScalarType::kDouble: break;
    case ScalarType::kInt:
      if (value != std::floor(value) || value < static_cast<double>(std::numeric_limits<int>::min()) ||
          value > static_cast<double>(std::numeric_limits<int>::max())) {
        throw InputError("variable '" + v.path + "' is an integer (" + std::to_string(value) + " is not)");
      }
      break;
    case ScalarType::kBool:
      if (value != 0.0 && value != 1.0) {
        throw InputError("variable '" + v.path + "' is a boolean (0 or 1, true or false)");
      }
      break;
  }
  const double previous = v.read();
  store(v, value);
  if (running_ && v.update == ParameterUpdate::kReconfigure && v.on_written != nullptr) {
    try {
      v.on_written(v.owner, v.path);
    } catch (...) {
      store(v, previous);  // the module refused the value: keep what it runs with
      throw;
    }
  }
}

namespace detail {

std::string RegistryVisitor::join(std::string_view name) const {
  std::string out;
  for (const auto& p : prefix_) {
    if (p.empty()) continue;
    if (!out.empty() && p.front() != '[') out += '.';
    out += p;
  }
  if (!name.empty()) {
    if (!out.empty() && name.front() != '[') out += '.';
    out += name;
  }
  return out;
}

void RegistryVisitor::scalar(std::string_view name, ScalarType type, void* data,
                             std::string_view unit) {
  Variable v;
  v.path = join(name);
  v.type = type;
  v.kind = kind_;
  v.unit = std::string(unit);
  v.description = std::string(description_);
  v.writable = writable_;
  v.data = data;
  reg_.add(std::move(v));
}

void RegistryVisitor::push(std::string_view name) { prefix_.emplace_back(name); }
void RegistryVisitor::pop() { prefix_.pop_back(); }

}  // namespace detail
}  // namespace canyon::runtime
