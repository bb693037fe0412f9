// Vehicles as units (sim/vehicles.hpp): templates instantiated by `vehicles:` and
// `fleets:`, names under the vehicle prefix, placement and generated missions, partitions
// of the rate groups by vehicle, determinism across worker counts, and the errors of bad
// vehicle sections (file, line, key).

#include "canyon/sim/vehicles.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "canyon/messages/vehicle_messages.hpp"
#include "canyon/runtime/module.hpp"
#include "canyon/sim/simulation.hpp"
#include "../support/input_error.hpp"

namespace canyon::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

/// A small S1000 template flying on truth with the FCS holding a hover: cheap enough for
/// fleets of tens in a unit test, yet the full plant and controller.
const std::string kTemplate = R"(
scenario: {name: fleet_test, duration_s: 2.0, seed: 3}
rate_groups: {flight: {rate_hz: 100}}
world:
  origin: {latitude_deg: 60.1699, longitude_deg: 24.9384, altitude_m: 20.0}
  city: {source: none}
templates:
  s1000:
    start_height_m: 0.5
    modules:
      self:
        type: multicopter_plant
        rate_group: flight
        params:
          vehicle_file: data/vehicles/dji_s1000.yaml
          initial: {rotor_speed: hover}
      sensors: {type: truth_sensor_facade, rate_group: flight}
      fcs: {type: flight_control_system, rate_group: flight, params: {vehicle_file: data/vehicles/dji_s1000.yaml}}
      panel:
        type: autopilot_panel
        rate_group: flight
        params:
          modes: {lat: LATMODE_GNDSPDHOLD, lon: LONMODE_GNDSPDHOLD, hdg: HDGMODE_HDG_CMD, thr: THRMODE_ALT_AGL_HOLD}
          targets: {heading_deg: 0.0, altitude_m: 30.0, forward_speed_mps: 0.0, lateral_speed_mps: 0.0}
    connections:
      sensors.truth: self.truth
      fcs.sensors: sensors.sensors
      fcs.autopilot: panel.autopilot
      self.actuators: fcs.actuators
    logs:
      track: {file: track.csv, rate_hz: 10, variables: [self.truth.position_enu_m.*, fcs.status.*]}
)";

std::unique_ptr<Simulation> build(const std::string& yaml, RunOptions options = {}) {
  runtime::ModuleFactory factory;
  register_builtin_modules(factory);
  if (!options.out_dir) options.write_outputs = false;
  return Simulation::from_string(yaml, "fleet.yaml", options, factory);
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Vehicles, TwoInstancesOfOneTemplateHaveTheirOwnNamesStartsAndRegistryPaths) {
  auto sim = build(kTemplate + R"(
vehicles:
  alpha: {template: s1000, position_enu_m: [10.0, 20.0, 30.0]}
  bravo: {template: s1000, position_enu_m: [-5.0, 7.0, 30.0], yaw_deg: 90.0,
          set: {fcs.gains.roll.kp: 50.0}}
)");
  auto& reg = sim->scheduler().registry();
  ASSERT_NE(sim->scheduler().find_module("alpha"), nullptr);
  ASSERT_NE(sim->scheduler().find_module("bravo.fcs"), nullptr);
  EXPECT_EQ(sim->scheduler().find_module("fcs"), nullptr);
  ASSERT_NE(reg.find("bravo.fcs.gains.roll.kp"), nullptr);
  EXPECT_DOUBLE_EQ(reg.find("bravo.fcs.gains.roll.kp")->read(), 50.0);
  EXPECT_DOUBLE_EQ(reg.find("alpha.fcs.gains.roll.kp")->read(), 64.0);  // the template's default
  sim->step();
  EXPECT_NEAR(reg.find("alpha.truth.position_enu_m.x")->read(), 10.0, 1e-3);
  EXPECT_NEAR(reg.find("bravo.truth.position_enu_m.y")->read(), 7.0, 1e-3);
  EXPECT_NEAR(reg.find("bravo.truth.yaw_rad")->read(), M_PI / 2.0, 1e-3);
  ASSERT_EQ(sim->vehicles().vehicles.size(), 2u);
  // One partition per vehicle in the flight group: the workers may share them out.
  EXPECT_EQ(sim->scheduler().rate_groups().front()->partitions.size(), 2u);
}

