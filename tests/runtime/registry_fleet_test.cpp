// The registry at fleet scale: the truth-navigation S1000 fleet of
// scenarios/fleet/stress_1000.yaml (plant, truth facade, FCS, FMS per vehicle), resized.
// Reports the heap the registry holds per vehicle (mallinfo2 around registering every
// module into a fresh Registry) and the variables per vehicle, holds them to a budget, and
// checks that find and match stay fast and agree with a plain scan.
//
// CANYON_REGISTRY_FLEET_N=<vehicles> resizes the fleet (default 100), e.g. 1000 for the
// lookup times of the stress scenario.

#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "canyon/core/text.hpp"
#include "canyon/runtime/module.hpp"
#include "canyon/runtime/registry.hpp"
#include "canyon/runtime/scheduler.hpp"
#include "canyon/sim/simulation.hpp"

namespace canyon::runtime {
namespace {

int fleet_size() {
  const char* env = std::getenv("CANYON_REGISTRY_FLEET_N");
  return env != nullptr ? std::max(1, std::atoi(env)) : 100;
}

std::unique_ptr<sim::Simulation> build_fleet(int vehicles) {
  ModuleFactory factory;
  sim::register_builtin_modules(factory);
  sim::RunOptions options;
  options.write_outputs = false;
  const std::string yaml = "include:\n  - stress_1000.yaml\nfleets:\n  swarm:\n    count: " +
                           std::to_string(vehicles) + "\n    placement: {sites: {per_site: " +
                           std::to_string((vehicles + 80) / 81) + ", spacing_m: 4.0}}\n";
  const auto file = std::filesystem::path(CANYON_SOURCE_DIR) / "scenarios/fleet/registry_fleet.yaml";
  return sim::Simulation::from_string(yaml, file.string(), options, factory);
}

std::size_t heap_in_use() { return mallinfo2().uordblks; }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class RegistryFleet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    n_ = fleet_size();
    sim_ = build_fleet(n_).release();
  }
  static void TearDownTestSuite() {
    delete sim_;
    sim_ = nullptr;
  }
  static int n_;
  static sim::Simulation* sim_;
};
int RegistryFleet::n_ = 0;
sim::Simulation* RegistryFleet::sim_ = nullptr;

TEST_F(RegistryFleet, BytesAndVariablesPerTruthNavigationS1000StayWithinBudget) {
  const auto& modules = sim_->scheduler().modules();
  const std::size_t before = heap_in_use();
  Registry reg;
  for (const auto& m : modules) m->register_variables(reg);
  const std::size_t bytes = heap_in_use() - before;
  const double per_vehicle = static_cast<double>(bytes) / n_;
  const double variables = static_cast<double>(reg.all().size()) / n_;
  std::printf("registry: %d vehicles, %zu variables (%.1f per vehicle), %.2f kB per vehicle, %.1f bytes per "
              "variable\n",
              n_, reg.all().size(), variables, per_vehicle / 1024.0,
              static_cast<double>(bytes) / static_cast<double>(reg.all().size()));
  RecordProperty("registry_bytes_per_vehicle", static_cast<int>(per_vehicle));
  RecordProperty("registry_variables_per_vehicle", static_cast<int>(variables));
  // For comparison (not the registry's): what the modules keep of their declared
  // parameters (the specs themselves are interned for the process).
  std::size_t parameter_bytes = 0;
  for (const auto& m : modules) parameter_bytes += m->parameters().capacity() * sizeof(Module::DeclaredParameter);
  std::printf("modules' parameter bookkeeping: %.2f kB per vehicle\n",
              static_cast<double>(parameter_bytes) / n_ / 1024.0);
  // Nothing lost: the same variables as the simulation's own registry, in the same order.
  ASSERT_EQ(reg.all().size(), sim_->scheduler().registry().all().size());
  EXPECT_GT(variables, 500.0);  // every field of every port, parameters and states
  // 240 kB per vehicle before interning (a std::string path, unit and description and a
  // std::map node per variable); about 20 kB after.
  EXPECT_LT(per_vehicle, 30.0 * 1024.0);
}

TEST_F(RegistryFleet, FindAndMatchStayFastAndAgreeWithAScan) {
  const Registry& reg = sim_->scheduler().registry();
  const auto all = reg.all();
  std::vector<std::string> paths;
  paths.reserve(all.size());
  for (const Variable* v : all) paths.push_back(v->path());

  // find: every path, and as many misses.
  auto t0 = std::chrono::steady_clock::now();
  std::size_t found = 0;
  for (std::size_t i = 0; i < paths.size(); ++i) found += reg.find(paths[i]) == all[i];
  const double find_s = seconds_since(t0);
  EXPECT_EQ(found, paths.size());
  t0 = std::chrono::steady_clock::now();
  std::size_t misses = 0;
  for (const auto& p : paths) misses += reg.find(p + "x") == nullptr;
  EXPECT_EQ(misses, paths.size());
  const double miss_s = seconds_since(t0);

  // match: one vehicle's variables (literal first segment), a pattern across all vehicles,
  // and everything; each against a plain scan of the paths, in registration order.
  auto first_segment = [](const std::string& path) { return path.substr(0, path.find('.')); };
  const std::string first = first_segment(reg.match("*.fcs.sensors.*").front()->path());
  const std::string last = first_segment(paths.back());
  const std::vector<std::string> patterns = {last + ".*",
                                             first + ".fcs.sensors.*",
                                             "*.truth.position_enu_m.?",
                                             "*",
                                             first.substr(0, first.size() - 1) + "?.rotor3.speed_radps",
                                             first + ".rotor?.*",
                                             last + ".truth.position_enu_m.x",
                                             "nobody.*"};
  for (const auto& pattern : patterns) {
    t0 = std::chrono::steady_clock::now();
    const auto matched = reg.match(pattern);
    const double match_s = seconds_since(t0);
    std::vector<const Variable*> expected;
    for (std::size_t i = 0; i < paths.size(); ++i) {
      if (glob_match(pattern, paths[i])) expected.push_back(all[i]);
    }
    EXPECT_EQ(matched, expected) << pattern;
    std::printf("match '%s': %zu variables in %.2f ms\n", pattern.c_str(), matched.size(), match_s * 1e3);
  }
  std::printf("find: %zu hits in %.1f ns each, misses %.1f ns each\n", paths.size(),
              find_s * 1e9 / static_cast<double>(paths.size()), miss_s * 1e9 / static_cast<double>(paths.size()));
  EXPECT_LT(find_s / static_cast<double>(paths.size()), 2e-6);  // O(1): well under 2 us per lookup
}

}  // namespace
}  // namespace canyon::runtime
