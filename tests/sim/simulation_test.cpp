// Whole scenarios from inline YAML: building, running, `--set`, logs and the run summary,
// determinism across runs and thread counts, and the errors of bad scenarios (each naming
// file, line and key).

#include "canyon/sim/simulation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "canyon/core/error.hpp"
#include "canyon/messages/vehicle_messages.hpp"

namespace canyon::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kExamplePlugin =
    std::string(CANYON_BINARY_DIR) + "/lib/libcanyon_example_plugin.so";

/// Constant throttle on every motor until `nan_after_s`, NaN from then on: drives the plant
/// to a non-finite state.
class NanCommands final : public runtime::Module {
 public:
  explicit NanCommands(runtime::ModuleSpec& spec)
      : Module(spec.name),
        commands_(declare_output<msg::ActuatorCommands>("commands", "1", "throttle, then NaN")) {
    throttle_ = spec.params.required<double>("throttle", {.min = 0.0, .max = 1.0});
    nan_after_s_ = spec.params.required<double>("nan_after_s", {.min = 0.0});
  }
  std::string_view type_name() const override { return "test_nan_commands"; }
  void initialize(const runtime::InitContext&) override { write(throttle_); }
  void step(const runtime::StepContext& ctx) override {
    write(ctx.time_s >= nan_after_s_ ? std::numeric_limits<double>::quiet_NaN() : throttle_);
  }

 private:
  void write(double u) { commands_.value().motor.fill(u); }
  runtime::Output<msg::ActuatorCommands>& commands_;
  double throttle_ = 0.0, nan_after_s_ = 0.0;
};

/// Base throttle plus Gaussian noise from the module's own RNG stream: makes the seed
/// matter, so that "same seed, same bytes" is a real check.
class NoisyThrottle final : public runtime::Module {
 public:
  explicit NoisyThrottle(runtime::ModuleSpec& spec)
      : Module(spec.name),
        commands_(declare_output<msg::ActuatorCommands>("commands", "1", "noisy throttle")) {
    base_ = spec.params.required<double>("base_throttle", {.min = 0.0, .max = 1.0});
    sigma_ = spec.params.required<double>("sigma", {.min = 0.0});
    motors_ = spec.params.required<int>("motors", {.min = 1, .max = msg::kMaxRotors});
  }
  std::string_view type_name() const override { return "test_noisy_throttle"; }
  void initialize(const runtime::InitContext& ctx) override {
    engine_.seed(ctx.seed);
    step({});
  }
  void step(const runtime::StepContext&) override {
    std::normal_distribution<double> noise(0.0, sigma_);
    for (int i = 0; i < motors_; ++i) {
      commands_.value().motor[static_cast<std::size_t>(i)] =
          std::clamp(base_ + noise(engine_), 0.0, 1.0);
    }
  }

 private:
  runtime::Output<msg::ActuatorCommands>& commands_;
  RandomEngine engine_;
  double base_ = 0.0, sigma_ = 0.0;
  int motors_ = 0;
};

/// A module with a bool and an int parameter, to check how `set:` and `--set` write them.
class Flags final : public runtime::Module {
 public:
  explicit Flags(runtime::ModuleSpec& spec) : Module(spec.name) {
    declare_parameter({"armed", "", "a boolean parameter"}, &armed_);
    declare_parameter({"count", "", "an integer parameter", 0.0, 10.0}, &count_);
  }
  std::string_view type_name() const override { return "test_flags"; }
  void step(const runtime::StepContext&) override {}

 private:
  bool armed_ = false;
  int count_ = 0;
};

std::unique_ptr<runtime::ModuleFactory> make_factory() {
  auto factory = std::make_unique<runtime::ModuleFactory>();
  register_builtin_modules(*factory);
  factory->register_type(
      "test_nan_commands", "test: throttle then NaN",
      [](runtime::ModuleSpec& spec) { return std::make_unique<NanCommands>(spec); });
  factory->register_type(
      "test_noisy_throttle", "test: seeded noisy throttle",
      [](runtime::ModuleSpec& spec) { return std::make_unique<NoisyThrottle>(spec); });
  factory->register_type("test_flags", "test: bool and int parameters",
                         [](runtime::ModuleSpec& spec) { return std::make_unique<Flags>(spec); });
  return factory;
}

/// A fresh output directory per test, removed afterwards.
class SimTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("canyon_sim_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunOptions options(const std::string& sub = "out") const {
    RunOptions o;
    o.out_dir = dir_ / sub;
    return o;
  }
  std::unique_ptr<Simulation> build(const std::string& yaml, const RunOptions& o,
                                    const std::string& name = "inline.yaml") {
    return Simulation::from_string(yaml, name, o, *factory_);
  }

  fs::path dir_;
  std::unique_ptr<runtime::ModuleFactory> factory_ = make_factory();
};

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json read_json(const fs::path& file) { return nlohmann::json::parse(read_text(file)); }

std::size_t line_count(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

bool has_partial_file(const fs::path& dir) {
  if (!fs::exists(dir)) return false;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".partial") return true;
  }
  return false;
}

/// `text` with `from` (which must occur) replaced by `to`.
std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "'" << from << "' is not in the scenario";
    return text;
  }
  return text.replace(at, from.size(), to);
}

/// 1-based line of the first line containing `needle`.
int line_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  if (at == std::string::npos) {
    ADD_FAILURE() << "'" << needle << "' is not in the scenario";
    return 0;
  }
  return 1 + static_cast<int>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

