// The `canyon` command line end to end: the real binary, its exit codes (0 success, 2 bad
// input, 3 failed run), its files and its output.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "canyon/config/config_tree.hpp"

namespace {

namespace fs = std::filesystem;
namespace config = canyon::config;
using ::testing::HasSubstr;

const std::string kCanyon = std::string(CANYON_BINARY_DIR) + "/bin/canyon";

struct Result {
  int exit_code = -1;
  std::string out, err;
};

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t line_count(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

/// 1-based line of the first line of `file` that starts with `prefix`; 0 if none.
int line_starting_with(const fs::path& file, const std::string& prefix) {
  std::ifstream in(file);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.rfind(prefix, 0) == 0) return n;
  }
  return 0;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("canyon_apps_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ASSERT_TRUE(fs::exists(kCanyon)) << kCanyon;
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Runs `canyon <args>` from the repository root (the test's working directory).
  Result canyon(const std::string& args) const {
    const fs::path err = dir_ / "stderr.txt";
    const std::string command = "'" + kCanyon + "' " + args + " 2> '" + err.string() + "'";
    Result r;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr) {
      ADD_FAILURE() << "popen failed: " << command;
      return r;
    }
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
    const int status = ::pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = read_text(err);
    return r;
  }

  /// `canyon trim ... --json`, parsed; a test failure unless it prints exactly one object.
  nlohmann::json trim_json(const std::string& args) const {
    const Result r = canyon("trim " + args + " --json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(line_count(r.out), 1u) << "one JSON object on one line:\n" << r.out;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(r.out);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not JSON: " << e.what() << "\n" << r.out;
    }
    EXPECT_TRUE(j.is_object());
    return j;
  }

  fs::path dir_;
};

TEST_F(Cli, RunDefaultScenarioWritesLogAndSummary) {
  const fs::path out = dir_ / "run";
  const Result r = canyon("run scenarios/default.yaml --out '" + out.string() + "' --duration 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("completed"));
  ASSERT_TRUE(fs::exists(out / "uav1" / "flight.csv"));  // a vehicle's logs go under its name
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "uav1" / "flight.csv.partial"));
  const nlohmann::json summary = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(summary["status"], "completed");
  EXPECT_EQ(summary["duration_s"].get<double>(), 2.0);
  EXPECT_EQ(summary["base_ticks"].get<int>(), 2000);
  // The standard flight log (scenarios/fragments/flight_logs.yaml) is 50 Hz:
  // header + t = 0 + 100 rows.
  EXPECT_EQ(line_count(read_text(out / "uav1" / "flight.csv")), 102u);
  // Two seconds do not fly the mission: the run completed, the mission did not, and both
  // the summary and the console say so.
  EXPECT_EQ(summary["mission_complete"], false);
  EXPECT_THAT(summary["mission_incomplete_reason"][0].get<std::string>(), HasSubstr("uav1.fms: mission 'city_block_loop'"));
  EXPECT_THAT(r.err, HasSubstr("mission_complete: false"));
  bool listed = false;
  for (const auto& log : summary["logs"]) {
    if (log["file"] != "uav1/flight.csv") continue;
    listed = true;
    EXPECT_EQ(log["rows"].get<int>(), 101);
  }
  EXPECT_TRUE(listed);
}

