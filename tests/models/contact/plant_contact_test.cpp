// The plant with contact: bouncing, sliding, slopes, resting, take-off and roof landing,
// and impact events. Each expectation follows from elementary mechanics.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "../../support/heap_counter.hpp"
#include "canyon/config/config_tree.hpp"
#include "canyon/core/units.hpp"
#include "canyon/gnc/fcs/fcs_module.hpp"
#include "canyon/models/rigid_body/rigid_body.hpp"
#include "canyon/models/sensors/truth_sensor_facade.hpp"
#include "canyon/models/vehicle/multicopter_plant.hpp"
#include "canyon/models/world/world.hpp"
#include "canyon/runtime/module_factory.hpp"

namespace canyon::models {
namespace {

constexpr double kG = units::kStandardGravityMps2;
const Geodetic kOrigin{units::deg_to_rad(60.17), units::deg_to_rad(24.94), 20.0};
const std::filesystem::path kRoot(CANYON_SOURCE_DIR);

/// Writes an inline vehicle file next to the test's temporary files.
std::filesystem::path write_vehicle(const std::string& name, const std::string& yaml) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "canyon_contact_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / (name + ".yaml");
  std::ofstream(file) << yaml;
  return file;
}

/// Stands in for the control layer: an output the plant's `actuators` input reads.
class CommandSource final : public runtime::Module {
 public:
  CommandSource()
      : runtime::Module("source"),
        commands(declare_output<msg::ActuatorCommands>("commands", "1", "throttles")) {}
  std::string_view type_name() const override { return "test_command_source"; }
  void step(const runtime::StepContext&) override {}
  runtime::Output<msg::ActuatorCommands>& commands;
};

/// A module built from an inline `params:` map with the given resources.
template <class M>
struct Built {
  static config::Node parse(const std::string& name, const std::string& yaml) {
    config::LoadOptions opts;
    opts.search_paths = {kRoot};
    return config::parse_string(yaml, name + "_params.yaml", opts);
  }
  Built(const std::string& name, const std::string& params_yaml, runtime::Resources* resources)
      : node(parse(name, params_yaml)) {
    reader = std::make_unique<config::MapReader>(node);
    runtime::ModuleSpec spec{name, *reader, kRoot, {kRoot}, resources};
    module = std::make_unique<M>(spec);
    reader->finish();
  }
  config::Node node;
  std::unique_ptr<config::MapReader> reader;
  std::unique_ptr<M> module;
};

struct Plant {
  Plant(const std::filesystem::path& vehicle, const std::string& params, runtime::Resources* resources, double dt,
        bool connect_source = true)
      : built("uav1",
              "vehicle_file: " + vehicle.string() + "\n" +
                  (params.find("contact:") == std::string::npos ? "contact: {enabled: true}\n" : "") + params,
              resources),
        dt_s(dt) {
    if (connect_source) built.module->find_input("actuators")->bind(source.commands, true);
    built.module->initialize({dt_s, 1});
  }
  MulticopterPlant& plant() { return *built.module; }
  RigidBodyState rb() { return plant().model().rigid_body(plant().state()); }
  void step() {
    plant().step({tick, static_cast<double>(tick) * dt_s, dt_s});
    ++tick;
  }
  double time_s() const { return static_cast<double>(tick) * dt_s; }
  /// Kinetic plus potential energy (flat Earth, standard gravity) [J].
  double energy() {
    const RigidBodyState s = rb();
    const MassProperties& mp = plant().model().mass_properties();
    return kinetic_energy(mp, s) + mp.mass_kg * kG * s.p_W.z();
  }
  Built<MulticopterPlant> built;
  CommandSource source;
  double dt_s;
  std::int64_t tick = 0;
};

const std::string kBall = R"(schema: canyon.vehicle.v1
vehicle:
  name: ball
  mass: {airframe_kg: 1.0, inertia_diag_kgm2: [0.004, 0.004, 0.004]}  # solid sphere 2/5 m r^2, r = 0.1 m
  collision:
    materials: {rubber: {restitution: 0.8, static_friction: 0.5, kinetic_friction: 0.5}}
    shapes: [{name: ball, type: sphere, radius_m: 0.1, material: rubber, gear: true}]
)";