/// S1000 at 10 m on a constant (trim) throttle, open loop: the smallest real scenario.
const std::string kHover = R"(scenario:
  name: hover
  duration_s: 3
  seed: 5
rate_groups:
  flight: {rate_hz: 100}
modules:
  uav1:
    type: multicopter_plant
    rate_group: flight
    params:
      vehicle_file: data/vehicles/dji_s1000.yaml
      initial: {position_enu_m: [0, 0, 10], rotor_speed: hover}
  commands:
    type: motor_command_profile
    rate_group: flight
    params: {motors: 8, profile: [[0, 0.468], [10, 0.468]]}
connections:
  uav1.actuators: commands.commands
set:
  uav1.initial.battery_soc: 1.0
logs:
  flight:
    file: flight.csv
    rate_hz: 50
    variables: [uav1.truth.position_enu_m.*, uav1.rotor*.speed_radps, uav1.truth.battery_soc]
)";

/// Three rate groups at different rates, a seeded noise source, cross-group connections:
/// exercises the worker pool.
const std::string kMultiRate = R"(scenario:
  name: multirate
  duration_s: 2
  seed: 11
rate_groups:
  flight: {rate_hz: 100}
  control: {rate_hz: 50, offset_ticks: 3}
  sensing: {rate_hz: 200}
modules:
  uav1:
    type: multicopter_plant
    rate_group: flight
    params:
      vehicle_file: data/vehicles/dji_s1000.yaml
      initial: {position_enu_m: [0, 0, 10]}
  noise:
    type: test_noisy_throttle
    rate_group: control
    params: {motors: 8, base_throttle: 0.47, sigma: 0.02}
  sensors1:
    type: truth_sensor_facade
    rate_group: sensing
connections:
  uav1.actuators: noise.commands
  sensors1.truth: uav1.truth
logs:
  flight:
    file: flight.csv
    rate_hz: 100
    variables:
      - uav1.truth.position_enu_m.*
      - uav1.truth.attitude_enu_flu.*
      - uav1.rotor*.speed_radps
      - uav1.rotor*.throttle
      - sensors1.sensors.altitude_agl_m
)";

double final_altitude_m(Simulation& sim) {
  return sim.scheduler().registry().find("uav1.truth.position_enu_m.z")->read();
}

/// The example plugin's chirp on the S1000's throttles.
const std::string kChirp = R"(scenario: {name: chirp, duration_s: 2}
plugins: [libcanyon_example_plugin.so]
rate_groups:
  flight: {rate_hz: 100}
modules:
  uav1:
    type: multicopter_plant
    rate_group: flight
    params: {vehicle_file: data/vehicles/dji_s1000.yaml, initial: {position_enu_m: [0, 0, 10]}}
  chirp:
    type: chirp_throttle
    rate_group: flight
    params: {motors: 8, base_throttle: 0.468, amplitude: 0.05}
connections:
  uav1.actuators: chirp.commands
)";

/// Fills a stretch of stack with 0xFF (a NaN pattern) before a build.
[[gnu::noinline]] void dirty_stack() {
  volatile unsigned char junk[65536];
  for (auto& b : junk) b = 0xFF;
}

// BUG (src/canyon/models/vehicle/multicopter_plant.cpp, the `wind_enu_mps` input, and
// src/canyon/runtime/module.hpp, the `T{}` defaults): the plant's unconnected wind input is
// documented as zero but is an uninitialised Eigen::Vector3d. In a scenario that loads a
// plugin the garbage is often NaN or huge and the plant fails at its first step:
// `canyon run` of the kChirp scenario failed 6 times in 20 and the same
// scenario with motor_command_profile (still listing the plugin) 11 times in 30, always
// with "uav1: non-finite state at t = 0.01 s (step 1)". What the garbage is depends on
// what ran before, so this test catches it in about half of the suite's runs; the
// deterministic exposure is Ports.UnconnectedVectorInputWithoutFallbackReadsZero in
// runtime_test. This test fails (often) until the input starts at zero.
TEST_F(SimTest, UnconnectedWindInputOfThePlantIsZero) {
  RunOptions o = options();
  o.write_outputs = false;
  // Several builds (about 1 ms each) for more chances to catch the garbage.
  for (int attempt = 0; attempt < 40; ++attempt) {
    dirty_stack();
    auto sim = build(kChirp, o);
    const runtime::Registry& reg = sim->scheduler().registry();
    for (const char* axis : {"x", "y", "z"}) {
      const std::string path = std::string("uav1.wind_enu_mps.") + axis;
      ASSERT_NE(reg.find(path), nullptr) << path;
      ASSERT_EQ(reg.find(path)->read(), 0.0) << path << ", attempt " << attempt;
    }
  }
}