TEST_F(Cli, BadFleetInputExitsTwoNamingFileLineAndKey) {
  // A template that does not exist, a separation threshold in feet, more vehicles than the
  // sites' pads: each a clean error with file, line and key, exit 2, and no files written.
  const struct {
    const char* yaml;
    const char* expected;
  } cases[] = {
      {"vehicles:\n  uav1: {template: s900}\n", "unknown vehicle template 's900'"},
      {"separation: {horizontal_nmac_ft: 50}\n", "horizontal_nmac_m"},
      {"sites: {a: [0, 0]}\nfleets:\n  f: {template: s1000, count: 3, placement: {sites: {per_site: 2}}}\n",
       "3 vehicles but only 2 placement slots"},
  };
  int k = 0;
  for (const auto& c : cases) {
    const fs::path scenario = dir_ / ("bad_fleet_" + std::to_string(k++) + ".yaml");
    std::ofstream(scenario) << "include: [" << (fs::current_path() / "scenarios/default.yaml").string() << "]\n" << c.yaml;
    const fs::path out = dir_ / "bad_fleet_out";
    const Result r = canyon("run '" + scenario.string() + "' --out '" + out.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << c.yaml << r.err;
    EXPECT_THAT(r.err, HasSubstr(scenario.string() + ":")) << c.yaml;
    EXPECT_THAT(r.err, HasSubstr(c.expected)) << c.yaml;
    EXPECT_FALSE(fs::exists(out / "summary.json")) << c.yaml;
  }
}

TEST_F(Cli, RunWithUnknownKeyExitsTwoNamingFileLineAndKey) {
  const fs::path scenario = dir_ / "typo.yaml";
  std::ofstream(scenario) << "include: [scenarios/default.yaml]\n"
                             "scenario:\n"
                             "  sed: 4\n";
  const fs::path out = dir_ / "run";
  const Result r = canyon("run '" + scenario.string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr(scenario.string() + ":3:"));
  EXPECT_THAT(r.err, HasSubstr("scenario.sed"));
  EXPECT_THAT(r.err, HasSubstr("did you mean 'seed'"));
  EXPECT_FALSE(fs::exists(out / "uav1" / "flight.csv"));
}

TEST_F(Cli, BadInputOnTheCommandLineExitsTwo) {
  Result r = canyon("run scenarios/default.yaml --out '" + (dir_ / "a").string() +
                    "' --set uav1.paylod_kg=2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--set"));
  EXPECT_THAT(r.err, HasSubstr("did you mean 'uav1.payload_kg'"));

  r = canyon("run scenarios/no_such_scenario.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("scenarios/no_such_scenario.yaml"));

  r = canyon("run scenarios/default.yaml --no-such-option");
  EXPECT_EQ(r.exit_code, 2);

  r = canyon("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(Cli, FailedRunExitsThreeAndLeavesPartialLogs) {
  const fs::path out = dir_ / "run";
  const Result r = canyon("run scenarios/default.yaml --out '" + out.string() +
                          "' --duration 1 --set uav1.initial.velocity_enu_mps.x=1e300");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("run failed"));
  EXPECT_FALSE(fs::exists(out / "uav1" / "flight.csv"));
  EXPECT_TRUE(fs::exists(out / "uav1" / "flight.csv.partial"));
  const nlohmann::json summary = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_THAT(summary["diagnostic"].get<std::string>(), HasSubstr("non-finite"));
}

TEST_F(Cli, SetOfAConfigKeyChangesTheRun) {
  const fs::path out = dir_ / "run";
  const Result r = canyon("run scenarios/default.yaml --quiet --out '" + out.string() +
                          "' --set scenario.duration_s=1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << "--quiet prints only errors: " << r.out;
  const nlohmann::json summary = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(summary["duration_s"].get<double>(), 1.0);
}

/// Rotor count, disk area and pack data of a vehicle file, read with the config layer.
struct VehicleFacts {
  int rotors = 0;
  double disk_area_m2 = 0.0;
  double pack_energy_max_J = 0.0;  ///< capacity x cells x highest open-circuit voltage
  double reference_area_m2 = 0.0, cd0 = 0.0;
};

VehicleFacts read_vehicle(const std::string& file) {
  VehicleFacts f;
  const config::Node doc = config::load_file(file);
  const config::Node& v = *doc.find("vehicle");
  const config::Node& rotors = *v.find("rotors");
  f.rotors = config::decode<int>(*rotors.find("count"));
  const config::Node prop =
      config::load_file(config::decode<std::string>(*rotors.find("propeller_file")));
  const double d = config::decode<double>(*prop.find("rotor_aero")->find("diameter_m"));
  f.disk_area_m2 = std::numbers::pi * d * d / 4.0;
  const config::Node& battery = *v.find("battery");
  const config::Node cell_doc =
      config::load_file(config::decode<std::string>(*battery.find("cell_file")));
  const config::Node& cell = *cell_doc.find("cell");
  const double capacity_Ah = config::decode<double>(*cell.find("capacity_Ah"));
  const double max_ocv_V = config::decode<double>(cell.find("ocv_V_vs_dod")->items()[0].items()[1]);
  f.pack_energy_max_J = capacity_Ah * 3600.0 * max_ocv_V *
                        config::decode<double>(*battery.find("cells_series")) *
                        config::decode<double>(*battery.find("cells_parallel"));
  const config::Node& high = *v.find("aero")->find("high");
  f.reference_area_m2 = config::decode<double>(*high.find("reference_area_m2"));
  f.cd0 = config::decode<double>(*high.find("cd0"));
  return f;
}

constexpr double kG = 9.80665;
constexpr double kRhoSeaLevel = 1.225;  // ISA, altitude 0 (trim's default)

TEST_F(Cli, TrimHoverJsonIsPhysicallySane) {
  const std::string file = "data/vehicles/dji_s1000.yaml";
  const VehicleFacts v = read_vehicle(file);
  ASSERT_GT(v.rotors, 0);
  const double mass_kg = 8.0;
  const nlohmann::json j = trim_json(file + " --mass-kg 8");
  for (const char* key : {"electrical_power_W", "throttle", "rotor_speed_radps", "endurance_s",
                          "mechanical_power_W", "thrust_per_rotor_N", "pitch_deg", "roll_deg"}) {
    ASSERT_TRUE(j.contains(key) && j[key].is_number()) << key;
  }
  EXPECT_EQ(j["status"], "converged");
  const double throttle = j["throttle"];
  EXPECT_GT(throttle, 0.0);
  EXPECT_LT(throttle, 1.0);
  EXPECT_GT(j["rotor_speed_radps"].get<double>(), 0.0);
  EXPECT_NEAR(j["rotor_speed_rpm"].get<double>(),
              j["rotor_speed_radps"].get<double>() * 30.0 / std::numbers::pi, 1e-9);

  // Hover: the rotors carry the weight, the attitude is level.
  const double weight_N = mass_kg * kG;
  const double thrust_per_rotor_N = j["thrust_per_rotor_N"];
  EXPECT_NEAR(v.rotors * thrust_per_rotor_N, weight_N, 1e-6 * weight_N);
  EXPECT_NEAR(j["pitch_deg"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(j["roll_deg"].get<double>(), 0.0, 1e-6);

  // Momentum theory: ideal hover power T^1.5 / sqrt(2 rho A) per rotor is a lower bound; a
  // real propulsion chain needs more, but not more than three times as much.
  const double ideal_W =
      v.rotors * std::pow(thrust_per_rotor_N, 1.5) / std::sqrt(2.0 * kRhoSeaLevel * v.disk_area_m2);
  const double electrical_W = j["electrical_power_W"];
  const double mechanical_W = j["mechanical_power_W"];
  EXPECT_GT(electrical_W, ideal_W);
  EXPECT_LT(electrical_W, 3.0 * ideal_W);
  EXPECT_GT(mechanical_W, ideal_W) << "figure of merit above 1";
  EXPECT_LT(mechanical_W, electrical_W) << "motor and ESC losses";
  const double efficiency = j["propulsion_efficiency"];
  EXPECT_NEAR(efficiency, mechanical_W / electrical_W, 1e-12);

  // Endurance at constant power cannot exceed the pack's energy.
  const double endurance_s = j["endurance_s"];
  EXPECT_GT(endurance_s, 0.0);
  EXPECT_LE(endurance_s * electrical_W, v.pack_energy_max_J);
  EXPECT_GT(endurance_s * electrical_W, 0.5 * v.pack_energy_max_J);
  EXPECT_NEAR(j["endurance_min"].get<double>(), endurance_s / 60.0, 1e-9);
  std::printf(
      "[ info ] hover trim 8 kg: throttle %.4f, %.1f W electrical, %.1f W shaft, ideal %.1f W, "
      "%.1f min\n",
      throttle, electrical_W, mechanical_W, ideal_W, endurance_s / 60.0);
}

TEST_F(Cli, TrimForwardFlightPitchesNoseDownAndIsConsistent) {
  const std::string file = "data/vehicles/dji_s1000.yaml";
  const VehicleFacts v = read_vehicle(file);
  const double mass_kg = 8.0, airspeed_mps = 10.0;
  const nlohmann::json hover = trim_json(file + " --mass-kg 8");
  const nlohmann::json j = trim_json(file + " --mass-kg 8 --airspeed-mps 10");
  EXPECT_EQ(j["status"], "converged");
  const double pitch_rad = j["pitch_deg"].get<double>() * std::numbers::pi / 180.0;
  EXPECT_LT(pitch_rad, 0.0) << "nose down to tilt thrust forward against drag";
  EXPECT_NEAR(j["roll_deg"].get<double>(), 0.0, 0.5);
  EXPECT_LT(j["throttle"].get<double>(), 1.0);

  // Force balance: the thrust's vertical part carries the weight (airframe lift and the
  // drag's vertical part are small), its horizontal part balances a drag of the order of
  // q S CD0.
  const double total_thrust_N = v.rotors * j["thrust_per_rotor_N"].get<double>();
  const double weight_N = mass_kg * kG;
  EXPECT_NEAR(total_thrust_N * std::cos(pitch_rad), weight_N, 0.05 * weight_N);
  const double drag_N = total_thrust_N * std::sin(-pitch_rad);
  const double q_S_cd0 =
      0.5 * kRhoSeaLevel * airspeed_mps * airspeed_mps * v.reference_area_m2 * v.cd0;
  EXPECT_GT(drag_N, 0.5 * q_S_cd0);
  EXPECT_LT(drag_N, 2.0 * q_S_cd0);
  EXPECT_GT(total_thrust_N, weight_N) << "the tilted thrust vector is longer than the weight";

  // Power: ideal (Glauert) forward-flight power of the tilted disks, parasite D V plus
  // induced T v_i with v_i = v_h^2 / sqrt((V cos a)^2 + (V sin a + v_i)^2), is a lower bound.
  const double t_rotor = total_thrust_N / v.rotors;
  const double vh2 = t_rotor / (2.0 * kRhoSeaLevel * v.disk_area_m2);
  const double v_axial = airspeed_mps * std::sin(-pitch_rad),
               v_edge = airspeed_mps * std::cos(pitch_rad);
  double v_i = std::sqrt(vh2);
  for (int k = 0; k < 200; ++k) v_i = vh2 / std::hypot(v_edge, v_axial + v_i);
  const double ideal_forward_W = total_thrust_N * (v_axial + v_i);
  const double mechanical_W = j["mechanical_power_W"], electrical_W = j["electrical_power_W"];
  EXPECT_GT(mechanical_W, ideal_forward_W);
  EXPECT_LT(electrical_W, 3.0 * ideal_forward_W);
  EXPECT_LT(mechanical_W, electrical_W);
  EXPECT_GT(j["endurance_s"].get<double>(), 0.0);
  // More electrical power means less endurance, in either direction.
  const double hover_W = hover["electrical_power_W"];
  EXPECT_EQ(electrical_W > hover_W,
            j["endurance_s"].get<double>() < hover["endurance_s"].get<double>());

  const double ideal_hover_W = v.rotors * std::pow(weight_N / v.rotors, 1.5) /
                               std::sqrt(2.0 * kRhoSeaLevel * v.disk_area_m2);
  std::printf(
      "[ info ] trim 8 kg at 10 m/s: pitch %.2f deg, %.1f W electrical (hover %.1f W), shaft %.1f "
      "W; "
      "ideal forward %.1f W vs ideal hover %.1f W\n",
      j["pitch_deg"].get<double>(), electrical_W, hover_W, mechanical_W, ideal_forward_W,
      ideal_hover_W);
}

TEST_F(Cli, TrimWithMassBelowTheAirframeExitsTwo) {
  const Result r = canyon("trim data/vehicles/dji_s1000.yaml --mass-kg 3 --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--mass-kg"));
  EXPECT_THAT(r.err, HasSubstr("airframe"));
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(canyon("trim data/vehicles/no_such_vehicle.yaml --mass-kg 8").exit_code, 2);
  EXPECT_EQ(canyon("trim data/vehicles/dji_s1000.yaml --mass-kg 8 --soc 1.5").exit_code, 2);
}

TEST_F(Cli, ListShowsTheModuleTypes) {
  const Result r = canyon("list");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("multicopter_plant"));
  EXPECT_THAT(r.out, HasSubstr("motor_command_profile"));
  EXPECT_THAT(r.out, HasSubstr("[built-in]"));
}

TEST_F(Cli, ListMatchShowsOnlyMatchingVariables) {
  const Result r = canyon("list scenarios/default.yaml --match 'uav1.rotor*'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("uav1.rotor3.speed_radps"));
  EXPECT_THAT(r.out, HasSubstr("rad/s"));
  // After the "variables" heading, every line is a uav1.rotor* variable.
  const std::string variables = r.out.substr(r.out.find("variables"));
  std::istringstream lines(variables);
  std::string line;
  std::getline(lines, line);  // the heading
  int count = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(line.find("  uav1.rotor"), 0u) << line;
    ++count;
  }
  EXPECT_GE(count, 8 * 3) << "speed, current and thrust of eight rotors at least";
  EXPECT_EQ(r.out.find("uav1.truth."), std::string::npos);
}

TEST_F(Cli, DescribeShowsEachValueWithItsSourceFileAndLine) {
  const Result r = canyon("describe scenarios/default.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The scenario's own name line (it overrides the included files' names).
  const int name_line = line_starting_with("scenarios/default.yaml", "  name: ");
  ASSERT_GT(name_line, 0);
  std::string name_text;
  {
    std::ifstream in("scenarios/default.yaml");
    for (int n = 1; n <= name_line; ++n) std::getline(in, name_text);
  }
  std::string name = name_text.substr(std::string("  name: ").size());
  name = name.substr(0, name.find("  #"));
  EXPECT_THAT(r.out, HasSubstr("scenario.name: " + name +
                               "  # scenarios/default.yaml:" + std::to_string(name_line) + "\n"));
  // A value from an included fragment names the fragment.
  const int rate_line =
      line_starting_with("scenarios/fragments/desktop_sim.yaml", "  base_rate_hz:");
  ASSERT_GT(rate_line, 0);
  EXPECT_THAT(r.out,
              HasSubstr("scenario.base_rate_hz: 1000  # scenarios/fragments/desktop_sim.yaml:" +
                        std::to_string(rate_line) + "\n"));
  // Then the rate groups with their modules in execution order.
  EXPECT_THAT(r.out, HasSubstr("# rate groups"));
  EXPECT_THAT(r.out, HasSubstr("flight: 100 Hz (every 10 base ticks)"));
  EXPECT_THAT(r.out, HasSubstr("uav1 (multicopter_plant)"));
}

TEST_F(Cli, DescribeOfAMissingFileExitsTwo) {
  const Result r = canyon("describe scenarios/no_such.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("scenarios/no_such.yaml"));
}

TEST_F(Cli, WorldLoadsTheHelsinkiExtractAndExportsIt) {
  const fs::path obj = dir_ / "helsinki.obj", geojson = dir_ / "helsinki.geojson";
  const Result r = canyon("world data/cities/helsinki_center_2019.osm.pbf --obj " + obj.string() + " --geojson " +
                          geojson.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("542 buildings"));
  EXPECT_GT(fs::file_size(obj), 100000u);
  EXPECT_THAT(read_text(geojson), HasSubstr("FeatureCollection"));
  const Result p = canyon("world procedural --seed 3");
  EXPECT_EQ(p.exit_code, 0) << p.err;
  EXPECT_THAT(p.out, HasSubstr("buildings"));
  const Result bad = canyon("world data/cities/no_such_city.osm");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("no_such_city.osm"));
}

}  // namespace
