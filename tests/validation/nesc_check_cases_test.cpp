// NASA NESC six-degree-of-freedom atmospheric check cases (NASA/TM-2015-218675, "Check-Cases
// for Verification of 6-Degree-of-Freedom Flight Vehicle Simulations", 2015), run end to end
// from the scenario files in scenarios/validation/ (docs/validation.md).
//
// Cases 1, 2, 3 are compared with the reference tools' time histories in data/nesc/ at every
// 0.1 s output time over the whole 30 s. Cases 6, 9, 10 have no reference data here; they are
// checked against invariants derived from the equations of motion: the drag/gravity balance
// and terminal velocity of a falling sphere, the energy budget of a ballistic trajectory in
// the rotating frame, and the Coriolis deflections of eastward and northward launches.
//
// Every comparison prints its measured maximum error ("[ NESC ]" lines) so the numbers in
// docs/validation.md can be regenerated with `validation_test`.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "canyon/core/units.hpp"
#include "canyon/models/earth/atmosphere.hpp"
#include "canyon/models/earth/gravity.hpp"
#include "canyon/models/earth/wgs84.hpp"
#include "canyon/runtime/module_factory.hpp"
#include "canyon/sim/simulation.hpp"

namespace canyon {
namespace {

namespace fs = std::filesystem;
using units::kFootM;

// ---------------------------------------------------------------------------------------------
// Check-case constants, from the TM's DAVE-ML models (data/nesc/models/*.dml), in SI.

constexpr double kSphereMassKg = 1.0 * units::kSlugKg;         // cannonball_inertia.dml XMASS
constexpr double kSphereAreaM2 = 0.1963495 * kFootM * kFootM;  // cannonball_aero.dml SWING
constexpr double kSphereCd = 0.1;                              // cannonball_aero.dml CD
constexpr double kOmegaRadps = models::wgs84::kEarthRateRadps;
constexpr int kRows = 301;  // 0 to 30 s every 0.1 s
constexpr double kOutputStepS = 0.1;

// ---------------------------------------------------------------------------------------------
// CSV time histories.

/// A CSV file with a header row and numeric cells.
struct Table {
  std::string name;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  bool has(const std::string& column) const {
    return std::find(columns.begin(), columns.end(), column) != columns.end();
  }
  std::size_t index(const std::string& column) const {
    const auto it = std::find(columns.begin(), columns.end(), column);
    if (it == columns.end()) throw std::runtime_error(name + ": no column '" + column + "'");
    return static_cast<std::size_t>(it - columns.begin());
  }
  double at(std::size_t row, const std::string& column) const {
    return rows.at(row).at(index(column));
  }
};

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

Table read_csv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  Table t;
  t.name = file.filename().string();
  std::string line;
  std::getline(in, line);
  t.columns = split_commas(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    for (const auto& cell : split_commas(line)) row.push_back(std::stod(cell));
    if (row.size() != t.columns.size()) throw std::runtime_error(t.name + ": ragged row");
    t.rows.push_back(std::move(row));
  }
  return t;
}

/// Wraps an angle difference in degrees to (-180, 180].
double wrap_deg(double d) {
  d = std::fmod(d, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d <= -180.0) d += 360.0;
  return d;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// ---------------------------------------------------------------------------------------------
// Running the scenarios.

/// Output directory of this test process (the build machine's /tmp is shared).
const fs::path& out_root() {
  static const fs::path root =
      fs::temp_directory_path() / ("canyon_validation_" + std::to_string(::getpid()));
  return root;
}

class OutputDirectoryCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(out_root(), ec);
  }
};
[[maybe_unused]] const auto* const kCleanup =
    ::testing::AddGlobalTestEnvironment(new OutputDirectoryCleanup);

/// Runs scenarios/validation/nesc_case_<id>.yaml (with `sets` applied, as `--set` would)
/// through Simulation::from_file and returns its CSV log. Runs are cached by (id, variant),
/// so each scenario runs once per test process.
const Table& run_case(const std::string& id, const std::string& variant = "",
                      const std::vector<std::string>& sets = {}) {
  static std::map<std::string, Table> cache;
  const std::string key = id + (variant.empty() ? "" : "_" + variant);
  if (auto it = cache.find(key); it != cache.end()) return it->second;

  runtime::ModuleFactory factory;
  sim::register_builtin_modules(factory);
  sim::RunOptions options;
  options.out_dir = out_root() / key;
  options.sets = sets;
  const fs::path scenario =
      fs::path(CANYON_SOURCE_DIR) / "scenarios/validation" / ("nesc_case_" + id + ".yaml");
  auto simulation = sim::Simulation::from_file(scenario, options, factory);
  const sim::RunStatus status = simulation->run();
  if (status != sim::RunStatus::kCompleted)
    throw std::runtime_error("scenario " + key + " did not complete");
  Table t = read_csv(*options.out_dir / "body" / ("nesc_case_" + id + ".csv"));  // the vehicle `body`'s log
  if (t.rows.size() != static_cast<std::size_t>(kRows)) {
    throw std::runtime_error(key + ": expected 301 rows, got " + std::to_string(t.rows.size()));
  }
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (std::abs(t.rows[i][0] - kOutputStepS * static_cast<double>(i)) > 1e-9) {
      throw std::runtime_error(key + ": row " + std::to_string(i) +
                               " is not at t = " + std::to_string(0.1 * i));
    }
  }
  return cache.emplace(key, std::move(t)).first->second;
}