TEST_F(SimTest, DefaultScenarioFileRunsAndWritesItsLogsAndSummary) {
  auto sim = Simulation::from_file("scenarios/default.yaml", options(), *factory_);
  ASSERT_EQ(sim->run(), RunStatus::kCompleted);
  const fs::path out = dir_ / "out";
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(has_partial_file(out));
  const nlohmann::json summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["status"], "completed");
  EXPECT_EQ(summary["scenario"], sim->name());
  EXPECT_FALSE(summary.contains("diagnostic"));
  EXPECT_EQ(summary["duration_s"].get<double>(), sim->duration_s());
  EXPECT_EQ(summary["base_ticks"].get<std::int64_t>(), sim->end_tick());

  // Every log of the scenario: one row at t = 0 plus one per log period, plus the header,
  // and the same row count in the summary.
  const config::Node* logs = sim->config().find("logs");
  ASSERT_NE(logs, nullptr);
  ASSERT_EQ(summary["logs"].size(), logs->entries().size());
  bool has_flight_csv = false;
  for (const auto& [log_name, log] : logs->entries()) {
    const std::string file = log.find("file") ? log.find("file")->text() : log_name + ".csv";
    has_flight_csv = has_flight_csv || file == "uav1/flight.csv";  // a vehicle's logs go under its name
    const double rate_hz = std::stod(log.find("rate_hz")->text());
    const auto rows = static_cast<std::size_t>(std::llround(sim->duration_s() * rate_hz)) + 1;
    ASSERT_TRUE(fs::exists(out / file)) << file;
    const std::string csv = read_text(out / file);
    EXPECT_EQ(line_count(csv), rows + 1) << file;
    EXPECT_EQ(csv.rfind("time,", 0), 0u) << file;
    bool listed = false;
    for (const auto& entry : summary["logs"]) {
      if (entry["file"] == file) {
        listed = true;
        EXPECT_EQ(entry["rows"].get<std::size_t>(), rows) << file;
      }
    }
    EXPECT_TRUE(listed) << file;
  }
  EXPECT_TRUE(has_flight_csv);
  EXPECT_THAT(read_text(out / "uav1" / "flight.csv").substr(0, 200),
              HasSubstr("uav1.truth.position_enu_m.x"));

  // Rate-group step counts: runs at offset, offset + period, ... before the end tick.
  for (const auto& g : sim->scheduler().rate_groups()) {
    const std::int64_t steps =
        (sim->end_tick() - g->offset_ticks + g->period_ticks - 1) / g->period_ticks;
    EXPECT_EQ(summary["rate_groups"][g->name]["steps"].get<std::int64_t>(), steps) << g->name;
  }
  EXPECT_TRUE(summary["metrics"].contains("uav1.final_altitude_m"));
}

TEST_F(SimTest, SameSeedGivesByteIdenticalLogsAcrossRunsAndWorkerCounts) {
  auto run_csv = [&](const std::string& sub, int workers, std::optional<std::uint64_t> seed) {
    RunOptions o = options(sub);
    o.workers = workers;
    o.seed = seed;
    auto sim = build(kMultiRate, o);
    EXPECT_EQ(sim->run(), RunStatus::kCompleted);
    return read_text(dir_ / sub / "flight.csv");
  };
  const std::string first = run_csv("a", 1, std::nullopt);
  ASSERT_EQ(line_count(first), 2u + 200u);
  EXPECT_EQ(run_csv("b", 1, std::nullopt), first);
  EXPECT_EQ(run_csv("c", 2, std::nullopt), first);
  EXPECT_EQ(run_csv("d", 4, std::nullopt), first);
  EXPECT_NE(run_csv("e", 2, 12), first) << "the seed must reach the noise module";
  EXPECT_EQ(run_csv("f", 1, 11), first) << "RunOptions.seed 11 equals scenario.seed 11";
}

TEST_F(SimTest, WorkersFromTheScenarioFileGiveTheSameBytes) {
  RunOptions o = options("one");
  auto one = build(kMultiRate, o);
  ASSERT_EQ(one->run(), RunStatus::kCompleted);
  auto two = build(with(kMultiRate, "  seed: 11\n", "  seed: 11\n  workers: 2\n"), options("two"));
  ASSERT_EQ(two->run(), RunStatus::kCompleted);
  EXPECT_EQ(read_text(dir_ / "two" / "flight.csv"), read_text(dir_ / "one" / "flight.csv"));
}

TEST_F(SimTest, SummaryCountsRateGroupStepsWithOffsets) {
  auto sim = build(kMultiRate, options());
  ASSERT_EQ(sim->run(), RunStatus::kCompleted);
  const nlohmann::json summary = read_json(dir_ / "out" / "summary.json");
  EXPECT_EQ(summary["rate_groups"]["control"]["steps"].get<int>(), 100);  // ticks 3, 23, ..., 1983
  EXPECT_EQ(summary["rate_groups"]["flight"]["steps"].get<int>(), 200);
  EXPECT_EQ(summary["rate_groups"]["sensing"]["steps"].get<int>(), 400);
  EXPECT_EQ(summary["metrics"]["uav1.dynamics_steps"].get<double>(), 200.0);
  EXPECT_EQ(summary["seed"].get<int>(), 11);
  EXPECT_EQ(summary["base_rate_hz"].get<int>(), 1000);
}

TEST_F(SimTest, SetPayloadChangesTheFinalAltitudeOfAnOpenLoopHover) {
  RunOptions base = options();
  base.write_outputs = false;
  auto nominal = build(kHover, base);
  const double nominal_payload = nominal->scheduler().registry().find("uav1.payload_kg")->read();
  ASSERT_NE(nominal_payload, 2.0);
  ASSERT_EQ(nominal->run(), RunStatus::kCompleted);
  const double z_nominal = final_altitude_m(*nominal);
  EXPECT_NEAR(z_nominal, 10.0, 1.0) << "the profile's throttle is the trim of the nominal mass";

  RunOptions heavy_options = base;
  heavy_options.sets = {"uav1.payload_kg=2"};
  auto heavy = build(kHover, heavy_options);
  EXPECT_EQ(heavy->scheduler().registry().find("uav1.payload_kg")->read(), 2.0);
  ASSERT_EQ(heavy->run(), RunStatus::kCompleted);
  EXPECT_LT(final_altitude_m(*heavy), z_nominal - 1.0) << "more mass on the same throttle sinks";
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "write_outputs = false writes nothing";
}