// A box 0.4 x 0.4 x 0.2 m of 2 kg (inertia m/12 (b^2 + c^2)); the pair entry fixes its
// friction on any surface it is tested on.
std::string box_vehicle(double mu_s, double mu_k) {
  return R"(schema: canyon.vehicle.v1
vehicle:
  name: crate
  mass: {airframe_kg: 2.0, inertia_diag_kgm2: [0.0333333333, 0.0333333333, 0.0533333333]}
  collision:
    materials: {steel: {restitution: 0.0, static_friction: 0.5, kinetic_friction: 0.4}}
    shapes: [{name: crate, type: box, size_m: [0.4, 0.4, 0.2], material: steel, gear: true}]
    pairs:
      - {material: steel, surface: ground, restitution: 0.0, static_friction: )" +
         std::to_string(mu_s) + ", kinetic_friction: " + std::to_string(mu_k) + R"(}
      - {material: steel, surface: obstacle, restitution: 0.0, static_friction: )" +
         std::to_string(mu_s) + ", kinetic_friction: " + std::to_string(mu_k) + "}\n";
}

const std::string kStillAir = "world: {earth: flat, atmosphere: constant, density_kgpm3: 1.225}\n";

/// A world with one box building (name, feature id) and the ground.
std::shared_ptr<world::World> box_building_world(const Eigen::Vector2d& min, const Eigen::Vector2d& max, double height_m,
                                                 const std::string& name = "Tower A",
                                                 const std::string& feature = "way/42") {
  world::WorldBuilder b(kOrigin);
  world::ImportReport report;
  world::Footprint fp;
  fp.feature_id = feature;
  fp.name = name;
  fp.polygons.push_back({{{min.x(), min.y()}, {max.x(), min.y()}, {max.x(), max.y()}, {min.x(), max.y()}}, {}});
  fp.height_m = height_m;
  EXPECT_TRUE(b.add_building(fp, report));
  return std::make_shared<world::World>(b.build());
}

// A ball dropped from h0 rebounds to h_n = e^(2n) h0: each impact multiplies the normal
// speed by e (Newton), and the height goes with the square of the speed. Flown on the
// analytic ground and on the world's ground mesh.
void expect_bounces(runtime::Resources* resources) {
  const double h0 = 1.0, r = 0.1, e = 0.8;
  Plant p(write_vehicle("ball", kBall),
          kStillAir + "initial: {position_enu_m: [0.0, 0.0, 1.1]}\n"
                      "contact: {enabled: true, surfaces: {ground: {restitution: 1.0, static_friction: 1.0, kinetic_friction: 1.0}}}\n",
          resources, 0.001);
  std::vector<double> apex;
  double top = -1.0;
  double previous_vz = 0.0;
  while (p.time_s() < 4.0 && apex.size() < 3) {
    p.step();
    const RigidBodyState s = p.rb();
    if (s.v_W.z() > 0.0 && previous_vz <= 0.0) top = -1.0;  // a rebound starts
    top = std::max(top, s.p_W.z() - r);
    if (previous_vz > 0.0 && s.v_W.z() <= 0.0 && top >= 0.0) apex.push_back(top);
    previous_vz = s.v_W.z();
  }
  ASSERT_EQ(apex.size(), 3u);
  for (int n = 1; n <= 3; ++n) {
    const double expected = std::pow(e, 2 * n) * h0;
    // Impacts are found after the step that penetrates (up to v h = 4.4 mm deep): a few
    // mm of height per bounce.
    EXPECT_NEAR(apex[static_cast<std::size_t>(n - 1)], expected, 0.01 * h0) << "bounce " << n;
    ::testing::Test::RecordProperty("apex_" + std::to_string(n) + "_m", std::to_string(apex[static_cast<std::size_t>(n - 1)]));
  }
}