TEST(Vehicles, GridFleetPlacesCountVehiclesOnTheGroundWithGeneratedNames) {
  auto sim = build(kTemplate + R"(
fleets:
  grid:
    template: s1000
    count: 5
    name_prefix: g
    placement: {grid: {origin_enu_m: [100.0, 200.0], spacing_m: 10.0, columns: 2}}
)");
  auto& reg = sim->scheduler().registry();
  sim->step();
  // Vehicle 5 is in row 2, column 0; standing on the ground at the template's height.
  EXPECT_NEAR(reg.find("g5.truth.position_enu_m.x")->read(), 100.0, 1e-3);
  EXPECT_NEAR(reg.find("g5.truth.position_enu_m.y")->read(), 220.0, 1e-3);
  EXPECT_NEAR(reg.find("g2.truth.position_enu_m.x")->read(), 110.0, 1e-3);
  EXPECT_EQ(sim->vehicles().vehicles.size(), 5u);
  EXPECT_EQ(sim->vehicles().fleet_of[4], "grid");
}

TEST(Vehicles, LatitudeLongitudePositionsConvertThroughTheScenarioOrigin) {
  // 0.001 deg of latitude is 111.4 m at 60 deg N (WGS-84 meridian radius of curvature
  // 6.3826e6 m x 1.745e-5 rad); 0.002 deg of longitude is 111.5 m (prime vertical
  // 6.3942e6 m x cos 60.17 deg x 3.49e-5 rad).
  auto sim = build(kTemplate + R"(
vehicles:
  geo:
    template: s1000
    position: {latitude_deg: 60.1709, longitude_deg: 24.9404, altitude_agl_m: 30.0}
)");
  auto& reg = sim->scheduler().registry();
  sim->step();
  EXPECT_NEAR(reg.find("geo.truth.position_enu_m.y")->read(), 111.4, 0.3);
  EXPECT_NEAR(reg.find("geo.truth.position_enu_m.x")->read(), 111.0, 0.6);
  EXPECT_NEAR(reg.find("geo.truth.position_enu_m.z")->read(), 30.0, 0.1);  // the CG's altitude as given
}

const std::string kSites = R"(
sites:
  a: [0.0, 0.0]
  b: [300.0, 0.0]
  c: [0.0, 300.0]
  d: [300.0, 300.0]
)";

std::string od_fleet(int count, int per_site) {
  return R"(
fleets:
  delivery:
    template: s1000
    count: )" + std::to_string(count) + R"(
    placement: {sites: {names: [a, b, c, d], per_site: )" + std::to_string(per_site) + R"(, spacing_m: 5.0}}
    missions: {origin_destination: {cruise_agl_m: [40.0, 60.0], speed_mps: 8.0}}
)";
}

/// The generated mission of every vehicle: its cruise waypoint, read back from the module
/// the mission went to (the FMS is not in this template, so read the vehicle contexts).
std::vector<std::string> generated_missions(const Simulation& sim) {
  std::vector<std::string> out;
  for (const auto& v : sim.vehicles().vehicles) {
    EXPECT_NE(v->mission, nullptr);
    out.push_back(v->mission != nullptr ? config::to_yaml(*v->mission) : "");
  }
  return out;
}