/// One reference tool's time history of a check case.
struct ReferenceTool {
  std::string sim;  ///< "01" .. "06", the TM's anonymised tool number
  Table table;
};

/// Every data/nesc/Atmos_<id>_*/Atmos_<id>_sim_NN.csv, rows aligned to the 0.1 s grid.
const std::vector<ReferenceTool>& reference_tools(const std::string& id) {
  static std::map<std::string, std::vector<ReferenceTool>> cache;
  if (auto it = cache.find(id); it != cache.end()) return it->second;
  std::vector<ReferenceTool> tools;
  for (const auto& dir : fs::directory_iterator(fs::path(CANYON_SOURCE_DIR) / "data/nesc")) {
    if (dir.path().filename().string().rfind("Atmos_" + id + "_", 0) != 0) continue;
    for (const auto& file : fs::directory_iterator(dir.path())) {
      const std::string name = file.path().filename().string();  // Atmos_02_sim_04.csv
      if (file.path().extension() != ".csv") continue;
      Table t = read_csv(file.path());
      if (t.rows.size() != static_cast<std::size_t>(kRows))
        throw std::runtime_error(name + ": expected 301 rows");
      for (std::size_t i = 0; i < t.rows.size(); ++i) {
        // Some tools print 0.10000000000000007 or 30.00000000001368.
        if (std::abs(t.rows[i][0] - kOutputStepS * static_cast<double>(i)) > 1e-6) {
          throw std::runtime_error(name + ": row " + std::to_string(i) + " off the 0.1 s grid");
        }
      }
      tools.push_back({name.substr(name.size() - 6, 2), std::move(t)});
    }
  }
  std::sort(tools.begin(), tools.end(), [](const auto& a, const auto& b) { return a.sim < b.sim; });
  if (tools.empty()) throw std::runtime_error("no reference data for case " + id);
  return cache.emplace(id, std::move(tools)).first->second;
}