TEST(PlantContact, BouncingBallOnTheAnalyticGround) { expect_bounces(nullptr); }

TEST(PlantContact, BouncingBallOnTheWorldGround) {
  runtime::Resources resources;
  resources.put("world", box_building_world({100, 100}, {110, 110}, 10.0));
  expect_bounces(&resources);
}

// A box sliding at v0 on level ground stops after v0^2 / (2 mu_k g) (kinetic friction
// mu_k m g decelerates it uniformly).
TEST(PlantContact, SlidingBoxStopsAfterTheFrictionDistance) {
  const double v0 = 3.0, mu_k = 0.4;
  Plant p(write_vehicle("crate_slide", box_vehicle(0.6, mu_k)),
          kStillAir + "initial: {position_enu_m: [0.0, 0.0, 0.1], velocity_enu_mps: [3.0, 0.0, 0.0]}\n", nullptr,
          0.001);
  while (p.time_s() < 3.0) p.step();
  const RigidBodyState s = p.rb();
  EXPECT_LT(s.v_W.norm(), 1e-6);
  // Discrete friction: the box moves v h before each step's friction impulse, so the
  // distance is short of the continuous one by at most v0 h / 2 = 1.5 mm.
  ::testing::Test::RecordProperty("distance_m", std::to_string(s.p_W.x()));
  EXPECT_NEAR(s.p_W.x(), v0 * v0 / (2.0 * mu_k * kG), 3e-3);
  // No sideways motion: symmetric up to the Gauss-Seidel convergence tolerance.
  EXPECT_NEAR(s.p_W.y(), 0.0, 1e-6);
}

/// A slab whose top face is the plane through (0, 0, 20 m) tilted by theta about north
/// (down toward east), high enough that the box never reaches the ground.
const Vec3 kSlopeTop(0.0, 0.0, 20.0);

struct Slope {
  explicit Slope(double theta_rad) {
    world::WorldBuilder b(kOrigin);
    const Mat3 R = Eigen::AngleAxisd(theta_rad, Vec3::UnitY()).toRotationMatrix();
    normal = R * Vec3::UnitZ();
    downhill = R * Vec3::UnitX();
    b.add_object({"slope", world::ObjectKind::kObstacle, world::make_oriented_box(kSlopeTop - normal, Vec3(30, 30, 1), R)});
    resources.put("world", std::make_shared<world::World>(b.build()));
  }
  runtime::Resources resources;
  Vec3 normal, downhill;
};

std::string on_slope(const Slope& s, double theta_deg) {
  const Vec3 p = kSlopeTop + 0.1 * s.normal;
  // Roll (FRD, right wing down) at yaw 0 tilts the body's east side down, like the slab.
  return kStillAir + "initial: {position_enu_m: [" + std::to_string(p.x()) + ", 0.0, " + std::to_string(p.z()) +
         "], euler_deg: [" + std::to_string(theta_deg) + ", 0.0, 0.0]}\n";
}

// Below the friction angle (tan theta < mu_s) the box stays where it was put.
TEST(PlantContact, BoxOnASlopeBelowTheFrictionAngleStaysAtRest) {
  const double theta_deg = 20.0;  // tan 20 deg = 0.36 < mu_s = 0.6
  Slope slope(units::deg_to_rad(theta_deg));
  Plant p(write_vehicle("crate_slope", box_vehicle(0.6, 0.4)), on_slope(slope, theta_deg), &slope.resources, 0.001);
  const Vec3 start = p.rb().p_W;
  ASSERT_EQ(p.plant().contacts().size(), 0u);
  p.step();
  EXPECT_EQ(p.plant().contacts().size(), 4u);  // the four bottom corners on the slab face
  while (p.time_s() < 3.0) p.step();
  EXPECT_LT((p.rb().p_W - start).dot(slope.downhill), 1e-4);
  EXPECT_LT(p.rb().v_W.norm(), 1e-3);
}

