// Payload the plant knows, live: a registry write of `payload_kg` during the run reaches
// the dynamics from the next step, and a scheduled `payload_drop` releases mass at its
// time. Oracle: with the rotor thrust held (fixed throttles, rotor speeds in steady
// state, level attitude), Newton gives a_z = T/m - g, so a mass change from m1 to m2
// changes the vertical acceleration by T (1/m2 - 1/m1), T the total thrust the truth
// message reports. Accelerations are finite differences of the truth velocity.

#include <gtest/gtest.h>

#include <numeric>
#include <string>
#include <vector>

#include "../../support/heap_counter.hpp"

#include "canyon/core/error.hpp"
#include "canyon/runtime/registry.hpp"
#include "vehicle_test_util.hpp"

namespace canyon::models {
namespace {

constexpr double kDt = 0.01;
constexpr double kAirframeKg = 6.356;  // data/vehicles/dji_s1000.yaml mass.airframe_kg
constexpr double kFilePayloadKg = 1.0;  // ... mass.payload_kg (at payload_offset_m [0, 0, -0.15])

constexpr const char* kHover = R"(
vehicle_file: data/vehicles/dji_s1000.yaml
initial: {position_enu_m: [0, 0, 50]}
)";

double total_thrust_N(const msg::VehicleTruth& t) {
  return std::accumulate(t.rotor_thrust_N.begin(), t.rotor_thrust_N.end(), 0.0);
}

/// A hovering S1000 plant whose throttles stay at the initial steady state.
struct Hover {
  explicit Hover(const std::string& yaml) : f(yaml, kDt) {
    f.source.commands.value().motor = f.plant->model().steady_throttle(f.plant->state(), Vec3::Zero());
    f.plant->register_variables(reg);
    reg.begin_run();
  }
  /// Steps once; returns the vertical acceleration over the step.
  double step_az() {
    const double vz0 = f.plant->truth().velocity_enu_mps.z();
    f.step();
    return (f.plant->truth().velocity_enu_mps.z() - vz0) / kDt;
  }
  test::PlantFixture f;
  runtime::Registry reg;
};

TEST(PlantPayload, LiveWriteChangesVerticalAccelerationByThrustOverMass) {
  Hover h(kHover);
  for (int k = 0; k < 50; ++k) h.step_az();
  const double az1 = h.step_az();
  const msg::VehicleTruth before = h.f.plant->truth();
  const double thrust = total_thrust_N(before);
  const double m1 = kAirframeKg + kFilePayloadKg, m2 = kAirframeKg + 3.0;

  h.reg.write("uav1.payload_kg", 3.0);
  // The airframe does not jump: the combined CG moves down by the change of the payload
  // pull, 0.15 m x (3 / 9.356 - 1 / 7.356).
  const msg::VehicleTruth& now = h.f.plant->truth();
  EXPECT_NEAR(now.position_enu_m.z() - before.position_enu_m.z(), -0.15 * (3.0 / m2 - 1.0 / m1), 1e-12);
  // Same force on a heavier body (to the density change over those few centimetres).
  EXPECT_NEAR(now.specific_force_flu_mps2.z() * m2, before.specific_force_flu_mps2.z() * m1, 1e-5 * thrust);

  const double az2 = h.step_az();
  const double expected = thrust / m2 - thrust / m1;  // about -2.2 m/s^2
  EXPECT_NEAR(az2 - az1, expected, 2e-3 * std::abs(expected));
  // Rotor thrust over the new mass (plus the vertical drag of the slow descent begun).
  EXPECT_NEAR(h.f.plant->truth().specific_force_flu_mps2.z(), total_thrust_N(h.f.plant->truth()) / m2,
              1e-4 * thrust / m2);
  EXPECT_DOUBLE_EQ(h.f.plant->model().mass_properties().mass_kg, m2);
}

// Negative control: without the write the same steps keep the hover (delta a_z ~ 0), and
// a write the plant refuses (an init-only parameter) changes nothing.
TEST(PlantPayload, WithoutAWriteTheAccelerationStays) {
  Hover h(kHover);
  for (int k = 0; k < 50; ++k) h.step_az();
  const double az1 = h.step_az();
  EXPECT_THROW(h.reg.write("uav1.initial.battery_soc", 0.5), InputError);
  EXPECT_THROW(h.reg.write("uav1.initial.position_enu_m.z", 10.0), InputError);
  const double az2 = h.step_az();
  EXPECT_LT(std::abs(az2 - az1), 1e-3);
  EXPECT_DOUBLE_EQ(h.f.plant->model().mass_properties().mass_kg, kAirframeKg + kFilePayloadKg);
}

TEST(PlantPayload, ScheduledDropKeepsTheTrajectoryBeforeAndChangesTheMassAfter) {
  Hover carry(kHover);
  Hover drop(std::string(kHover) + "payload_drop: {time_s: 1.0, mass_kg: 0.8}\n");
  std::vector<std::string> events;
  double az_carry = 0.0, az_drop = 0.0;
  double thrust = 0.0;
  bool checked_drop_step = false;
  while (carry.f.time_s() < 2.0 - 1e-9) {
    const double t = carry.f.time_s();
    thrust = total_thrust_N(drop.f.plant->truth());
    const long heap_before = canyon::test::heap_calls();
    az_drop = drop.step_az();
    const long heap_after = canyon::test::heap_calls();
    az_carry = carry.step_az();
    if (t < 1.0 - 1e-9) {
      // Before the drop: bit-identical.
      ASSERT_EQ(drop.f.plant->truth().position_enu_m, carry.f.plant->truth().position_enu_m) << "t = " << t;
      ASSERT_EQ(drop.f.plant->truth().velocity_enu_mps, carry.f.plant->truth().velocity_enu_mps) << "t = " << t;
      ASSERT_FALSE(drop.f.plant->payload_dropped());
    } else if (!checked_drop_step) {
      // The step that starts at 1.0 s is the first without the 0.8 kg, and it does not allocate.
      checked_drop_step = true;
      EXPECT_TRUE(drop.f.plant->payload_dropped());
      EXPECT_EQ(heap_after - heap_before, 0);
      const double m1 = kAirframeKg + kFilePayloadKg, m2 = m1 - 0.8;
      EXPECT_NEAR(az_drop - az_carry, thrust / m2 - thrust / m1, 2e-3 * (thrust / m2 - thrust / m1));
      drop.f.plant->drain_events(events);
    }
  }
  EXPECT_TRUE(checked_drop_step);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0], "payload drop: 0.8 kg at t=1.0 s");
  events.clear();
  drop.f.plant->drain_events(events);
  EXPECT_TRUE(events.empty());
  EXPECT_DOUBLE_EQ(drop.f.plant->model().mass_properties().mass_kg, kAirframeKg + kFilePayloadKg - 0.8);
  EXPECT_NEAR(drop.reg.find("uav1.payload_kg")->read(), 0.2, 1e-12);
  // Lighter at the same thrust: the dropping vehicle climbs away from the carrying one.
  EXPECT_GT(drop.f.plant->truth().position_enu_m.z(), carry.f.plant->truth().position_enu_m.z() + 0.1);
  EXPECT_GT(az_drop, az_carry);
}

TEST(PlantPayload, DropHeavierThanThePayloadIsRefused) {
  EXPECT_THROW(test::PlantFixture(std::string(kHover) + "payload_drop: {time_s: 1.0, mass_kg: 5.0}\n", kDt),
               InputError);
  // A live write below the scheduled drop is refused and leaves the plant as it was.
  Hover h(std::string(kHover) + "payload_drop: {time_s: 1.0, mass_kg: 0.8}\n");
  EXPECT_THROW(h.reg.write("uav1.payload_kg", 0.5), InputError);
  EXPECT_DOUBLE_EQ(h.reg.find("uav1.payload_kg")->read(), kFilePayloadKg);
  EXPECT_DOUBLE_EQ(h.f.plant->model().mass_properties().mass_kg, kAirframeKg + kFilePayloadKg);
  // An accepted write before the drop also re-prepares the post-drop model.
  h.reg.write("uav1.payload_kg", 2.0);
  while (h.f.time_s() < 1.0 + 1e-9) h.f.step();
  EXPECT_NEAR(h.f.plant->model().mass_properties().mass_kg, kAirframeKg + 1.2, 1e-12);
}

}  // namespace
}  // namespace canyon::models
