/// The wind_field module: alone with fixed inputs (profile, gust, turbulence, field,
/// buildings, config errors), and wired into the S1000 hover scenario, where a gust pushes
/// the vehicle downwind and it tilts into the wind.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "canyon/core/error.hpp"
#include "canyon/models/wind/boundary_layer.hpp"
#include "canyon/models/wind/discrete_gust.hpp"
#include "canyon/runtime/module_factory.hpp"
#include "canyon/sim/simulation.hpp"

namespace canyon {
namespace {

runtime::ModuleFactory& factory() {
  static runtime::ModuleFactory f = [] {
    runtime::ModuleFactory made;
    sim::register_builtin_modules(made);
    return made;
  }();
  return f;
}

std::unique_ptr<sim::Simulation> build(const std::string& yaml,
                                       const std::string& name = "inline_wind.yaml",
                                       std::optional<std::uint64_t> seed = std::nullopt) {
  sim::RunOptions options;
  options.write_outputs = false;
  options.seed = seed;
  return sim::Simulation::from_string(yaml, name, options, factory());
}

/// The module alone at 100 Hz; the vehicle's truth is the unconnected input, set by path.
std::string wind_only(const std::string& params, int seed = 5) {
  return "scenario: {name: wind_only, duration_s: 100.0, seed: " + std::to_string(seed) +
         ", base_rate_hz: 100}\n"
         "rate_groups: {flight: {rate_hz: 100}}\n"
         "modules:\n"
         "  wind:\n"
         "    type: wind_field\n"
         "    rate_group: flight\n"
         "    params: " +
         params + "\n";
}

double read(sim::Simulation& s, const std::string& path) {
  const runtime::Variable* v = s.scheduler().registry().find(path);
  if (v == nullptr) {
    ADD_FAILURE() << "no variable " << path;
    return NAN;
  }
  return v->read();
}

Vec3 wind(sim::Simulation& s) {
  return {read(s, "wind.wind_enu_mps.x"), read(s, "wind.wind_enu_mps.y"),
          read(s, "wind.wind_enu_mps.z")};
}

void place(sim::Simulation& s, const Vec3& p, const Vec3& v = Vec3::Zero()) {
  auto& reg = s.scheduler().registry();
  const char* axis[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    reg.write(std::string("wind.truth.position_enu_m.") + axis[a], p[a]);
    reg.write(std::string("wind.truth.velocity_enu_mps.") + axis[a], v[a]);
  }
}

std::string error_of(const std::string& yaml, const std::string& name = "inline_wind.yaml") {
  try {
    build(yaml, name)->step();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(WindFieldModule, LogLawProfileAtTheVehiclePosition) {
  auto s = build(
      wind_only("{profile: log_law, speed_mps: 5.0, from_deg: 270.0, reference_height_m: 10.0, "
                "roughness_length_m: 0.3, displacement_height_m: 1.0}"));
  for (const double z : {0.5, 5.0, 10.0, 20.0, 80.0}) {
    place(*s, Vec3(3.0, -4.0, z));
    s->step();
    const double expected = models::log_law_speed_mps(5.0, 10.0, z, 0.3, 1.0);
    EXPECT_NEAR(wind(*s).x(), expected, 1e-12) << z;
    EXPECT_NEAR(wind(*s).y(), 0.0, 1e-12);
    EXPECT_EQ(wind(*s).z(), 0.0);
  }
  EXPECT_DOUBLE_EQ(models::log_law_speed_mps(5.0, 10.0, 10.0, 0.3, 1.0), 5.0);
  // At and below the ground: no wind, flagged.
  place(*s, Vec3(0.0, 0.0, -1.0));
  s->step();
  EXPECT_EQ(wind(*s), Vec3::Zero());
  EXPECT_EQ(read(*s, "wind.inside_solid"), 1.0);
}

TEST(WindFieldModule, PowerLawAndGroundHeight) {
  auto s =
      build(wind_only("{profile: power_law, speed_mps: 4.0, from_deg: 180.0, exponent: 0.25, "
                      "ground_height_m: 20.0}"));
  place(*s, Vec3(0.0, 0.0, 60.0));  // 40 m above a ground at z = 20 m
  s->step();
  EXPECT_NEAR(wind(*s).y(), 4.0 * std::pow(4.0, 0.25), 1e-12);  // from the south: toward +y
  place(*s, Vec3(0.0, 0.0, 19.0));
  s->step();
  EXPECT_EQ(wind(*s), Vec3::Zero());
}

TEST(WindFieldModule, GustsAddTheirOneMinusCosineInTimeAndInSpace) {
  auto s =
      build(wind_only("{speed_mps: 2.0, from_deg: 270.0, min_relative_speed_mps: 0.5, gusts: ["
                      "{start_s: 1.0, duration_s: 2.0, amplitude_enu_mps: [5.0, 0.0, 0.0]}, "
                      "{start_s: 0.5, length_m: 4.0, amplitude_enu_mps: [0.0, 0.0, -1.0]}]}"));
  place(*s, Vec3(0.0, 0.0, 30.0));  // hovering in a 2 m/s wind: 2 m/s through the air mass
  models::DiscreteGust time_gust{1.0, 2.0, std::nullopt, Vec3(5.0, 0.0, 0.0)};
  double peak = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double t = s->scheduler().tick() / 100.0;
    s->step();
    const Vec3 w = wind(*s);
    EXPECT_NEAR(w.x(), 2.0 + time_gust.velocity_at_time(t).x(), 1e-12) << t;
    // The spatial gust: 4 m at 2 m/s takes 2 s from t = 0.5 s.
    const double distance = std::max(0.0, t - 0.5) * 2.0;
    const double expected_z = t < 0.5 ? 0.0 : -models::one_minus_cosine_shape(distance / 4.0);
    EXPECT_NEAR(w.z(), expected_z, 1e-9) << t;
    peak = std::max(peak, w.x());
  }
  EXPECT_NEAR(peak, 7.0, 1e-12);  // reached at t = 2 s, mid-gust
}

std::vector<Vec3> turbulent_record(int scenario_seed, int steps) {
  auto s = build(
      wind_only("{profile: log_law, speed_mps: 6.0, from_deg: 225.0, roughness_length_m: 0.5, "
                "turbulence: {model: dryden, intensity: moderate}}",
                scenario_seed));
  place(*s, Vec3(0.0, 0.0, 25.0), Vec3(1.0, 0.0, 0.0));
  std::vector<Vec3> out;
  for (int k = 0; k < steps; ++k) {
    s->step();
    out.push_back(wind(*s));
  }
  return out;
}

TEST(WindFieldModule, TurbulenceIsSeededFromTheScenario) {
  const auto a = turbulent_record(5, 500), b = turbulent_record(5, 500),
             c = turbulent_record(6, 500);
  int differ = 0;
  double sum_sq_u = 0.0;
  const Vec3 mean = models::WindProfile([] {
                      models::WindProfileParams p;
                      p.kind = models::WindProfileKind::kLogLaw;
                      p.speed_mps = 6.0;
                      p.from_deg = 225.0;
                      p.roughness_length_m = 0.5;
                      return p;
                    }())
                        .wind_enu_mps(25.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]) << i;
    if (a[i] != c[i]) ++differ;
    sum_sq_u += (a[i] - mean).squaredNorm();
  }
  EXPECT_EQ(differ, 500);
  EXPECT_GT(sum_sq_u / 500.0, 0.01);  // there is turbulence on top of the mean
}

TEST(WindFieldModule, ZeroInsideTheFieldsBuildingsAndTheFieldAddsToTheProfile) {
  auto s =
      build(wind_only("{speed_mps: 1.0, from_deg: 0.0, field_file: data/wind/example_field.vtk, "
                      "turbulence: {sigma_mps: 0.5}, gusts: [{start_s: 0.0, duration_s: 50.0, "
                      "amplitude_enu_mps: [1, 1, 1]}]}"));
  place(*s, Vec3(40.0, 40.0, 10.0));  // inside the box building
  for (int k = 0; k < 20; ++k) {
    s->step();
    EXPECT_EQ(wind(*s), Vec3::Zero());
  }
  EXPECT_EQ(read(*s, "wind.inside_solid"), 1.0);
  // In the open, below the building's top: field (west wind) plus the uniform north wind.
  place(*s, Vec3(5.0, 5.0, 12.0));
  s->step();
  EXPECT_EQ(read(*s, "wind.inside_solid"), 0.0);
  const Vec3 mean(read(*s, "wind.mean_enu_mps.x"), read(*s, "wind.mean_enu_mps.y"),
                  read(*s, "wind.mean_enu_mps.z"));
  EXPECT_NEAR(mean.x(), 5.0 * std::log(12.0 / 0.5) / std::log(20.0), 1e-3);  // log law of the file
  EXPECT_NEAR(mean.y(), -1.0, 1e-9);
  // Outside the grid (x < 0) the profile alone (field_outside: profile).
  place(*s, Vec3(-20.0, 5.0, 12.0));
  s->step();
  EXPECT_NEAR(read(*s, "wind.mean_enu_mps.x"), 0.0, 1e-12);
  EXPECT_NEAR(read(*s, "wind.mean_enu_mps.y"), -1.0, 1e-12);
}

TEST(WindFieldModule, ReplaceAndNearestFieldOptions) {
  auto s = build(wind_only(
      "{speed_mps: 3.0, from_deg: 0.0, field_file: data/wind/example_field.vtk, "
      "field_combine: replace, field_outside: nearest, field_offset_enu_m: [100.0, 0.0, 0.0]}"));
  place(*s, Vec3(105.0, 5.0, 12.0));  // grid point (5, 5, 12): the field replaces the profile
  s->step();
  EXPECT_NEAR(wind(*s).y(), 0.0, 1e-9);
  EXPECT_NEAR(wind(*s).x(), 5.0 * std::log(12.0 / 0.5) / std::log(20.0), 1e-3);
  place(*s, Vec3(50.0, 5.0, 12.0));  // west of the moved grid: its nearest face
  s->step();
  EXPECT_NEAR(wind(*s).x(), 5.0 * std::log(12.0 / 0.5) / std::log(20.0), 1e-3);
  EXPECT_NEAR(wind(*s).y(), 0.0, 1e-9);
}

TEST(WindFieldModule, ConfigErrorsNameTheFileAndKey) {
  std::string err =
      error_of(wind_only("{profile: log_law, speed_mps: 5.0, roughness_lenght_m: 0.3}"));
  EXPECT_NE(err.find("roughness_length_m"), std::string::npos) << err;
  err = error_of(wind_only("{speed_mps: 5.0, roughness_length_m: 0.3}"));  // not a log law
  EXPECT_NE(err.find("roughness_length_m"), std::string::npos) << err;
  err = error_of(wind_only("{turbulence: {intensity: light, sigma_mps: 1.0}}"));
  EXPECT_NE(err.find("inline_wind.yaml"), std::string::npos) << err;
  EXPECT_NE(err.find("at most one"), std::string::npos) << err;
  err = error_of(wind_only("{turbulence: {intensity: extreme}}"));
  EXPECT_NE(err.find("intensity"), std::string::npos) << err;
  err = error_of(wind_only("{turbulence: {model: dryden}}"));  // calm profile: no W20
  EXPECT_NE(err.find("wind at 6 m is zero"), std::string::npos) << err;
  err = error_of(wind_only(
      "{gusts: [{start_s: 1.0, duration_s: 2.0, length_m: 3.0, amplitude_enu_mps: [1, 0, 0]}]}"));
  EXPECT_NE(err.find("exactly one of duration_s and length_m"), std::string::npos) << err;
  err = error_of(wind_only("{field_file: data/wind/no_such_field.vtk}"));
  EXPECT_NE(err.find("no_such_field.vtk"), std::string::npos) << err;
  // A bad field file names itself and the line.
  err = error_of(wind_only("{field_file: scenarios/hover.yaml}"));
  EXPECT_NE(err.find("hover.yaml:1: header"), std::string::npos) << err;
}

// The S1000 hover scenario with a 5 m/s gust from the west (blowing east) between 5 and
// 13 s. Heading north, the vehicle's right is east: the gust pushes it east (downwind)
// and the ground-speed hold rolls it left (negative roll), into the wind. Flown on truth:
// the wind's effect on the vehicle is the point, not the estimator's noise.
const char* kHoverWithGust = R"(
include:
  - scenarios/hover.yaml
scenario: {duration_s: 25.0}
templates:
  s1000:
    modules:
      wind:
        type: wind_field
        rate_group: flight
        params:
          gusts: [{start_s: 5.0, duration_s: 8.0, amplitude_enu_mps: [5.0, 0.0, 0.0]}]
    connections:
      self.wind_enu_mps: wind.wind_enu_mps
      wind.truth: self.truth
      fcs.sensors: sensors.sensors
)";