// Above it, the box slides down at a = g (sin theta - mu_k cos theta).
TEST(PlantContact, BoxOnASlopeAboveTheFrictionAngleAccelerates) {
  const double theta_deg = 40.0, mu_k = 0.4;  // tan 40 deg = 0.84 > mu_s = 0.6
  const double theta = units::deg_to_rad(theta_deg);
  Slope slope(theta);
  Plant p(write_vehicle("crate_steep", box_vehicle(0.6, mu_k)), on_slope(slope, theta_deg), &slope.resources,
          0.001);
  while (p.time_s() < 1.0 - 1e-9) p.step();
  const double a = kG * (std::sin(theta) - mu_k * std::cos(theta));
  EXPECT_NEAR(p.rb().v_W.dot(slope.downhill), a * 1.0, 0.01 * a);
  EXPECT_NEAR(p.rb().v_W.dot(slope.normal), 0.0, 1e-3);
}

/// The S1000 standing on its skids: the CG height above the skid bottoms.
double s1000_standing_height(const VehicleParams& params) {
  const contact::CollisionShape* skid = nullptr;
  for (const auto& s : params.collision.shapes) {
    if (s.name == "skid_left") skid = &s;
  }
  EXPECT_NE(skid, nullptr);
  return -(skid->position_B_m.z() - skid->half_extent_m.z() - params.cg_offset_B_m().z());
}

// Motors idle for 60 s on the ground: the vehicle neither creeps (< 1 mm) nor gains
// energy (position correction moves the pose, never the velocity).
TEST(PlantContact, S1000RestsOnTheGroundWithoutDriftOrEnergyGain) {
  runtime::Resources resources;
  resources.put("world", box_building_world({20, 20}, {40, 40}, 10.0));
  const std::filesystem::path s1000 = kRoot / "data/vehicles/dji_s1000.yaml";
  const VehicleParams params = load_vehicle_file(s1000, {kRoot});
  const double z0 = s1000_standing_height(params);
  Plant p(s1000,
          "world: {earth: flat}\ninitial: {position_enu_m: [0.0, 0.0, " + std::to_string(z0) +
              "], euler_deg: [0.0, 0.0, 30.0], rotor_speed: 0.0}\nsubsteps: 4\n",
          &resources, 0.01);
  const Vec3 start = p.rb().p_W;
  const double e0 = p.energy();
  double max_gain = -INFINITY;
  while (p.time_s() < 60.0 - 1e-9) {
    p.step();
    max_gain = std::max(max_gain, p.energy() - e0);
  }
  ::testing::Test::RecordProperty("drift_m", std::to_string((p.rb().p_W - start).norm()));
  ::testing::Test::RecordProperty("max_energy_gain_J", std::to_string(max_gain));
  EXPECT_TRUE(p.plant().in_contact());
  EXPECT_EQ(p.plant().contacts().size(), 8u);  // four bottom corners per skid
  EXPECT_LT((p.rb().p_W - start).norm(), 1e-3);
  // Energy may fall (settling into the penetration slop), never rise above the start by
  // more than rounding (m g x 1 um = 0.07 mJ).
  EXPECT_LT(max_gain, 7.4 * kG * 1e-6);
  EXPECT_FALSE(p.plant().crashed());
  // What an accelerometer on the resting vehicle senses: the ground's support, 1 g up in
  // body axes (level), as the contact impulses' mean force over the step. The vehicle's
  // gravity model (WGS-84 at the origin) differs from kG by less than 0.3 %.
  const msg::VehicleTruth& t = p.plant().truth();
  EXPECT_NEAR(t.specific_force_flu_mps2.z(), kG, 0.03 * kG);
  EXPECT_NEAR(t.specific_force_flu_mps2.head<2>().norm(), 0.0, 0.01);
}