TEST_F(SimTest, CommandLineSetOverridesTheScenarioSetBlock) {
  RunOptions o = options();
  o.write_outputs = false;
  auto from_file = build(with(kHover, "  uav1.initial.battery_soc: 1.0\n",
                              "  uav1.initial.battery_soc: 1.0\n  uav1.payload_kg: 3\n"),
                         o);
  EXPECT_EQ(from_file->scheduler().registry().find("uav1.payload_kg")->read(), 3.0);
  o.sets = {"uav1.payload_kg=2.5", "uav1.initial.battery_soc=0.5"};
  auto overridden = build(with(kHover, "  uav1.initial.battery_soc: 1.0\n",
                               "  uav1.initial.battery_soc: 1.0\n  uav1.payload_kg: 3\n"),
                          o);
  EXPECT_EQ(overridden->scheduler().registry().find("uav1.payload_kg")->read(), 2.5);
  ASSERT_EQ(overridden->run(), RunStatus::kCompleted);
  EXPECT_LT(overridden->scheduler().registry().find("uav1.truth.battery_soc")->read(), 0.5);
}

TEST_F(SimTest, SetOfAConfigKeyEditsTheScenario) {
  RunOptions o = options();
  o.sets = {"scenario.duration_s=1"};
  auto sim = build(kHover, o);
  EXPECT_EQ(sim->duration_s(), 1.0);
  EXPECT_EQ(sim->end_tick(), 1000);
  ASSERT_EQ(sim->run(), RunStatus::kCompleted);
  EXPECT_EQ(line_count(read_text(dir_ / "out" / "flight.csv")), 1u + 51u);
  const nlohmann::json summary = read_json(dir_ / "out" / "summary.json");
  EXPECT_EQ(summary["duration_s"].get<double>(), 1.0);

  // Config keys reach module configuration too (not only registry variables), and
  // RunOptions.duration_s wins over the file.
  RunOptions o2 = options("two");
  o2.write_outputs = false;
  o2.sets = {"modules.commands.params.profile=[[0, 0.0], [10, 0.0]]"};
  o2.duration_s = 0.5;
  auto falling = build(kHover, o2);
  EXPECT_EQ(falling->end_tick(), 500);
  ASSERT_EQ(falling->run(), RunStatus::kCompleted);
  EXPECT_LT(final_altitude_m(*falling), 9.0) << "zero throttle falls";
}

TEST_F(SimTest, BadCommandLineSetsAreInputErrorsNamingTheSetting) {
  RunOptions o = options();
  o.write_outputs = false;
  auto message = [&](const std::string& assignment) {
    RunOptions with_set = o;
    with_set.sets = {assignment};
    try {
      build(kHover, with_set);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << assignment << " was accepted";
    return std::string();
  };
  std::string msg = message("uav1.paylod_kg=2");
  EXPECT_THAT(msg, HasSubstr("--set"));
  EXPECT_THAT(msg, HasSubstr("uav1.paylod_kg"));
  EXPECT_THAT(msg, HasSubstr("did you mean 'uav1.payload_kg'"));
  msg = message("uav1.payload_kg=heavy");
  EXPECT_THAT(msg, HasSubstr("--set"));
  EXPECT_THAT(msg, HasSubstr("heavy"));
  EXPECT_THAT(message("uav1.payload_kg"), HasSubstr("path=value"));
  EXPECT_THAT(message("uav1.payload_kg=-1"), HasSubstr("outside its range"));
  EXPECT_THAT(message("uav1.payload_kg=nan"), HasSubstr("finite"));
  EXPECT_THAT(message("uav1.truth.position_enu_m.z=1"), HasSubstr("cannot be set"));
  msg = message("scenario.duration_s=soon");
  EXPECT_THAT(msg, HasSubstr("--set"));
  EXPECT_THAT(msg, HasSubstr("scenario.duration_s"));
  EXPECT_THAT(msg, HasSubstr("expected a number"));
}

const std::string kFlags = R"(scenario: {name: flags, duration_s: 0.1}
rate_groups:
  g: {rate_hz: 100}
modules:
  flags: {type: test_flags, rate_group: g}
)";

TEST_F(SimTest, CommandLineSetWritesBoolAndIntParameters) {
  RunOptions o = options();
  o.write_outputs = false;
  o.sets = {"flags.armed=true", "flags.count=3"};
  auto sim = build(kFlags, o);
  EXPECT_EQ(sim->scheduler().registry().find("flags.armed")->read(), 1.0);
  EXPECT_EQ(sim->scheduler().registry().find("flags.count")->read(), 3.0);
  o.sets = {"flags.count=2.5"};
  EXPECT_THROW(build(kFlags, o), InputError);
  o.sets = {"flags.armed=2"};
  EXPECT_THROW(build(kFlags, o), InputError);
}

// Regression (found by this test, fixed in fabc104): `set:` values used to be read as
// numbers only ("expected a number, got 'true'"), unlike `--set`.
TEST_F(SimTest, SetBlockWritesBoolParametersWithTrueAndFalse) {
  RunOptions o = options();
  o.write_outputs = false;
  auto numeric = build(kFlags + "set: {flags.armed: 1, flags.count: 4}\n", o);
  EXPECT_EQ(numeric->scheduler().registry().find("flags.armed")->read(), 1.0);
  EXPECT_EQ(numeric->scheduler().registry().find("flags.count")->read(), 4.0);
  try {
    auto sim = build(kFlags + "set: {flags.armed: true}\n", o);
    EXPECT_EQ(sim->scheduler().registry().find("flags.armed")->read(), 1.0);
  } catch (const InputError& e) {
    ADD_FAILURE() << "set: {flags.armed: true} rejected: " << e.what();
  }
}