struct Response {
  double max_east_m = 0.0, min_roll_rad = 0.0, max_roll_rad = 0.0;
  double time_of_min_roll_s = 0.0, east_at_gust_peak_m = 0.0, roll_before_gust_rad = 0.0;
  double max_wind_mps = 0.0;
  double final_east_m = 0.0;
};

Response fly(const std::string& yaml) {
  auto s = build(yaml, "inline_hover_gust.yaml");
  Response r;
  while (s->scheduler().tick() < s->end_tick()) {
    s->step();
    const double t = s->scheduler().time_s();
    const double east = read(*s, "uav1.truth.position_enu_m.x");
    const double roll = read(*s, "uav1.truth.roll_rad");
    if (t < 5.0) r.roll_before_gust_rad = std::max(r.roll_before_gust_rad, std::abs(roll));
    r.max_wind_mps = std::max(r.max_wind_mps, read(*s, "uav1.wind_enu_mps.x"));
    r.max_east_m = std::max(r.max_east_m, east);
    if (roll < r.min_roll_rad) {
      r.min_roll_rad = roll;
      r.time_of_min_roll_s = t;
    }
    r.max_roll_rad = std::max(r.max_roll_rad, roll);
    if (std::abs(t - 9.0) < 1e-9) r.east_at_gust_peak_m = east;
    r.final_east_m = east;
  }
  return r;
}