// Resting on the ground mesh (eight contacts, detection and solve every sub-step) does
// not allocate (house rule for step()).
TEST(PlantContact, StepInContactDoesNotAllocate) {
  runtime::Resources resources;
  resources.put("world", box_building_world({20, 20}, {40, 40}, 10.0));
  const std::filesystem::path s1000 = kRoot / "data/vehicles/dji_s1000.yaml";
  const double z0 = s1000_standing_height(load_vehicle_file(s1000, {kRoot}));
  Plant p(s1000,
          "world: {earth: flat}\ninitial: {position_enu_m: [0.0, 0.0, " + std::to_string(z0) +
              "], rotor_speed: 0.0}\nsubsteps: 4\n",
          &resources, 0.01);
  p.step();
  const long before = canyon::test::heap_calls();
  for (int k = 0; k < 200; ++k) p.step();
  EXPECT_EQ(canyon::test::heap_calls() - before, 0);
  EXPECT_EQ(p.plant().contacts().size(), 8u);
}

// Resting is cheap: an S1000 standing on its skids (100 Hz, one sub-step, as in the fleet
// scenarios) solves its eight contacts in one or two sweeps, warm-started from the
// previous step, while its support stays the weight. Negative control: the same vehicle
// dropped level onto the ground at 2 m/s needs many sweeps and rebounds at e v- (skid on
// ground: restitution min(0.2, 0.5) = 0.2).
TEST(PlantContact, RestingS1000SolvesInFewSweepsAndAnImpactStillConverges) {
  runtime::Resources resources;
  resources.put("world", box_building_world({20, 20}, {40, 40}, 10.0));
  const std::filesystem::path s1000 = kRoot / "data/vehicles/dji_s1000.yaml";
  const double z0 = s1000_standing_height(load_vehicle_file(s1000, {kRoot}));
  {
    Plant p(s1000,
            "world: {earth: flat}\ninitial: {position_enu_m: [0.0, 0.0, " + std::to_string(z0) + "], rotor_speed: 0.0}\n",
            &resources, 0.01);
    for (int k = 0; k < 100; ++k) p.step();  // settle for 1 s
    int max_sweeps = 0;
    double mean_sweeps = 0.0;
    for (int k = 0; k < 500; ++k) {
      p.step();
      max_sweeps = std::max(max_sweeps, p.plant().last_contact_solve().velocity_iterations);
      mean_sweeps += p.plant().last_contact_solve().velocity_iterations / 500.0;
      ASSERT_TRUE(p.plant().last_contact_solve().converged);
    }
    ::testing::Test::RecordProperty("resting_mean_sweeps", std::to_string(mean_sweeps));
    EXPECT_EQ(p.plant().contacts().size(), 8u);
    EXPECT_LE(max_sweeps, 2);
    EXPECT_NEAR(p.plant().truth().specific_force_flu_mps2.z(), kG, 0.003 * kG);
    EXPECT_LT(p.rb().v_W.norm(), 1e-5);
  }
  {
    const double drop_speed = 2.0;
    // Skid bottoms 2 cm above the ground, falling at 2 m/s: the impact is in the first steps.
    Plant p(s1000,
            "world: {earth: flat}\ninitial: {position_enu_m: [0.0, 0.0, " + std::to_string(z0 + 0.02) +
                "], velocity_enu_mps: [0.0, 0.0, " + std::to_string(-drop_speed) + "], rotor_speed: 0.0}\n",
            &resources, 0.01);
    int impact_sweeps = 0;
    for (int k = 0; k < 5 && impact_sweeps == 0; ++k) {
      p.step();
      impact_sweeps = p.plant().last_contact_solve().velocity_iterations;
    }
    ASSERT_GT(impact_sweeps, 0);
    EXPECT_TRUE(p.plant().last_contact_solve().converged);
    EXPECT_GT(impact_sweeps, 3);
    // Rebound: e times the approach speed (the approach includes up to one step of gravity).
    EXPECT_NEAR(p.rb().v_W.z(), 0.2 * drop_speed, 0.2 * kG * 0.01 + 1e-3);
    EXPECT_LT(std::abs(p.rb().v_W.x()) + std::abs(p.rb().v_W.y()), 1e-6);
  }
}