// BUG (src/canyon/sim/simulation.cpp, Simulation::build and build_logs): a section whose
// value is empty (`logs:` or `set:` with every entry commented out, which the config
// rules treat as an empty map) passes MapReader::map but then reaches
// root_.find(...)->entries() on a null node, which throws InternalError
// "config::Node::entries() on a non-map node": `canyon run` exits 1 ("internal error")
// for a plain input mistake. This test fails until null sections count as empty maps.
TEST_F(SimTest, EmptySectionsAreEmptyMapsNotInternalErrors) {
  RunOptions o = options();
  o.write_outputs = false;
  for (const char* section : {"set:\n", "logs:\n", "connections:\n"}) {
    SCOPED_TRACE(section);
    try {
      auto sim = build(kFlags + section, o);
      EXPECT_EQ(sim->run(), RunStatus::kCompleted);
    } catch (const InputError& e) {
      ADD_FAILURE() << "an empty section is an empty map, yet: " << e.what();
    } catch (const InternalError& e) {
      ADD_FAILURE() << "internal error for user input: " << e.what();
    }
  }
  // Empty rate_groups or modules: an InputError would do, an InternalError is a bug.
  for (const std::string& yaml :
       {std::string("scenario: {name: x, duration_s: 1}\nrate_groups:\nmodules: {}\n"),
        std::string(
            "scenario: {name: x, duration_s: 1}\nrate_groups: {g: {rate_hz: 10}}\nmodules:\n")}) {
    SCOPED_TRACE(yaml);
    try {
      build(yaml, o);
    } catch (const InputError&) {
    } catch (const InternalError& e) {
      ADD_FAILURE() << "internal error for user input: " << e.what();
    }
  }
}

TEST_F(SimTest, NonFiniteStateFailsTheRunAndLeavesOnlyPartialLogs) {
  const std::string yaml = with(kHover,
                                "    type: motor_command_profile\n    rate_group: flight\n"
                                "    params: {motors: 8, profile: [[0, 0.468], [10, 0.468]]}\n",
                                "    type: test_nan_commands\n    rate_group: flight\n"
                                "    params: {throttle: 0.468, nan_after_s: 0.5}\n");
  auto sim = build(yaml, options());
  EXPECT_EQ(sim->run(), RunStatus::kFailed);
  EXPECT_EQ(sim->status(), RunStatus::kFailed);
  const fs::path out = dir_ / "out";
  EXPECT_FALSE(fs::exists(out / "flight.csv"));
  EXPECT_TRUE(fs::exists(out / "flight.csv.partial"));
  const nlohmann::json summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_THAT(summary["diagnostic"].get<std::string>(), HasSubstr("non-finite"));
  EXPECT_THAT(summary["diagnostic"].get<std::string>(), HasSubstr("uav1"));
  EXPECT_TRUE(summary["logs"].empty()) << "a failed run lists no complete logs";
  EXPECT_EQ(summary["duration_s"].get<double>(), 0.5) << "time stops at the failing tick";
  // The partial log holds the rows up to the failure, all finite, also once the
  // simulation is gone (as at the end of `canyon run`).
  sim.reset();
  EXPECT_FALSE(fs::exists(out / "flight.csv"));
  const std::string partial = read_text(out / "flight.csv.partial");
  EXPECT_EQ(line_count(partial), 1u + 26u);  // header, t = 0, 0.02, ..., 0.5
  EXPECT_EQ(partial.find("nan"), std::string::npos);
}

// Regression (found by this test, fixed in fabc104): after a failed run the partial log's
// rows used to stay in the logger's buffer until the Simulation was destroyed.
TEST_F(SimTest, PartialLogHoldsTheRowsAsSoonAsTheRunHasFailed) {
  const std::string yaml = with(kHover,
                                "    type: motor_command_profile\n    rate_group: flight\n"
                                "    params: {motors: 8, profile: [[0, 0.468], [10, 0.468]]}\n",
                                "    type: test_nan_commands\n    rate_group: flight\n"
                                "    params: {throttle: 0.468, nan_after_s: 0.5}\n");
  auto sim = build(yaml, options());
  ASSERT_EQ(sim->run(), RunStatus::kFailed);
  EXPECT_EQ(line_count(read_text(dir_ / "out" / "flight.csv.partial")), 1u + 26u);
}

TEST_F(SimTest, OverrideThatBlowsUpTheVehicleFailsTheRun) {
  RunOptions o = options();
  o.sets = {"uav1.initial.velocity_enu_mps.x=1e300"};
  auto sim = build(kHover, o);
  EXPECT_EQ(sim->run(), RunStatus::kFailed);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "flight.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "flight.csv.partial"));
  EXPECT_EQ(read_json(dir_ / "out" / "summary.json")["status"], "failed");
}

TEST_F(SimTest, FailedRerunRemovesTheCompleteLogOfAnEarlierRun) {
  ASSERT_EQ(build(kHover, options())->run(), RunStatus::kCompleted);
  ASSERT_TRUE(fs::exists(dir_ / "out" / "flight.csv"));
  RunOptions o = options();
  o.sets = {"uav1.initial.velocity_enu_mps.x=1e300"};
  ASSERT_EQ(build(kHover, o)->run(), RunStatus::kFailed);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "flight.csv"));
  EXPECT_EQ(read_json(dir_ / "out" / "summary.json")["status"], "failed");
}

