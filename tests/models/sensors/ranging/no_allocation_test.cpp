// The ranging modules' steps run in the rate-group loop and must not allocate after
// initialisation (file export excepted: it is off here). This executable interposes
// glibc's malloc family with counting wrappers (tests/support/heap_counter.cpp).

#include <gtest/gtest.h>

#include "../../../support/heap_counter.hpp"

#include <vector>

#include "canyon/config/config_tree.hpp"
#include "canyon/models/sensors/ranging/ranging_modules.hpp"
#include "canyon/models/world/obstacles.hpp"
#include "canyon/runtime/registry.hpp"
#include "ranging_test_support.hpp"

namespace canyon::models::ranging {
namespace {

TEST(RangingNoAllocation, CounterSeesTheHeap) {
  const long before = canyon::test::heap_calls();
  { std::vector<int> v(100); v[0] = 1; }
  EXPECT_GT(canyon::test::heap_calls(), before);
}

template <class M, class... Extra>
long allocations_over_steps(const std::string& yaml, std::shared_ptr<world::World> w, double dt,
                            int steps, Extra... extra) {
  const config::Node root = config::parse_string(yaml, "inline_params.yaml");
  config::MapReader params(root);
  runtime::Resources resources;
  resources.put("world", w);
  runtime::ModuleSpec spec{"sensor", params, CANYON_SOURCE_DIR, {CANYON_SOURCE_DIR}, &resources};
  M module(spec, extra...);
  params.finish();
  runtime::Registry reg;
  module.register_variables(reg);
  module.initialize({dt, 99, &reg, {}});
  double* x = static_cast<double*>(reg.find("sensor.truth.position_enu_m.x")->data());
  double* z = static_cast<double*>(reg.find("sensor.truth.position_enu_m.z")->data());
  *z = 15.0;
  module.step({0, 0.0, dt});  // the first step may settle lazily-built state
  const long before = canyon::test::heap_calls();
  for (int k = 1; k <= steps; ++k) {
    *x = 2.0 * k * dt;  // flying east through the city
    module.step({k, k * dt, dt});
  }
  return canyon::test::heap_calls() - before;
}

std::shared_ptr<world::World> city() {
  world::WorldBuilder b(test::kOrigin);
  test::add_box_building(b, 10.0, -20.0, 30.0, 20.0, 25.0);
  b.add_objects(world::make_power_line({.pole_bases_m = {{-40, 15, 0}, {40, 15, 0}}}));
  const world::ActorId car = b.add_actor("car", world::make_box({Vec3(-2, -1, 0), Vec3(2, 1, 1.5)}));
  auto w = test::share(b.build());
  const world::ActorPose pose{car, Vec3(0.0, -8.0, 0.0), Quat::Identity()};
  w->update_actors(std::span<const world::ActorPose>(&pose, 1));
  return w;
}

TEST(RangingNoAllocation, LidarStepDoesNotAllocate) {
  EXPECT_EQ(allocations_over_steps<LidarModule>(
                "{preset: velodyne_vlp16, dropout_probability: 0.02, max_incidence_deg: 85}", city(), 0.01, 250),
            0);
  EXPECT_EQ(allocations_over_steps<LidarModule>("{preset: velodyne_hdl32e, publish: step}", city(), 0.02, 60), 0);
}

TEST(RangingNoAllocation, SonarRangefinderAndCameraStepsDoNotAllocate) {
  EXPECT_EQ(allocations_over_steps<RangeSensorModule>("{half_angle_deg: 20, rings: 6, direction_body: [0, 0, -1]}",
                                                      city(), 0.05, 50, RangeSensorModule::Kind::kSonar),
            0);
  EXPECT_EQ(allocations_over_steps<RangeSensorModule>("{range_sigma_m: 0.05}", city(), 0.05, 50,
                                                      RangeSensorModule::Kind::kRangefinder),
            0);
  EXPECT_EQ(allocations_over_steps<CameraModule>("{width: 80, height: 60, write_every_n_frames: 0}", city(), 0.1, 10),
            0);
}

}  // namespace
}  // namespace canyon::models::ranging
