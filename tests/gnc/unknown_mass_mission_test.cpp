// The default mission (scenarios/default.yaml: FMS + FCS on the INS/GNSS estimate through the
// default city) with a mass the flight software does not know: 4 kg of payload set on the
// plant only (11.4 kg, just past DJI's 11 kg maximum take-off mass), and a 2 kg payload
// dropped mid-flight. The FCS learns its hover thrust in flight; the mission must reach
// `done` and land in the park. The oracle is the mission outcome and where the vehicle
// stops, not a tuned trajectory; the negative control is the same run cut short, which the
// summary must report as not complete.

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "flight_trace.hpp"

namespace canyon {
namespace {

struct Outcome {
  bool complete = false;
  double x = 0.0, y = 0.0, z = 0.0;
  double payload_kg = 0.0;
  std::string detail;
};

Outcome fly_default(const std::vector<std::string>& sets, std::optional<double> duration_s = std::nullopt) {
  sim::RunOptions o;
  o.sets = sets;
  o.duration_s = duration_s;
  auto s = flight_test::build("scenarios/default.yaml", o);
  EXPECT_EQ(s->run(), sim::RunStatus::kCompleted);
  const auto& reg = s->scheduler().registry();
  Outcome out;
  const auto missions = s->mission_summary();
  out.complete = missions.missions == 1 && missions.complete == 1;
  if (!missions.incomplete.empty()) out.detail = missions.incomplete.front();
  out.x = reg.find("uav1.truth.position_enu_m.x")->read();
  out.y = reg.find("uav1.truth.position_enu_m.y")->read();
  out.z = reg.find("uav1.truth.position_enu_m.z")->read();
  out.payload_kg = reg.find("uav1.payload_kg")->read();
  return out;
}

// The park's take-off point is (-55, -165); landing within 6 m of it on the estimate (the
// GNSS error budget of the shipped scenarios) is "back in the park" (block b3_2 is 90 m wide).
void expect_landed_in_the_park(const Outcome& o) {
  EXPECT_TRUE(o.complete) << o.detail;
  EXPECT_LT(std::hypot(o.x + 55.0, o.y + 165.0), 6.0) << o.x << ", " << o.y;
  EXPECT_LT(o.z, 0.6);  // standing on the skids
}

TEST(UnknownMassMission, FourKilogramsOnThePlantOnlyStillFliesTheDefaultMission) {
  const Outcome o = fly_default({"uav1.payload_kg=4"});
  expect_landed_in_the_park(o);
  EXPECT_DOUBLE_EQ(o.payload_kg, 4.0);
}

TEST(UnknownMassMission, TwoKilogramsDroppedMidFlightStillFliesTheDefaultMission) {
  // Dropped at 60 s, on the block's east side, in cruise.
  const Outcome o = fly_default({"vehicles.uav1.modules.self.params.payload_drop={time_s: 60.0, mass_kg: 2.0}",
                                 "uav1.payload_kg=2"});
  expect_landed_in_the_park(o);
  EXPECT_DOUBLE_EQ(o.payload_kg, 0.0);  // nothing left on board
}

TEST(UnknownMassMission, NegativeControlAMissionCutShortIsNotComplete) {
  const Outcome o = fly_default({"uav1.payload_kg=4"}, 60.0);
  EXPECT_FALSE(o.complete);
  EXPECT_NE(o.detail.find("uav1.fms: mission 'city_block_loop' was in state"), std::string::npos) << o.detail;
  EXPECT_NE(o.detail.find("end time reached"), std::string::npos) << o.detail;
}

}  // namespace
}  // namespace canyon