TEST_F(SimTest, BuildFailureLeavesNoCompleteLog) {
  // Fresh directory, error before the logs are built.
  EXPECT_THROW(
      build(with(kHover, "type: motor_command_profile", "type: motor_command_profil"), options()),
      InputError);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "flight.csv"));
  // A complete log from an earlier run, then a scenario whose error is found after the logs
  // were opened (the unknown top-level key is reported last).
  ASSERT_EQ(build(kHover, options())->run(), RunStatus::kCompleted);
  ASSERT_TRUE(fs::exists(dir_ / "out" / "flight.csv"));
  EXPECT_THROW(build(kHover + "extra_key: 1\n", options()), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "flight.csv"));
}

TEST_F(SimTest, CompletedRunLeavesNoPartialFile) {
  auto sim = build(kHover, options());
  ASSERT_EQ(sim->run(), RunStatus::kCompleted);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "flight.csv"));
  EXPECT_FALSE(has_partial_file(dir_ / "out"));
  // 3 s at 50 Hz: rows at 0, 0.02, ..., 3.0; the last row is the final state.
  const std::string csv = read_text(dir_ / "out" / "flight.csv");
  EXPECT_EQ(line_count(csv), 1u + 151u);
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_EQ(last.rfind("3,", 0), 0u) << last;
}

TEST_F(SimTest, LogColumnsConvertUnitsAndRename) {
  const std::string yaml =
      with(kHover,
           "    variables: [uav1.truth.position_enu_m.*, uav1.rotor*.speed_radps, "
           "uav1.truth.battery_soc]\n",
           "    columns:\n"
           "      - {variable: uav1.truth.position_enu_m.z, name: altitude_ft, unit: ft}\n"
           "      - {variable: uav1.rotor0.speed_radps, unit: rpm}\n");
  auto sim = build(yaml, options());
  ASSERT_EQ(sim->run(), RunStatus::kCompleted);
  const std::string csv = read_text(dir_ / "out" / "flight.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header, "time,altitude_ft,uav1.rotor0.speed_radps");
  const std::string first_row =
      csv.substr(header.size() + 1, csv.find('\n', header.size() + 1) - header.size() - 1);
  std::stringstream row(first_row);
  std::string t, alt, rpm;
  std::getline(row, t, ',');
  std::getline(row, alt, ',');
  std::getline(row, rpm, ',');
  EXPECT_EQ(t, "0");
  EXPECT_NEAR(std::stod(alt), 10.0 / 0.3048, 1e-9);
  EXPECT_GT(std::stod(rpm), 1000.0) << "hover speed in rpm, not rad/s";
}

TEST_F(SimTest, ExamplePluginModuleDrivesTheBuiltInPlant) {
  // The wind input is set to zero explicitly: unset, it is uninitialised (see
  // UnconnectedWindInputOfThePlantIsZero), which made this test fail at random.
  const std::string yaml =
      kChirp + "set: {uav1.wind_enu_mps.x: 0, uav1.wind_enu_mps.y: 0, uav1.wind_enu_mps.z: 0}\n";
  auto sim = build(yaml, options());
  EXPECT_EQ(factory_->find("chirp_throttle")->origin, kExamplePlugin);
  ASSERT_EQ(sim->run(), RunStatus::kCompleted) << read_text(dir_ / "out" / "summary.json");
  const double throttle = sim->scheduler().registry().find("uav1.rotor0.throttle")->read();
  EXPECT_GT(throttle, 0.40);
  EXPECT_LT(throttle, 0.53);
  EXPECT_NE(throttle, 0.468) << "the chirp moves the throttle";
}

// Regression (found by this test, fixed in fabc104): every build loads the `plugins:`
// again, and a second build with the same factory used to fail with "module type
// 'chirp_throttle' is registered twice" (batch runs, Python and test fixtures reuse one
// factory).
TEST_F(SimTest, PluginScenarioBuildsTwiceWithOneFactory) {
  const std::string yaml = R"(scenario: {name: chirp, duration_s: 0.1}
plugins: [libcanyon_example_plugin.so]
rate_groups:
  g: {rate_hz: 100}
modules:
  chirp: {type: chirp_throttle, rate_group: g, params: {motors: 1, base_throttle: 0.5}}
)";
  RunOptions o = options();
  o.write_outputs = false;
  EXPECT_NO_THROW(build(yaml, o));
  try {
    build(yaml, o);
  } catch (const InputError& e) {
    ADD_FAILURE() << "second build with the same factory: " << e.what();
  }
}

// ---------------------------------------------------------------------------------------
// Bad input: each error names the file, the line and the key.

/// A valid scenario that builds quickly; the tests below break one line of it.
const std::string kBase = R"(scenario:
  name: base
  duration_s: 1
  seed: 3
rate_groups:
  flight: {rate_hz: 100, offset_ticks: 0}
modules:
  uav1:
    type: multicopter_plant
    rate_group: flight
    params:
      vehicle_file: data/vehicles/dji_s1000.yaml
      initial: {position_enu_m: [0, 0, 10]}
  commands:
    type: motor_command_profile
    rate_group: flight
    params: {motors: 8, profile: [[0, 0.468], [1, 0.468]]}
connections:
  uav1.actuators: commands.commands
set:
  uav1.payload_kg: 1.0
logs:
  flight:
    file: flight.csv
    rate_hz: 50
    variables: [uav1.truth.position_enu_m.*]
)";