// Take-off from the ground, flight over a 10 m building and landing on its roof, with
// the flight control system in vertical-speed and ground-speed hold.
TEST(PlantContact, S1000TakesOffAndLandsOnARooftop) {
  runtime::Resources resources;
  const double roof_m = 10.0;
  resources.put("world", box_building_world({-15, 20}, {15, 45}, roof_m, "Roof Building", "way/7"));
  const std::filesystem::path s1000 = kRoot / "data/vehicles/dji_s1000.yaml";
  const double z0 = s1000_standing_height(load_vehicle_file(s1000, {kRoot}));
  Plant p(s1000,
          "world: {earth: flat, origin: {latitude_deg: 60.17, longitude_deg: 24.94, altitude_m: 20.0}}\n"
          "initial: {position_enu_m: [0.0, 0.0, " + std::to_string(z0) + "], rotor_speed: 0.0}\nsubsteps: 4\n",
          &resources, 0.01, false);
  Built<gnc::FcsModule> fcs("fcs", "vehicle_file: data/vehicles/dji_s1000.yaml\n", &resources);
  Built<TruthSensorFacade> sensors("sensors1", "ground_altitude_msl_m: 20.0\n", &resources);
  p.plant().find_input("actuators")->bind(*fcs.module->find_output("actuators"), true);
  sensors.module->find_input("truth")->bind(*p.plant().find_output("truth"), true);
  fcs.module->find_input("sensors")->bind(*sensors.module->find_output("sensors"), true);
  runtime::Output<msg::AutopilotCommands>* ap_out = nullptr;
  class Panel final : public runtime::Module {
   public:
    Panel() : runtime::Module("panel"), out(declare_output<msg::AutopilotCommands>("autopilot", "", "")) {}
    std::string_view type_name() const override { return "test_panel"; }
    void step(const runtime::StepContext&) override {}
    runtime::Output<msg::AutopilotCommands>& out;
  } panel;
  ap_out = &panel.out;
  fcs.module->find_input("autopilot")->bind(panel.out, true);
  sensors.module->initialize({0.01, 2});
  fcs.module->initialize({0.01, 3});

  msg::AutopilotCommands& ap = ap_out->value();
  ap.autopilot_engaged = true;
  ap.lat_mode = static_cast<int>(msg::LatMode::kGndSpdHold);
  ap.lon_mode = static_cast<int>(msg::LonMode::kGndSpdHold);
  ap.hdg_mode = static_cast<int>(msg::HdgMode::kHdgCmd);
  ap.thr_mode = static_cast<int>(msg::ThrMode::kVspdCmd);
  ap.heading_cmd_rad = 0.0;  // north, toward the building

  double lift_off_s = -1.0, touchdown_s = -1.0;
  int phase = 0;
  for (std::int64_t k = 0; k < 9000 && touchdown_s < 0.0; ++k) {
    const runtime::StepContext ctx{k * 10, k * 0.01, 0.01};
    const RigidBodyState s = p.rb();
    const double cruise_z = roof_m + 6.0;
    if (phase == 0 && s.p_W.z() > cruise_z - 0.5) phase = 1;                    // climbed
    if (phase == 1 && s.p_W.y() > 30.0) phase = 2;                              // over the roof
    if (phase == 2 && s.v_W.head<2>().norm() < 0.1 && k * 0.01 > 1.0) phase = 3;  // stopped: descend
    ap.vertical_speed_cmd_mps = phase == 0 ? 2.0 : phase < 3 ? 0.8 * (cruise_z - s.p_W.z()) : -0.6;
    ap.forward_speed_cmd_mps = phase == 1 ? 4.0 : 0.0;
    ap.landing = phase == 3;
    sensors.module->step(ctx);
    fcs.module->step(ctx);
    p.step();
    if (lift_off_s < 0.0 && !p.plant().in_contact() && p.rb().p_W.z() > z0 + 0.05) lift_off_s = p.time_s();
    if (phase == 3 && p.plant().in_contact()) touchdown_s = p.time_s();
  }
  ASSERT_GT(lift_off_s, 0.0) << "never left the ground";
  ASSERT_GT(touchdown_s, 0.0) << "never touched down";
  // Settle for 5 s with the descent command held (the FCS presses it onto the roof).
  for (int k = 0; k < 500; ++k) {
    const runtime::StepContext ctx{p.tick * 10, p.time_s(), 0.01};
    sensors.module->step(ctx);
    fcs.module->step(ctx);
    p.step();
  }
  const RigidBodyState s = p.rb();
  ::testing::Test::RecordProperty("roof_height_error_m", std::to_string(s.p_W.z() - roof_m - z0));
  ::testing::Test::RecordProperty("touchdown_s", std::to_string(touchdown_s));
  std::vector<std::pair<std::string, double>> metrics;
  p.plant().report_metrics(metrics);
  for (const auto& [key, value] : metrics) {
    if (key == "max_impact_speed_mps") {
      ::testing::Test::RecordProperty("touchdown_speed_mps", std::to_string(value));
      EXPECT_LT(value, 3.0);  // below the crash speed
    }
  }
  EXPECT_NEAR(s.p_W.z(), roof_m + z0, 2e-3) << "standing on the roof";
  EXPECT_LT(s.v_W.norm(), 0.01);
  EXPECT_GT(s.p_W.y(), 20.0);
  EXPECT_FALSE(p.plant().crashed());
  ASSERT_FALSE(p.plant().contacts().empty());
  const world::World* w = resources.find<world::World>("world");
  for (const auto& c : p.plant().contacts()) {
    EXPECT_EQ(w->object(c.object).name, "Roof Building");
    EXPECT_TRUE(p.plant().model().params().collision.shapes[static_cast<std::size_t>(c.shape)].gear);
  }
}