TEST(WindFieldScenario, GustPushesTheS1000DownwindAndItTiltsIntoTheWind) {
  const Response r = fly(kHoverWithGust);
  std::printf(
      "[hover+gust] max wind %.3f m/s, max east drift %.3f m (%.3f m at the peak), "
      "min roll %.2f deg at %.2f s, max roll %.2f deg, |roll| before %.4f deg, final east %.3f m\n",
      r.max_wind_mps, r.max_east_m, r.east_at_gust_peak_m, r.min_roll_rad * 180.0 / M_PI,
      r.time_of_min_roll_s, r.max_roll_rad * 180.0 / M_PI, r.roll_before_gust_rad * 180.0 / M_PI,
      r.final_east_m);
  EXPECT_NEAR(r.max_wind_mps, 5.0, 1e-3);   // the plant sees the gust
  EXPECT_LT(r.roll_before_gust_rad, 1e-3);  // calm before it
  EXPECT_GT(r.max_east_m, 0.5);             // pushed downwind (east): 1.16 m measured
  EXPECT_GT(r.east_at_gust_peak_m, 0.2);    // 0.50 m measured
  EXPECT_LT(r.min_roll_rad, -0.04);         // tilted into the wind (west side down): -3.65 deg
  EXPECT_LT(r.max_roll_rad, -0.5 * r.min_roll_rad);  // and mostly that way
  EXPECT_GT(r.time_of_min_roll_s, 5.0);
  EXPECT_LT(r.time_of_min_roll_s, 13.5);
  EXPECT_LT(std::abs(r.min_roll_rad), 0.5);  // and stays controlled
}

TEST(WindFieldScenario, ShippedGustAndTurbulenceScenarioRunsAndIsDeterministic) {
  sim::RunOptions options;
  options.write_outputs = false;
  options.duration_s = 12.0;
  const auto run = [&](std::uint64_t seed) {
    options.seed = seed;
    auto s =
        sim::Simulation::from_file("scenarios/wind/gust_and_turbulence.yaml", options, factory());
    std::vector<double> xs;
    while (s->scheduler().tick() < s->end_tick()) {
      s->step();
      if (s->scheduler().tick() % 100 == 0) xs.push_back(read(*s, "uav1.truth.position_enu_m.x"));
    }
    EXPECT_LT(std::abs(read(*s, "uav1.truth.roll_rad")), 0.5);
    EXPECT_GT(read(*s, "uav1.truth.position_enu_m.z"), 25.0);  // still flying near 30 m
    return xs;
  };
  const auto a = run(1), b = run(1), c = run(2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

}  // namespace
}  // namespace canyon