class BadScenario : public SimTest {
 protected:
  /// The message of the InputError that building `yaml` (as "bad.yaml") throws.
  std::string error(const std::string& yaml) {
    RunOptions o = options();
    o.write_outputs = false;
    try {
      build(yaml, o, "bad.yaml");
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "the scenario was accepted";
    return "";
  }
  /// "bad.yaml:<line>:" for the line of `yaml` containing `needle`.
  static std::string at(const std::string& yaml, const std::string& needle) {
    return "bad.yaml:" + std::to_string(line_of(yaml, needle)) + ":";
  }
};

TEST_F(BadScenario, BaseScenarioIsValid) {
  RunOptions o = options();
  o.write_outputs = false;
  EXPECT_EQ(build(kBase, o, "bad.yaml")->run(), RunStatus::kCompleted);
}

TEST_F(BadScenario, MalformedYaml) {
  const std::string yaml = with(kBase, "  name: base\n", "  name: base\n    oops: 1\n");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr("bad.yaml:"));
  EXPECT_THAT(msg, HasSubstr("malformed YAML"));
  EXPECT_THAT(msg, HasSubstr(at(yaml, "oops")));
}

TEST_F(BadScenario, UnknownKeyWithSuggestion) {
  const std::string yaml = with(kBase, "  seed: 3\n", "  sed: 3\n");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "sed:")));
  EXPECT_THAT(msg, HasSubstr("scenario.sed"));
  EXPECT_THAT(msg, HasSubstr("unknown key 'sed'"));
  EXPECT_THAT(msg, HasSubstr("did you mean 'seed'"));
}

TEST_F(BadScenario, MisspeltOptionalRateGroupKey) {
  const std::string yaml = with(kBase, "offset_ticks: 0", "ofset_ticks: 0");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "ofset_ticks")));
  EXPECT_THAT(msg, HasSubstr("rate_groups.flight.ofset_ticks"));
  EXPECT_THAT(msg, HasSubstr("did you mean 'offset_ticks'"));
}

// Regression (found by this test, fixed in fabc104): a misspelt required key used to be
// reported only as "missing required key 'rate_hz'", never naming the typo.
TEST_F(BadScenario, MisspeltRequiredRateHzNamesTheTypo) {
  const std::string yaml = with(kBase, "{rate_hz: 100,", "{rate_hx: 100,");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "rate_hx")));
  EXPECT_THAT(msg, HasSubstr("rate_groups.flight"));
  EXPECT_THAT(msg, HasSubstr("rate_hz"));
  EXPECT_THAT(msg, HasSubstr("rate_hx")) << "the misspelt key itself is not named";
}

TEST_F(BadScenario, WrongType) {
  const std::string yaml = with(kBase, "  duration_s: 1\n", "  duration_s: one second\n");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "duration_s")));
  EXPECT_THAT(msg, HasSubstr("scenario.duration_s"));
  EXPECT_THAT(msg, HasSubstr("expected a number"));
}

TEST_F(BadScenario, WrongTypeInModuleParams) {
  const std::string yaml = with(kBase, "motors: 8", "motors: eight");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "motors: eight")));
  EXPECT_THAT(msg, HasSubstr("modules.commands.params.motors"));
  EXPECT_THAT(msg, HasSubstr("integer"));
}

TEST_F(BadScenario, NanValue) {
  const std::string yaml = with(kBase, "{rate_hz: 100,", "{rate_hz: .nan,");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, ".nan")));
  EXPECT_THAT(msg, HasSubstr("rate_groups.flight.rate_hz"));
  EXPECT_THAT(msg, HasSubstr("finite"));
}

TEST_F(BadScenario, NanInTheSetBlock) {
  const std::string yaml = with(kBase, "uav1.payload_kg: 1.0", "uav1.payload_kg: .NaN");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, ".NaN")));
  EXPECT_THAT(msg, HasSubstr("set.uav1.payload_kg"));
  EXPECT_THAT(msg, HasSubstr("finite"));
}

TEST_F(BadScenario, OutOfRangeParameter) {
  const std::string yaml = with(kBase, "uav1.payload_kg: 1.0", "uav1.payload_kg: -2");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "payload_kg: -2")));
  EXPECT_THAT(msg, HasSubstr("set.uav1.payload_kg"));
  EXPECT_THAT(msg, HasSubstr("outside its range"));
}

TEST_F(BadScenario, OutOfRangeModuleParameter) {
  const std::string yaml = with(kBase, "motors: 8", "motors: 17");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "motors: 17")));
  EXPECT_THAT(msg, HasSubstr("modules.commands.params.motors"));
  EXPECT_THAT(msg, HasSubstr("out of range"));
}

TEST_F(BadScenario, UnknownVariableInTheSetBlock) {
  const std::string yaml = with(kBase, "uav1.payload_kg: 1.0", "uav1.payload_kgs: 1.0");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "payload_kgs")));
  EXPECT_THAT(msg, HasSubstr("set.uav1.payload_kgs"));
  EXPECT_THAT(msg, HasSubstr("did you mean 'uav1.payload_kg'"));
}

TEST_F(BadScenario, UnknownModuleTypeWithSuggestion) {
  const std::string yaml = with(kBase, "type: motor_command_profile", "type: motor_comand_profile");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "  commands:")));
  EXPECT_THAT(msg, HasSubstr("modules.commands"));
  EXPECT_THAT(msg, HasSubstr("unknown module type 'motor_comand_profile'"));
  EXPECT_THAT(msg, HasSubstr("did you mean 'motor_command_profile'"));
}

