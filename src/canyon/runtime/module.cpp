#include "canyon/runtime/module.hpp"

#include <bit>
#include <cmath>
#include <functional>
#include <mutex>
#include <unordered_set>

namespace canyon::runtime {

namespace {

struct ParameterSpecHash {
  std::size_t operator()(const ParameterSpec& s) const {
    const std::hash<std::string> h;
    std::size_t out = h(s.name);
    for (const std::size_t part : {h(s.unit), h(s.description), std::hash<std::uint64_t>()(std::bit_cast<std::uint64_t>(s.min)),
                                   std::hash<std::uint64_t>()(std::bit_cast<std::uint64_t>(s.max)),
                                   static_cast<std::size_t>(s.update)}) {
      out ^= part + 0x9e3779b97f4a7c15ULL + (out << 6) + (out >> 2);
    }
    return out;
  }
};
struct ParameterSpecEq {
  bool operator()(const ParameterSpec& a, const ParameterSpec& b) const {
    return a.name == b.name && a.unit == b.unit && a.description == b.description &&
           std::bit_cast<std::uint64_t>(a.min) == std::bit_cast<std::uint64_t>(b.min) &&
           std::bit_cast<std::uint64_t>(a.max) == std::bit_cast<std::uint64_t>(b.max) && a.update == b.update;
  }
};

/// The process-wide pool of parameter declarations (node-based: addresses are stable).
/// Modules may be built on several threads (Monte Carlo), hence the lock.
const ParameterSpec* intern_parameter_spec(ParameterSpec spec) {
  static std::mutex mutex;
  static std::unordered_set<ParameterSpec, ParameterSpecHash, ParameterSpecEq> pool;
  const std::lock_guard<std::mutex> lock(mutex);
  return &*pool.insert(std::move(spec)).first;
}

}  // namespace

InputBase* Module::find_input(std::string_view port) const {
  for (const auto& in : inputs_) {
    if (in->name() == port) return in.get();
  }
  return nullptr;
}

OutputBase* Module::find_output(std::string_view port) const {
  for (const auto& out : outputs_) {
    if (out->name() == port) return out.get();
  }
  return nullptr;
}

void Module::declare_parameter(ParameterSpec spec, double* storage) {
  if (!std::isfinite(*storage) || *storage < spec.min || *storage > spec.max) {
    throw InputError("module '" + name_ + "': parameter '" + spec.name + "' = " +
                     std::to_string(*storage) + " is outside [" + std::to_string(spec.min) +
                     ", " + std::to_string(spec.max) + "]");
  }
  parameters_.push_back({intern_parameter_spec(std::move(spec)), ScalarType::kDouble, storage});
}

void Module::declare_parameter(ParameterSpec spec, int* storage) {
  parameters_.push_back({intern_parameter_spec(std::move(spec)), ScalarType::kInt, storage});
}

void Module::declare_parameter(ParameterSpec spec, bool* storage) {
  parameters_.push_back({intern_parameter_spec(std::move(spec)), ScalarType::kBool, storage});
}

void Module::dispatch_parameter_written(const void* module, std::string_view path) {
  // The registry holds owners as const void*; the hook is the module's own mutation,
  // made between ticks (registry.hpp thread rule).
  auto* m = const_cast<Module*>(static_cast<const Module*>(module));
  const std::string_view relative =
      path.size() > m->name_.size() && path.substr(0, m->name_.size()) == m->name_ && path[m->name_.size()] == '.'
          ? path.substr(m->name_.size() + 1)
          : path;
  m->on_parameter_written(relative);
}

void Module::register_variables(Registry& reg) {
  reg.set_owner(this);
  const std::string prefix = name_ + ".";
  for (const DeclaredParameter& p : parameters_) {
    const ParameterSpec& spec = *p.spec;
    reg.add(prefix + spec.name, p.type, VariableKind::kParameter, spec.unit, spec.description,
            /*writable=*/true, p.data, spec.min, spec.max, spec.update,
            spec.update == ParameterUpdate::kReconfigure ? &Module::dispatch_parameter_written : nullptr);
  }
  for (const auto& in : inputs_) in->register_fields(reg, prefix + in->name());
  for (const auto& out : outputs_) out->register_fields(reg, prefix + out->name());
  register_states(reg, name_);
  reg.set_owner(nullptr);
}

}  // namespace canyon::runtime
