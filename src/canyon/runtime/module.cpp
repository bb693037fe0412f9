#include "canyon/runtime/module.hpp"

#include <cmath>

namespace canyon::runtime {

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
  parameter_specs_.push_back(std::move(spec));
  parameter_slots_.push_back({ScalarType::kDouble, storage});
}

void Module::declare_parameter(ParameterSpec spec, int* storage) {
  parameter_specs_.push_back(std::move(spec));
  parameter_slots_.push_back({ScalarType::kInt, storage});
}

void Module::declare_parameter(ParameterSpec spec, bool* storage) {
  parameter_specs_.push_back(std::move(spec));
  parameter_slots_.push_back({ScalarType::kBool, storage});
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
  for (std::size_t i = 0; i < parameter_specs_.size(); ++i) {
    const ParameterSpec& spec = parameter_specs_[i];
    reg.add(prefix + spec.name, parameter_slots_[i].type, VariableKind::kParameter, spec.unit, spec.description,
            /*writable=*/true, parameter_slots_[i].data, spec.min, spec.max, spec.update,
            spec.update == ParameterUpdate::kReconfigure ? &Module::dispatch_parameter_written : nullptr);
  }
  for (const auto& in : inputs_) in->register_fields(reg, prefix + in->name());
  for (const auto& out : outputs_) out->register_fields(reg, prefix + out->name());
  register_states(reg, name_);
  reg.set_owner(nullptr);
}

}  // namespace canyon::runtime
