// The wind_field step runs in the rate-group loop and must not allocate after
// initialisation. As in tests/models/vehicle, this executable interposes glibc's malloc
// family with counting wrappers (operator new and Eigen both end in malloc).

#include <gtest/gtest.h>

#include "../../support/heap_counter.hpp"

#include <atomic>
#include <cmath>
#include <cstddef>
#include <vector>

#include "canyon/config/config_tree.hpp"
#include "canyon/models/wind/wind_field.hpp"
#include "canyon/runtime/registry.hpp"

namespace canyon::models {
namespace {

TEST(WindNoAllocation, CounterSeesTheHeap) {
  const long before = canyon::test::heap_calls();
  {
    std::vector<int> v(100);
    v[0] = 1;
  }
  EXPECT_GT(canyon::test::heap_calls(), before);
}

// Every part at once: log-law profile, a time gust and a space gust, Dryden turbulence,
// and the example field file (interpolation, solids), along a path that crosses the
// building, leaves the grid and goes below the ground.
TEST(WindNoAllocation, WindFieldStepDoesNotAllocate) {
  const config::Node root = config::parse_string(R"(
profile: log_law
speed_mps: 4.0
from_deg: 250.0
roughness_length_m: 0.3
gusts:
  - {start_s: 1.0, duration_s: 3.0, amplitude_enu_mps: [3.0, 0.0, 0.0]}
  - {start_s: 2.0, length_m: 20.0, amplitude_enu_mps: [0.0, 0.0, 1.5]}
turbulence: {model: dryden, intensity: moderate}
field_file: data/wind/example_field.vtk
)",
                                                 "inline_params.yaml");
  config::MapReader params(root);
  runtime::ModuleSpec spec{"wind", params, CANYON_SOURCE_DIR, {CANYON_SOURCE_DIR}};
  WindField wind(spec);
  params.finish();
  runtime::Registry reg;
  wind.register_variables(reg);
  wind.initialize({0.01, 1234, nullptr, {}});

  // The unconnected truth input owns its value; write it through the registry's pointers.
  const auto slot = [&](const char* path) { return static_cast<double*>(reg.find(path)->data()); };
  double* x = slot("wind.truth.position_enu_m.x");
  double* y = slot("wind.truth.position_enu_m.y");
  double* z = slot("wind.truth.position_enu_m.z");
  const long before = canyon::test::heap_calls();
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 0.01;
    // Across the grid at 12 m (through the building at x 35..50 m), out of it, then down.
    *x = 5.0 * t;
    *y = 42.0;
    *z = k < 1800 ? 12.0 : -1.0;
    wind.step({k, t, 0.01});
  }
  const long after = canyon::test::heap_calls();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(reg.find("wind.wind_enu_mps.x")->read()));
}

}  // namespace
}  // namespace canyon::models