TEST(Vehicles, OriginDestinationMissionsGoToAnotherSiteAndFollowTheSeed) {
  const std::string yaml = kTemplate + kSites + od_fleet(8, 2);
  auto sim = build(yaml);
  const auto missions = generated_missions(*sim);
  ASSERT_EQ(missions.size(), 8u);
  for (std::size_t i = 0; i < missions.size(); ++i) {
    // Vehicles 1-2 start at a (0, 0): their destination is never a.
    EXPECT_THAT(missions[i], HasSubstr("command: goto"));
    if (i < 2) EXPECT_THAT(missions[i], ::testing::Not(HasSubstr("[0, 0,")));
  }
  EXPECT_EQ(generated_missions(*build(yaml)), missions);  // same seed, same missions
  RunOptions other;
  other.seed = 99;
  EXPECT_NE(generated_missions(*build(yaml, other)), missions);  // the seed must matter
}

TEST(Vehicles, FiftyVehiclesGiveByteIdenticalLogsWithOneTwoAndFourWorkers) {
  const std::string yaml = kTemplate + R"(
fleets:
  swarm:
    template: s1000
    count: 50
    logs: true
    placement: {random: {min_enu_m: [-200.0, -200.0], max_enu_m: [200.0, 200.0], min_spacing_m: 10.0}}
)";
  const fs::path base = fs::temp_directory_path() / "canyon_fleet_determinism";
  fs::remove_all(base);
  auto run = [&](int workers, std::uint64_t seed) {
    RunOptions o;
    o.workers = workers;
    o.seed = seed;
    o.out_dir = base / ("w" + std::to_string(workers) + "_s" + std::to_string(seed));
    auto sim = build(yaml, o);
    EXPECT_EQ(sim->run(), RunStatus::kCompleted);
    std::string all;
    for (int i = 1; i <= 50; ++i) all += read_file(*o.out_dir / ("swarm" + std::to_string(i)) / "track.csv");
    return all;
  };
  const std::string one = run(1, 3);
  ASSERT_GT(one.size(), 50u * 20u * 10u);
  EXPECT_EQ(run(2, 3), one);
  EXPECT_EQ(run(4, 3), one);
  // Negative control: the seed moves the random placement, so the logs differ.
  EXPECT_NE(run(2, 4), one);
  fs::remove_all(base);
}

TEST(Vehicles, BadVehicleSectionsNameFileLineAndKey) {
  using test::input_error_message;
  const std::string unknown = input_error_message([&] {
    build(kTemplate + "vehicles:\n  v1: {template: s900}\n");
  });
  EXPECT_THAT(unknown, HasSubstr("fleet.yaml:"));
  EXPECT_THAT(unknown, HasSubstr("unknown vehicle template 's900'"));
  EXPECT_THAT(unknown, HasSubstr("s1000"));

  const std::string twice = input_error_message([&] {
    build(kTemplate + R"(
vehicles:
  f2: {template: s1000, position_enu_m: [0.0, 0.0, 0.5]}
fleets:
  f: {template: s1000, count: 3, placement: {grid: {origin_enu_m: [50.0, 0.0], spacing_m: 5.0}}}
)");
  });
  EXPECT_THAT(twice, HasSubstr("vehicle name 'f2' is used twice"));

  const std::string too_many = input_error_message([&] { build(kTemplate + kSites + od_fleet(9, 2)); });
  EXPECT_THAT(too_many, HasSubstr("9 vehicles but only 8 placement slots (4 sites x 2 per site)"));
  EXPECT_THAT(too_many, HasSubstr("fleet.yaml:"));

  const std::string crowded = input_error_message([&] {
    build(kTemplate + R"(
fleets:
  f: {template: s1000, count: 20, placement: {random: {min_enu_m: [0, 0], max_enu_m: [10, 10], min_spacing_m: 5.0}}}
)");
  });
  EXPECT_THAT(crowded, HasSubstr("cannot place 20 vehicles 5 m apart"));

  const std::string unit = input_error_message([&] {
    build(kTemplate + "vehicles:\n  v1: {template: s1000, position_ft: [0, 0, 0]}\n");
  });
  EXPECT_THAT(unit, HasSubstr("position_ft"));
}

}  // namespace
}  // namespace canyon::sim