std::vector<const ReferenceTool*> tools_with(const std::string& id, const std::string& column,
                                             const std::vector<std::string>& excluded = {}) {
  std::vector<const ReferenceTool*> out;
  for (const auto& tool : reference_tools(id)) {
    const bool skip = std::find(excluded.begin(), excluded.end(), tool.sim) != excluded.end();
    if (!skip && tool.table.has(column)) out.push_back(&tool);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Comparisons. Each returns the largest error over all 301 output times, where and against whom.

struct MaxError {
  double value = 0.0;
  double time_s = 0.0;
  std::string against;
};

void report(const std::string& id, const std::string& column, const std::string& how,
            const MaxError& e, double tolerance, const char* unit) {
  std::printf("[ NESC ] case %s %-34s %-22s max %.3g %s at t = %4.1f s (%s); tolerance %g\n",
              id.c_str(), column.c_str(), how.c_str(), e.value, unit, e.time_s, e.against.c_str(),
              tolerance);
  ::testing::Test::RecordProperty("case" + id + "_" + column + "_" + how, std::to_string(e.value));
}

double difference(double ours, double ref, bool angle) {
  return angle ? wrap_deg(ours - ref) : ours - ref;
}

/// max over t and tools of |ours - tool|.
MaxError max_error_vs_each_tool(const Table& ours, const std::vector<const ReferenceTool*>& tools,
                                const std::string& column, bool angle) {
  MaxError worst{0.0, 0.0, "every tool"};
  for (const ReferenceTool* tool : tools) {
    for (int i = 0; i < kRows; ++i) {
      const auto row = static_cast<std::size_t>(i);
      const double d =
          std::abs(difference(ours.at(row, column), tool->table.at(row, column), angle));
      if (d > worst.value) worst = {d, kOutputStepS * i, "sim " + tool->sim};
    }
  }
  return worst;
}

/// max over t of |ours - median over tools|.
MaxError max_error_vs_median(const Table& ours, const std::vector<const ReferenceTool*>& tools,
                             const std::string& column, bool angle) {
  MaxError worst{0.0, 0.0, "median of " + std::to_string(tools.size()) + " tools"};
  for (int i = 0; i < kRows; ++i) {
    const auto row = static_cast<std::size_t>(i);
    std::vector<double> d;
    for (const ReferenceTool* tool : tools)
      d.push_back(difference(ours.at(row, column), tool->table.at(row, column), angle));
    const double m = std::abs(median(d));
    if (m > worst.value) {
      worst.value = m;
      worst.time_s = kOutputStepS * i;
    }
  }
  return worst;
}

/// max over t of how far ours lies outside the band [min over tools, max over tools]
/// (0 when it lies inside; angles compared through wrapped differences).
MaxError max_excess_outside_tool_spread(const Table& ours,
                                        const std::vector<const ReferenceTool*>& tools,
                                        const std::string& column, bool angle) {
  MaxError worst{0.0, 0.0, "band of " + std::to_string(tools.size()) + " tools"};
  for (int i = 0; i < kRows; ++i) {
    const auto row = static_cast<std::size_t>(i);
    double lo = INFINITY, hi = -INFINITY;  // ours minus each tool
    for (const ReferenceTool* tool : tools) {
      const double d = difference(ours.at(row, column), tool->table.at(row, column), angle);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    const double excess = std::max({0.0, lo, -hi});
    if (excess > worst.value) {
      worst.value = excess;
      worst.time_s = kOutputStepS * i;
    }
  }
  return worst;
}

/// The tools' own spread: max over t of (max - min over tools).
MaxError max_tool_spread(const std::vector<const ReferenceTool*>& tools, const std::string& column,
                         bool angle) {
  MaxError worst{0.0, 0.0, "max - min of " + std::to_string(tools.size()) + " tools"};
  for (int i = 0; i < kRows; ++i) {
    const auto row = static_cast<std::size_t>(i);
    const double base = tools.front()->table.at(row, column);
    double lo = 0.0, hi = 0.0;
    for (const ReferenceTool* tool : tools) {
      const double d = difference(tool->table.at(row, column), base, angle);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    if (hi - lo > worst.value) {
      worst.value = hi - lo;
      worst.time_s = kOutputStepS * i;
    }
  }
  return worst;
}

const std::vector<std::string> kEulerColumns = {"eulerAngle_deg_Yaw", "eulerAngle_deg_Pitch",
                                                "eulerAngle_deg_Roll"};
const std::vector<std::string> kRateColumns = {"bodyAngularRateWrtEi_deg_s_Roll",
                                               "bodyAngularRateWrtEi_deg_s_Pitch",
                                               "bodyAngularRateWrtEi_deg_s_Yaw"};

constexpr double kAltitudeToleranceFt = 0.05;
constexpr double kEulerToleranceDeg = 0.05;
constexpr double kRateToleranceDps = 0.01;

void expect_altitude_matches_each_tool(const std::string& id) {
  const Table& ours = run_case(id);
  const auto tools = tools_with(id, "altitudeMsl_ft");
  ASSERT_GE(tools.size(), 4u);
  const MaxError e = max_error_vs_each_tool(ours, tools, "altitudeMsl_ft", false);
  report(id, "altitudeMsl_ft", "vs each tool", e, kAltitudeToleranceFt, "ft");
  EXPECT_LE(e.value, kAltitudeToleranceFt) << "at t = " << e.time_s << " s against " << e.against;
}

void expect_euler_matches_each_tool(const std::string& id,
                                    const std::vector<std::string>& excluded = {}) {
  const Table& ours = run_case(id);
  for (const auto& column : kEulerColumns) {
    const auto tools = tools_with(id, column, excluded);
    ASSERT_GE(tools.size(), 3u) << column;
    const MaxError e = max_error_vs_each_tool(ours, tools, column, true);
    report(id, column, "vs each tool", e, kEulerToleranceDeg, "deg");
    EXPECT_LE(e.value, kEulerToleranceDeg)
        << column << " at t = " << e.time_s << " s against " << e.against;
  }
}

void expect_rates_match_median(const std::string& id) {
  const Table& ours = run_case(id);
  for (const auto& column : kRateColumns) {
    const auto tools = tools_with(id, column);
    ASSERT_GE(tools.size(), 3u) << column;
    const MaxError e = max_error_vs_median(ours, tools, column, false);
    report(id, column, "vs median", e, kRateToleranceDps, "deg/s");
    EXPECT_LE(e.value, kRateToleranceDps) << column << " at t = " << e.time_s << " s";
    const MaxError each = max_error_vs_each_tool(ours, tools, column, false);
    report(id, column, "vs each tool (info)", each, INFINITY, "deg/s");
  }
}

constexpr double kVelocityToleranceFtps = 0.01;
constexpr double kGeodeticToleranceDeg = 1e-6;  // 0.36 ft on the ground

void expect_velocity_and_position_match_each_tool(const std::string& id) {
  const Table& ours = run_case(id);
  for (const std::string column : {"feVelocity_ft_s_X", "feVelocity_ft_s_Y", "feVelocity_ft_s_Z"}) {
    const auto tools = tools_with(id, column);
    ASSERT_GE(tools.size(), 4u);
    const MaxError e = max_error_vs_each_tool(ours, tools, column, false);
    report(id, column, "vs each tool", e, kVelocityToleranceFtps, "ft/s");
    EXPECT_LE(e.value, kVelocityToleranceFtps)
        << column << " at t = " << e.time_s << " s against " << e.against;
  }
  {
    // Not every tool publishes it (sim 04 does not).
    const std::string column = "altitudeRateWrtMsl_ft_min";
    const auto tools = tools_with(id, column);
    ASSERT_GE(tools.size(), 3u);
    const MaxError e = max_error_vs_each_tool(ours, tools, column, false);
    report(id, column, "vs each tool", e, 60.0 * kVelocityToleranceFtps, "ft/min");
    EXPECT_LE(e.value, 60.0 * kVelocityToleranceFtps)
        << column << " at t = " << e.time_s << " s against " << e.against;
  }
  for (const std::string column : {"latitude_deg", "longitude_deg"}) {
    const auto tools = tools_with(id, column);
    ASSERT_GE(tools.size(), 4u);
    const MaxError e = max_error_vs_each_tool(ours, tools, column, false);
    report(id, column, "vs each tool", e, kGeodeticToleranceDeg, "deg");
    EXPECT_LE(e.value, kGeodeticToleranceDeg)
        << column << " at t = " << e.time_s << " s against " << e.against;
  }
}

// ---------------------------------------------------------------------------------------------
// Check case 1: dropped sphere without drag.

TEST(NescCase01DroppedSphere, AltitudeMatchesEveryReferenceTool) {
  expect_altitude_matches_each_tool("01");
}

TEST(NescCase01DroppedSphere, EulerAnglesMatchEveryReferenceTool) {
  // Sim 03 publishes no Euler angles or body rates for this case; tools_with() skips it.
  expect_euler_matches_each_tool("01");
}

TEST(NescCase01DroppedSphere, InertialBodyRatesMatchReferenceMedian) {
  expect_rates_match_median("01");
}

TEST(NescCase01DroppedSphere, VelocityAndPositionMatchEveryReferenceTool) {
  expect_velocity_and_position_match_each_tool("01");
}

TEST(NescCase01DroppedSphere, StartsAtRestAndRollsOnlyWithTheEarth) {
  // Inertially non-rotating: local NED at the sphere turns about north by the Earth's rotation
  // angle omega t plus the sphere's own eastward drift in longitude (Coriolis), so relative to
  // it the sphere rolls back by -(omega t + delta longitude). That is the signature of an
  // inertial (not Earth-relative) initial body rate.
  const Table& ours = run_case("01");
  EXPECT_NEAR(ours.at(0, "altitudeMsl_ft"), 30000.0, 1e-6);
  for (std::size_t i = 0; i < static_cast<std::size_t>(kRows); ++i) {
    const double expected_roll_deg =
        -(units::rad_to_deg(kOmegaRadps * ours.at(i, "time")) + ours.at(i, "longitude_deg"));
    ASSERT_NEAR(ours.at(i, "eulerAngle_deg_Roll"), expected_roll_deg, 1e-10)
        << "t = " << ours.at(i, "time");
  }
  for (const auto& column : kRateColumns) EXPECT_EQ(ours.at(kRows - 1, column), 0.0) << column;
}

// ---------------------------------------------------------------------------------------------
// Check case 2: tumbling brick without damping.

// Sim 02 is left out of the case-2 Euler-angle comparison: its Euler angles disagree with all
// the other tools (by up to 1.3 deg in yaw, 3.4 deg in pitch and 3.7 deg in roll late in the
// run) while those agree with each other to 0.01 deg, and while sim 02's own body rates (0.0012
// deg/s) and altitude (0.002 ft) agree with them. The outlier is in that tool's attitude
// output, not in the dynamics, so sim 02 stays in the altitude and body-rate comparisons.
const std::vector<std::string> kCase02EulerOutliers = {"02"};

TEST(NescCase02TumblingBrick, AltitudeMatchesEveryReferenceTool) {
  expect_altitude_matches_each_tool("02");
}

TEST(NescCase02TumblingBrick, EulerAnglesMatchEveryReferenceToolButTheOutlier) {
  expect_euler_matches_each_tool("02", kCase02EulerOutliers);
}

TEST(NescCase02TumblingBrick, Sim02IsAnOutlierInEulerAngles) {
  // Guards the exclusion above: if the data ever changes so that sim 02 agrees, drop it.
  const auto others = tools_with("02", "eulerAngle_deg_Roll", kCase02EulerOutliers);
  const auto all = tools_with("02", "eulerAngle_deg_Roll");
  EXPECT_LT(max_tool_spread(others, "eulerAngle_deg_Roll", true).value, 0.05);
  EXPECT_GT(max_tool_spread(all, "eulerAngle_deg_Roll", true).value, 1.0);
}

TEST(NescCase02TumblingBrick, InertialBodyRatesMatchReferenceMedian) {
  expect_rates_match_median("02");
}

TEST(NescCase02TumblingBrick, VelocityAndPositionMatchEveryReferenceTool) {
  expect_velocity_and_position_match_each_tool("02");
}

TEST(NescCase02TumblingBrick, StartsAtTheCheckCaseRates) {
  const Table& ours = run_case("02");
  EXPECT_NEAR(ours.at(0, "bodyAngularRateWrtEi_deg_s_Roll"), 10.0, 1e-12);
  EXPECT_NEAR(ours.at(0, "bodyAngularRateWrtEi_deg_s_Pitch"), 20.0, 1e-12);
  EXPECT_NEAR(ours.at(0, "bodyAngularRateWrtEi_deg_s_Yaw"), 30.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Check case 3: tumbling brick with Clp = Cmq = Cnr = -1 damping.

TEST(NescCase03DampedBrick, AltitudeMatchesEveryReferenceTool) {
  expect_altitude_matches_each_tool("03");
}

TEST(NescCase03DampedBrick, EulerAnglesLieWithinTheReferenceToolsSpread) {
  // The tools themselves disagree by up to 0.65 deg here (sim 02 against sim 06 in pitch at
  // 30 s), more than the 0.05 deg used elsewhere: the damped attitude is sensitive to how each
  // tool evaluates the rate damping at the low airspeeds of the first second. The comparison:
  // at every output time our angle must lie inside the band spanned by the tools, widened by
  // 0.05 deg on each side.
  const Table& ours = run_case("03");
  for (const auto& column : kEulerColumns) {
    const auto tools = tools_with("03", column);
    ASSERT_GE(tools.size(), 3u);
    const MaxError spread = max_tool_spread(tools, column, true);
    const MaxError excess = max_excess_outside_tool_spread(ours, tools, column, true);
    report("03", column, "outside tool band", excess, kEulerToleranceDeg, "deg");
    report("03", column, "tools' own spread", spread, INFINITY, "deg");
    report("03", column, "vs each tool (info)", max_error_vs_each_tool(ours, tools, column, true),
           INFINITY, "deg");
    EXPECT_LE(excess.value, kEulerToleranceDeg) << column << " at t = " << excess.time_s << " s";
    EXPECT_LE(spread.value, 0.66) << column << ": the reference data changed";
  }
}

TEST(NescCase03DampedBrick, InertialBodyRatesMatchReferenceMedian) {
  expect_rates_match_median("03");
}

TEST(NescCase03DampedBrick, VelocityAndPositionMatchEveryReferenceTool) {
  expect_velocity_and_position_match_each_tool("03");
}

TEST(NescCase03DampedBrick, DampingRemovesTheTumble) {
  // Inertial rates decay to nearly zero: the brick ends up turning with the Earth, well
  // under 0.01 deg/s, against 10-30 deg/s without damping (case 2).
  const Table& damped = run_case("03");
  const Table& undamped = run_case("02");
  for (const auto& column : kRateColumns) {
    EXPECT_LT(std::abs(damped.at(kRows - 1, column)), 0.01) << column;
    EXPECT_GT(std::abs(undamped.at(kRows - 1, column)), 5.0) << column;
  }
}

// ---------------------------------------------------------------------------------------------
// Cases 6, 9, 10: invariants of the equations of motion (no reference data in this repository).

/// Earth-relative state of one output row in SI.
struct Sample {
  double t_s;
  models::Geodetic where;
  Vec3 v_ned_mps;
};

Sample sample(const Table& t, std::size_t row) {
  Sample s;
  s.t_s = t.at(row, "time");
  s.where.lat_rad = units::deg_to_rad(t.at(row, "latitude_deg"));
  s.where.lon_rad = units::deg_to_rad(t.at(row, "longitude_deg"));
  s.where.alt_m = t.at(row, "altitudeMsl_ft") * kFootM;
  s.v_ned_mps = Vec3(t.at(row, "feVelocity_ft_s_X"), t.at(row, "feVelocity_ft_s_Y"),
                     t.at(row, "feVelocity_ft_s_Z")) *
                kFootM;
  return s;
}

/// Drag deceleration D/m of the sphere [m/s^2] at a sample: D = 1/2 rho V^2 S CD (TM), V the
/// airspeed (still air: the Earth-relative speed), rho the U.S. 1976 standard atmosphere.
double sphere_drag_per_mass(const Sample& s, double cd,
                            std::optional<double> density_kgpm3 = std::nullopt) {
  const double rho =
      density_kgpm3.value_or(models::us_standard_atmosphere_1976(s.where.alt_m).density_kgpm3);
  return 0.5 * rho * s.v_ned_mps.squaredNorm() * kSphereAreaM2 * cd / kSphereMassKg;
}

/// Effective gravity (J2 gravitation + centrifugal) at a sample, down component [m/s^2].
double gravity_down_mps2(const Sample& s) { return -models::gravity_enu_at(s.where).z(); }

/// Specific mechanical energy in the Earth-fixed frame [J/kg]: 1/2 v^2 minus the J2
/// gravitational potential (TM Eq. G0, whose gradient is the model's gravitation) minus the
/// centrifugal potential 1/2 omega^2 (x^2 + y^2). In the rotating frame the Coriolis force does
/// no work, so its rate of change is the specific power of the aerodynamic force alone.
double mechanical_energy_jpkg(const Sample& s) {
  using namespace models::wgs84;
  const Vec3 p = models::ecef_from_geodetic(s.where);
  const double r = p.norm();
  const double z2_r2 = (p.z() * p.z()) / (r * r);
  const double a_r2 = (kSemiMajorAxisM / r) * (kSemiMajorAxisM / r);
  const double gravitational = kGmM3ps2 / r * (1.0 - kJ2 * a_r2 * (3.0 * z2_r2 - 1.0) / 2.0);
  const double centrifugal = 0.5 * kOmegaRadps * kOmegaRadps * (p.x() * p.x() + p.y() * p.y());
  return 0.5 * s.v_ned_mps.squaredNorm() - gravitational - centrifugal;
}

/// Cumulative trapezoidal integral of f sampled every h, with the Euler-Maclaurin end
/// correction -h^2/12 (f'(t) - f'(0)) from one-sided second-order differences (O(h^4)).
std::vector<double> cumulative_integral(const std::vector<double>& f, double h) {
  std::vector<double> out(f.size(), 0.0);
  for (std::size_t i = 1; i < f.size(); ++i) out[i] = out[i - 1] + 0.5 * h * (f[i - 1] + f[i]);
  const double d0 = (-3.0 * f[0] + 4.0 * f[1] - f[2]) / (2.0 * h);
  for (std::size_t i = 2; i < f.size(); ++i) {
    const double di = (3.0 * f[i] - 4.0 * f[i - 1] + f[i - 2]) / (2.0 * h);
    out[i] -= h * h / 12.0 * (di - d0);
  }
  return out;
}

// Check case 6: sphere with CD = 0.1 dropped from 30,000 ft.

TEST(NescCase06DroppedSphereWithDrag, DescentAccelerationIsGravityMinusDrag) {
  // dV_down/dt (central difference of the logged NED velocity, 0.2 s wide) against the forces
  // from their definitions: effective gravity, drag -D/m along the velocity, Coriolis
  // -2 Omega x v, and the transport term of NED axes that move with the sphere.
  const Table& t = run_case("06");
  MaxError worst{0.0, 0.0, "g - D/m"};
  for (std::size_t i = 1; i + 1 < static_cast<std::size_t>(kRows); ++i) {
    const Sample before = sample(t, i - 1), now = sample(t, i), after = sample(t, i + 1);
    const double measured = (after.v_ned_mps.z() - before.v_ned_mps.z()) / (2.0 * kOutputStepS);
    const Vec3& v = now.v_ned_mps;
    const double speed = v.norm();
    const double lat = now.where.lat_rad;
    const double radius = models::wgs84::kSemiMajorAxisM + now.where.alt_m;
    const double expected =
        gravity_down_mps2(now) - sphere_drag_per_mass(now, kSphereCd) * v.z() / speed -
        2.0 * kOmegaRadps * std::cos(lat) * v.y() - (v.x() * v.x() + v.y() * v.y()) / radius;
    const double error = std::abs(measured - expected) / kFootM;
    if (error > worst.value) worst = {error, now.t_s, "g - D/m"};
  }
  report("06", "d(feVelocity_Z)/dt", "vs g - D/m", worst, 1e-3, "ft/s^2");
  EXPECT_LE(worst.value, 1e-3) << "at t = " << worst.time_s << " s";
}

TEST(NescCase06DroppedSphereWithDrag, TerminalVelocityState) {
  // v_terminal = sqrt(2 m g / (rho S CD)) at the current altitude. If the sphere has converged
  // its descent rate is within a few % of that. Over 30 s it does not get there (that takes
  // several times v_t / g = 47 s; the drag reaches a third of the weight): then the descent
  // rate must be below v_t and the deceleration at the end (one-sided difference of the last
  // three rows) must equal g (1 - (V / v_t)^2), which is g - D/m written with v_t.
  const Table& t = run_case("06");
  const std::size_t last = kRows - 1;
  const Sample end = sample(t, last);
  const double rho = models::us_standard_atmosphere_1976(end.where.alt_m).density_kgpm3;
  const double g = gravity_down_mps2(end);
  const double v_terminal = std::sqrt(2.0 * kSphereMassKg * g / (rho * kSphereAreaM2 * kSphereCd));
  const double descent = end.v_ned_mps.z();
  std::printf(
      "[ NESC ] case 06 final descent %.4f ft/s, local terminal velocity %.4f ft/s (ratio %.4f)\n",
      descent / kFootM, v_terminal / kFootM, descent / v_terminal);
  if (descent > 0.95 * v_terminal) {
    EXPECT_NEAR(descent, v_terminal, 0.05 * v_terminal);
  } else {
    EXPECT_LT(descent, v_terminal);
    const double measured = (3.0 * descent - 4.0 * sample(t, last - 1).v_ned_mps.z() +
                             sample(t, last - 2).v_ned_mps.z()) /
                            (2.0 * kOutputStepS);
    const double expected = g * (1.0 - (descent / v_terminal) * (descent / v_terminal));
    std::printf(
        "[ NESC ] case 06 final deceleration %.6f ft/s^2, g (1 - (V/v_t)^2) = %.6f ft/s^2\n",
        measured / kFootM, expected / kFootM);
    EXPECT_NEAR(measured, expected, 1e-3 * g);
  }
}

TEST(NescCase06DroppedSphereWithDrag, ReachesTerminalVelocityInConstantDensityAir) {
  // Case 6 with CD = 2 in air of constant density 1.225 kg/m^3: v_t is then the same at
  // every altitude and the exact solution of m dV/dt = m g - 1/2 rho V^2 S CD from rest is
  // V(t) = v_t tanh(g t / v_t). Gravity varies by 0.1 % over the 2.4 km fall, which bounds the
  // expected deviation.
  constexpr double kCd = 2.0, kRho = 1.225;
  const Table& t = run_case("06", "terminal",
                            {"vehicles.body.modules.self.params.vehicle.aero.high.cd0=2.0",
                             "vehicles.body.modules.self.params.world.atmosphere=constant",
                             "vehicles.body.modules.self.params.world.density_kgpm3=1.225"});
  MaxError worst{0.0, 0.0, "v_t tanh(g t / v_t)"};
  double v_terminal = 0.0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(kRows); ++i) {
    const Sample s = sample(t, i);
    const double g = gravity_down_mps2(s);
    v_terminal = std::sqrt(2.0 * kSphereMassKg * g / (kRho * kSphereAreaM2 * kCd));
    const double exact = v_terminal * std::tanh(g * s.t_s / v_terminal);
    const double relative = std::abs(s.v_ned_mps.z() - exact) / v_terminal;
    if (relative > worst.value) worst = {relative, s.t_s, "v_t tanh(g t / v_t)"};
  }
  const double final_descent = sample(t, kRows - 1).v_ned_mps.z();
  report("06", "feVelocity_Z (CD 2, const rho)", "vs tanh law / v_t", worst, 2e-3, "(relative)");
  std::printf("[ NESC ] case 06 (CD 2, constant rho) final descent %.4f ft/s = %.5f v_terminal\n",
              final_descent / kFootM, final_descent / v_terminal);
  EXPECT_LE(worst.value, 2e-3) << "at t = " << worst.time_s << " s";
  EXPECT_NEAR(final_descent, v_terminal, 0.02 * v_terminal);
}

// Check cases 9 and 10: sphere launched at 1000 ft/s up and 1000 ft/s east (9) or north (10).

const std::vector<std::string> kNoDrag = {"vehicles.body.modules.self.params.vehicle.aero.high.cd0=0.0"};

void expect_energy_budget(const std::string& id) {
  // e(t) - e(0) = -integral of D V / m: specific energy decreases only by the drag's work.
  const Table& t = run_case(id);
  std::vector<double> drag_power;
  for (std::size_t i = 0; i < static_cast<std::size_t>(kRows); ++i) {
    const Sample s = sample(t, i);
    drag_power.push_back(sphere_drag_per_mass(s, kSphereCd) * s.v_ned_mps.norm());
  }
  const std::vector<double> work = cumulative_integral(drag_power, kOutputStepS);
  const double e0 = mechanical_energy_jpkg(sample(t, 0));
  MaxError worst{0.0, 0.0, "drag work"};
  for (std::size_t i = 0; i < static_cast<std::size_t>(kRows); ++i) {
    const double lost = e0 - mechanical_energy_jpkg(sample(t, i));
    const double relative = std::abs(lost - work[i]) / work.back();
    if (relative > worst.value) worst = {relative, t.at(i, "time"), "drag work"};
  }
  std::printf(
      "[ NESC ] case %s drag work over 30 s %.6g J/kg = %.4f of the initial kinetic energy\n",
      id.c_str(), work.back(), work.back() / (0.5 * sample(t, 0).v_ned_mps.squaredNorm()));
  report(id, "energy lost - drag work", "/ total drag work", worst, 1e-5, "(relative)");
  EXPECT_LE(worst.value, 1e-5) << "at t = " << worst.time_s << " s";
}

void expect_energy_conserved_without_drag(const std::string& id) {
  const Table& t = run_case(id, "nodrag", kNoDrag);
  const double e0 = mechanical_energy_jpkg(sample(t, 0));
  const double kinetic0 = 0.5 * sample(t, 0).v_ned_mps.squaredNorm();
  MaxError worst{0.0, 0.0, "e(0)"};
  for (std::size_t i = 0; i < static_cast<std::size_t>(kRows); ++i) {
    const double relative = std::abs(mechanical_energy_jpkg(sample(t, i)) - e0) / kinetic0;
    if (relative > worst.value) worst = {relative, t.at(i, "time"), "e(0)"};
  }
  report(id, "energy, CD = 0", "|e - e0| / (v0^2/2)", worst, 1e-9, "(relative)");
  EXPECT_LE(worst.value, 1e-9) << "at t = " << worst.time_s << " s";
}

TEST(NescCase09EastwardCannonball, EnergyDecreasesOnlyByDragWork) { expect_energy_budget("09"); }
TEST(NescCase10NorthwardCannonball, EnergyDecreasesOnlyByDragWork) { expect_energy_budget("10"); }
TEST(NescCase09EastwardCannonball, MechanicalEnergyConservedWithoutDrag) {
  expect_energy_conserved_without_drag("09");
}
TEST(NescCase10NorthwardCannonball, MechanicalEnergyConservedWithoutDrag) {
  expect_energy_conserved_without_drag("10");
}

TEST(NescCase09EastwardCannonball, StaysOnTheEquator) {
  // Launched due east on the equator, every force is symmetric about the equatorial plane:
  // no north velocity, no latitude.
  const Table& t = run_case("09");
  for (std::size_t i = 0; i < static_cast<std::size_t>(kRows); ++i) {
    ASSERT_LT(std::abs(t.at(i, "latitude_deg")), 1e-12) << "t = " << t.at(i, "time");
    ASSERT_LT(std::abs(t.at(i, "feVelocity_ft_s_X")), 1e-9) << "t = " << t.at(i, "time");
  }
}

TEST(NescCase10NorthwardCannonball, RisingBodyDriftsWestByCoriolis) {
  // East component of -2 Omega x v in local NED: 2 Omega (sin(lat) v_N + cos(lat) v_D).
  // Rising (v_D < 0) the sphere is pushed west; without drag nothing else acts east-west, so
  // v_E(t) = integral of that. The drag-free run checks the magnitude, the case itself the sign.
  const Table& t = run_case("10", "nodrag", kNoDrag);
  std::vector<double> coriolis_east;
  for (std::size_t i = 0; i < static_cast<std::size_t>(kRows); ++i) {
    const Sample s = sample(t, i);
    const double lat = s.where.lat_rad;
    coriolis_east.push_back(2.0 * kOmegaRadps *
                            (std::sin(lat) * s.v_ned_mps.x() + std::cos(lat) * s.v_ned_mps.z()));
  }
  const std::vector<double> v_east = cumulative_integral(coriolis_east, kOutputStepS);
  MaxError worst{0.0, 0.0, "integral of Coriolis"};
  for (std::size_t i = 1; i < static_cast<std::size_t>(kRows); ++i) {
    const double relative =
        std::abs(sample(t, i).v_ned_mps.y() - v_east[i]) / std::abs(v_east.back());
    if (relative > worst.value) worst = {relative, t.at(i, "time"), "integral of Coriolis"};
  }
  report("10", "feVelocity_Y, CD = 0", "vs Coriolis integral", worst, 1e-3, "(relative)");
  EXPECT_LE(worst.value, 1e-3) << "at t = " << worst.time_s << " s";
  EXPECT_LT(v_east.back(), 0.0);

  const Table& with_drag = run_case("10");
  EXPECT_LT(with_drag.at(kRows - 1, "feVelocity_ft_s_Y"), -0.5);  // westward, ft/s
  EXPECT_LT(with_drag.at(kRows - 1, "longitude_deg"), 0.0);
  EXPECT_GT(with_drag.at(kRows - 1, "latitude_deg"), 0.0);
}

TEST(NescCase09And10, EastwardLaunchFliesHigherByTheEotvosEffect) {
  // The vertical component of -2 Omega x v is +2 Omega cos(lat) v_E (up): flying east makes
  // the sphere lighter. Without drag, and to first order in Omega, the eastward launch gains
  //   h_9(T) - h_10(T) = integral_0^T (T - t) 2 Omega (v_E,9 cos(lat_9) - v_E,10 cos(lat_10)) dt
  // over the northward one (the ellipsoid's different east and north curvature adds 0.14 ft).
  const Table& east = run_case("09", "nodrag", kNoDrag);
  const Table& north = run_case("10", "nodrag", kNoDrag);
  std::vector<double> lift;
  for (std::size_t i = 0; i < static_cast<std::size_t>(kRows); ++i) {
    const Sample e = sample(east, i), n = sample(north, i);
    const double up =
        2.0 * kOmegaRadps *
        (e.v_ned_mps.y() * std::cos(e.where.lat_rad) - n.v_ned_mps.y() * std::cos(n.where.lat_rad));
    lift.push_back((30.0 - e.t_s) * up);
  }
  const double predicted_ft = cumulative_integral(lift, kOutputStepS).back() / kFootM;
  const double measured_ft =
      east.at(kRows - 1, "altitudeMsl_ft") - north.at(kRows - 1, "altitudeMsl_ft");
  std::printf(
      "[ NESC ] cases 09 - 10, CD = 0: altitude difference at 30 s %.4f ft, Eotvos prediction %.4f "
      "ft\n",
      measured_ft, predicted_ft);
  EXPECT_GT(measured_ft, 0.0);
  EXPECT_NEAR(measured_ft, predicted_ft, 0.01 * predicted_ft);

  const Table& east_drag = run_case("09");
  const Table& north_drag = run_case("10");
  const double with_drag_ft =
      east_drag.at(kRows - 1, "altitudeMsl_ft") - north_drag.at(kRows - 1, "altitudeMsl_ft");
  std::printf("[ NESC ] cases 09 - 10, CD = 0.1: altitude difference at 30 s %.4f ft\n",
              with_drag_ft);
  EXPECT_GT(with_drag_ft, 0.5 * predicted_ft);
  EXPECT_LT(with_drag_ft, predicted_ft);  // drag shortens both flights and the lever arm
}

}  // namespace
}  // namespace canyon