TEST_F(BadScenario, UnknownRateGroupOfAModule) {
  const std::string yaml = with(kBase, "    rate_group: flight\n    params: {motors",
                                "    rate_group: flihgt\n    params: {motors");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "  commands:")));
  EXPECT_THAT(msg, HasSubstr("modules.commands"));
  EXPECT_THAT(msg, HasSubstr("unknown rate group 'flihgt'"));
}

TEST_F(BadScenario, UnknownConnectionPort) {
  const std::string yaml =
      with(kBase, "uav1.actuators: commands.commands", "uav1.actuator: commands.commands");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "uav1.actuator:")));
  EXPECT_THAT(msg, HasSubstr("connections.uav1.actuator"));
  EXPECT_THAT(msg, HasSubstr("no input 'actuator'"));
}

TEST_F(BadScenario, UnknownConnectionSourcePort) {
  const std::string yaml =
      with(kBase, "uav1.actuators: commands.commands", "uav1.actuators: commands.comands");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "commands.comands")));
  EXPECT_THAT(msg, HasSubstr("connections.uav1.actuators"));
  EXPECT_THAT(msg, HasSubstr("no output 'comands'"));
}

TEST_F(BadScenario, ConnectionsAsAListOfArrowsAreRejected) {
  // The format is a map keyed by the input; the older "a.out -> b.in" list is an error.
  const std::string yaml = with(kBase, "connections:\n  uav1.actuators: commands.commands\n",
                                "connections:\n  - commands.commands -> uav1.actuators\n");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr("bad.yaml:"));
  EXPECT_THAT(msg, HasSubstr("connections"));
  EXPECT_THAT(msg, HasSubstr("expected a map"));
}

TEST_F(BadScenario, ConnectionOfDifferentMessageTypes) {
  const std::string yaml =
      with(kBase, "uav1.actuators: commands.commands", "uav1.wind_enu_mps: commands.commands");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "wind_enu_mps")));
  EXPECT_THAT(msg, HasSubstr("'commands.commands'"));
  EXPECT_THAT(msg, HasSubstr("'uav1.wind_enu_mps'"));
}

TEST_F(BadScenario, MissingVehicleFile) {
  const std::string yaml =
      with(kBase, "data/vehicles/dji_s1000.yaml", "data/vehicles/dji_s1001.yaml");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "dji_s1001")));
  EXPECT_THAT(msg, HasSubstr("modules.uav1.params.vehicle_file"));
  EXPECT_THAT(msg, HasSubstr("dji_s1001.yaml"));
  EXPECT_THAT(msg, HasSubstr("not found"));
}

TEST_F(BadScenario, PluginThatFailsToLoad) {
  fs::create_directories(dir_);
  const fs::path fake = dir_ / "x.so";
  std::ofstream(fake) << "not a shared library\n";
  const std::string yaml =
      with(kBase, "rate_groups:\n", "plugins: [" + fake.string() + "]\nrate_groups:\n");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "plugins:")));
  EXPECT_THAT(msg, HasSubstr("plugins[0]"));
  EXPECT_THAT(msg, HasSubstr(fake.string()));
  EXPECT_THAT(msg, HasSubstr("cannot load"));
}

TEST_F(BadScenario, PluginFileNotFound) {
  const std::string yaml =
      with(kBase, "rate_groups:\n", "plugins:\n  - libno_such_plugin.so\nrate_groups:\n");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "libno_such_plugin")));
  EXPECT_THAT(msg, HasSubstr("plugins[0]"));
  EXPECT_THAT(msg, HasSubstr("libno_such_plugin.so"));
  EXPECT_THAT(msg, HasSubstr("not found"));
}

TEST_F(BadScenario, LogVariableGlobThatMatchesNothing) {
  const std::string yaml =
      with(kBase, "[uav1.truth.position_enu_m.*]", "[uav1.truth.positon_enu_m.z]");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "positon")));
  EXPECT_THAT(msg, HasSubstr("logs.flight.variables[0]"));
  EXPECT_THAT(msg, HasSubstr("did you mean 'uav1.truth.position_enu_m.z'"));
}

TEST_F(BadScenario, LogRateThatIsNotWholeTicks) {
  const std::string yaml = with(kBase, "    rate_hz: 50\n", "    rate_hz: 300\n");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "  flight:\n    file")));
  EXPECT_THAT(msg, HasSubstr("logs.flight"));
  EXPECT_THAT(msg, HasSubstr("whole number of base ticks"));
}

TEST_F(BadScenario, RateGroupRateThatIsNotWholeTicks) {
  const std::string yaml = with(kBase, "{rate_hz: 100,", "{rate_hz: 300,");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "rate_hz: 300")));
  EXPECT_THAT(msg, HasSubstr("rate_groups.flight"));
  EXPECT_THAT(msg, HasSubstr("whole number of base ticks"));
}

TEST_F(BadScenario, UnknownKeyInTheVehicleOverride) {
  const std::string yaml = with(kBase, "      initial: {position_enu_m: [0, 0, 10]}\n",
                                "      initial: {position_enu_m: [0, 0, 10]}\n"
                                "      vehicle: {mass: {payload_kgg: 2}}\n");
  const std::string msg = error(yaml);
  EXPECT_THAT(msg, HasSubstr(at(yaml, "payload_kgg")));
  EXPECT_THAT(msg, HasSubstr("payload_kgg"));
  EXPECT_THAT(msg, HasSubstr("did you mean 'payload_kg'"));
}

}  // namespace
}  // namespace canyon::sim
