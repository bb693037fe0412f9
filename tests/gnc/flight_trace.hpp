#pragma once
/// Shared by the flight tests: run a scenario (file or inline YAML) to its end and sample
/// named registry variables every few base ticks.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "canyon/runtime/module_factory.hpp"
#include "canyon/sim/simulation.hpp"

namespace canyon::flight_test {

struct Trace {
  std::vector<double> t;
  std::vector<std::vector<double>> columns;
};

inline runtime::ModuleFactory& factory() {
  static runtime::ModuleFactory f = [] {
    runtime::ModuleFactory made;
    sim::register_builtin_modules(made);
    return made;
  }();
  return f;
}

/// `scenario` is a file path, or inline YAML when it contains a newline.
inline std::unique_ptr<sim::Simulation> build(const std::string& scenario, sim::RunOptions options = {}) {
  if (!options.out_dir) options.write_outputs = false;
  if (scenario.find('\n') != std::string::npos) {
    return sim::Simulation::from_string(scenario, "scenarios/inline_flight.yaml", options, factory());
  }
  return sim::Simulation::from_file(scenario, options, factory());
}

/// Runs to the end, sampling `variables` every `every_ticks` base ticks.
inline Trace fly(const std::string& scenario, const std::vector<std::string>& variables, int every_ticks = 10) {
  auto s = build(scenario);
  std::vector<const runtime::Variable*> vars;
  for (const auto& v : variables) {
    vars.push_back(s->scheduler().registry().find(v));
    EXPECT_NE(vars.back(), nullptr) << v;
    if (vars.back() == nullptr) return {};
  }
  Trace tr;
  tr.columns.resize(vars.size());
  while (s->scheduler().tick() < s->end_tick()) {
    s->step();
    if (s->scheduler().tick() % every_ticks == 0) {
      tr.t.push_back(s->scheduler().time_s());
      for (std::size_t i = 0; i < vars.size(); ++i) tr.columns[i].push_back(vars[i]->read());
    }
  }
  s->finish(sim::RunStatus::kCompleted);
  return tr;
}

/// First time after `from` when |y - target| stays within `band` to the end.
inline double settling_time(const Trace& tr, const std::vector<double>& y, double target, double band, double from) {
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (tr.t[i] < from) continue;
    bool inside = true;
    for (std::size_t j = i; j < y.size() && inside; ++j) inside = std::abs(y[j] - target) <= band;
    if (inside) return tr.t[i] - from;
  }
  return 1e9;
}

/// Aircraft heading in degrees, wrapped to (-180, 180].
inline std::vector<double> heading_deg(const std::vector<double>& rad) {
  std::vector<double> deg;
  deg.reserve(rad.size());
  for (double h : rad) {
    const double d = h * 180.0 / M_PI;
    deg.push_back(d > 180.0 ? d - 360.0 : d);
  }
  return deg;
}

/// The shipped scenario on the truth facade (fragments/truth_navigation.yaml): the FCS, and
/// the FMS when `with_fms`, read sensors1.sensors; the EKF still runs open loop.
inline std::string on_truth(const std::string& file, bool with_fms) {
  std::string yaml = "include: [" + file + "]\nvehicles:\n  uav1:\n    connections:\n      fcs.sensors: sensors.sensors\n";
  if (with_fms) yaml += "      fms.sensors: sensors.sensors\n";
  return yaml;
}

}  // namespace canyon::flight_test