// A ball thrown at a wall: the impact is an event naming the building, a non-gear shape
// touching is a crash, and on_crash: stop asks the run loop to end the run.
TEST(PlantContact, WallImpactIsAnEventNamingTheBuilding) {
  runtime::Resources resources;
  resources.put("world", box_building_world({10, -10}, {30, 10}, 30.0, "Tower A", "way/42"));
  std::string ball = kBall;
  ball.replace(ball.find("gear: true"), 10, "gear: false");
  Plant p(write_vehicle("ball_wall", ball),
          kStillAir + "initial: {position_enu_m: [8.0, 0.0, 5.0], velocity_enu_mps: [5.0, 0.0, 0.0]}\n"
                      "contact: {enabled: true, on_crash: stop, crash_speed_mps: 3.0}\n",
          &resources, 0.001);
  std::vector<std::string> events;
  while (p.time_s() < 1.0 && p.plant().stop_request() == nullptr) p.step();
  p.plant().drain_events(events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NE(events[0].find("crash"), std::string::npos) << events[0];
  EXPECT_NE(events[0].find("building 'Tower A' (feature 'way/42')"), std::string::npos) << events[0];
  EXPECT_NE(events[0].find("5.00 m/s"), std::string::npos) << events[0];
  ASSERT_NE(p.plant().stop_request(), nullptr);
  EXPECT_TRUE(p.plant().crashed());
  EXPECT_LT(p.time_s(), 0.5);
}

// Bad input names the file and key.
TEST(PlantContact, ContactOnTheRoundEarthIsRejected) {
  EXPECT_THROW(Plant(write_vehicle("ball_round", kBall), "world: {earth: round}\n", nullptr, 0.001), InputError);
}

}  // namespace
}  // namespace canyon::models
