// The demo scenario end to end: the S1000 hovering in the street canyon of
// scenarios/sensors/gnss_canyon.yaml, with the receiver in its own 5 Hz rate group.

#include <gtest/gtest.h>

#include <string>

#include "canyon/sim/simulation.hpp"

namespace canyon::sim {
namespace {

struct Final {
  double valid, used, visible, east, north, truth_east, truth_north, hdop;
};

Final fly(const std::vector<std::string>& sets, int workers = 1) {
  runtime::ModuleFactory factory;
  register_builtin_modules(factory);
  RunOptions o;
  o.write_outputs = false;
  o.duration_s = 20.0;
  o.workers = workers;
  o.sets = sets;
  auto sim = Simulation::from_file(
      std::string(CANYON_SOURCE_DIR) + "/scenarios/sensors/gnss_canyon.yaml", o, factory);
  EXPECT_EQ(sim->run(), RunStatus::kCompleted);
  const auto& reg = sim->scheduler().registry();
  const auto read = [&](const char* path) { return reg.find(path)->read(); };
  return {read("uav1.gps.fix.valid"),
          read("uav1.gps.fix.satellites_used"),
          read("uav1.gps.fix.satellites_visible"),
          read("uav1.gps.fix.position_enu_m.x"),
          read("uav1.gps.fix.position_enu_m.y"),
          read("uav1.truth.position_enu_m.x"),
          read("uav1.truth.position_enu_m.y"),
          read("uav1.gps.fix.hdop")};
}

// In the street at 10 m the buildings hide part of the sky; above the roofs (70 m) every
// satellite above the mask is used and the geometry is better. The fix is near the truth
// (the NLOS bias is metres to tens of metres, not hundreds).
TEST(GnssScenario, CanyonHidesSatellitesThatTheRoofsSee) {
  const Final street = fly({});
  const Final roof = fly({"vehicles.uav1.position_enu_m=[0,50,70]",
                          "templates.s1000.modules.panel.params.targets.altitude_m=70"});
  ASSERT_EQ(street.valid, 1.0);
  ASSERT_EQ(roof.valid, 1.0);
  EXPECT_LT(street.used, street.visible);
  EXPECT_EQ(roof.used, roof.visible);
  EXPECT_GT(street.hdop, roof.hdop);
  EXPECT_LT(std::hypot(street.east - street.truth_east, street.north - street.truth_north), 50.0);
  EXPECT_LT(std::hypot(roof.east - roof.truth_east, roof.north - roof.truth_north), 15.0);
}

TEST(GnssScenario, SameSeedSameFixWithAnyWorkerCount) {
  const Final one = fly({}, 1), two = fly({}, 2);
  EXPECT_EQ(one.east, two.east);
  EXPECT_EQ(one.north, two.north);
  EXPECT_EQ(one.used, two.used);
}

}  // namespace
}  // namespace canyon::sim
