// `canyon world FILE --origin lat,lon,alt`: the city in a given origin's ENU frame (so a run
// with that origin overlays the exports) and the printed ENU extent; and a scenario that
// swaps the default city for the OpenStreetMap file with `!replace` / `!delete`. Runs the
// real binary from the repository root.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kCanyon = std::string(CANYON_BINARY_DIR) + "/bin/canyon";
const std::string kHelsinki = "data/cities/helsinki_center_2019.osm.pbf";

struct Result {
  int exit_code = -1;
  std::string out, err;
};

class WorldCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("canyon_world_command_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ASSERT_TRUE(fs::exists(kCanyon)) << kCanyon;
  }
  void TearDown() override { fs::remove_all(dir_); }

  Result canyon(const std::string& args) const {
    const fs::path err = dir_ / "stderr.txt";
    const std::string command = "'" + kCanyon + "' " + args + " 2> '" + err.string() + "'";
    Result r;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr) return r;
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
    const int status = ::pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(err);
    std::ostringstream s;
    s << in.rdbuf();
    r.err = s.str();
    return r;
  }

  fs::path dir_;
};

struct Extent {
  double east_min = NAN, east_max = NAN, north_min = NAN, north_max = NAN, up_min = NAN,
         up_max = NAN;
};

/// The "ENU extent of N buildings and objects [m]: east a .. b, north c .. d, up e .. f" line.
Extent extent_of(const std::string& out) {
  Extent e;
  const std::size_t at = out.find("ENU extent of ");
  if (at == std::string::npos) return e;
  const std::size_t colon = out.find("]: ", at);
  if (colon == std::string::npos) return e;
  std::sscanf(out.c_str() + colon + 3, "east %lf .. %lf, north %lf .. %lf, up %lf .. %lf",
              &e.east_min, &e.east_max, &e.north_min, &e.north_max, &e.up_min, &e.up_max);
  return e;
}

/// "origin: latitude X deg, longitude Y deg" of the printed origin.
std::pair<double, double> origin_of(const std::string& out) {
  double lat = NAN, lon = NAN;
  const std::size_t at = out.find("origin: latitude ");
  if (at != std::string::npos)
    std::sscanf(out.c_str() + at, "origin: latitude %lf deg, longitude %lf deg", &lat, &lon);
  return {lat, lon};
}

/// The first vertex of an OBJ file.
std::array<double, 3> first_vertex(const fs::path& obj) {
  std::ifstream in(obj);
  std::string line;
  while (std::getline(in, line)) {
    std::array<double, 3> v{NAN, NAN, NAN};
    if (std::sscanf(line.c_str(), "v %lf %lf %lf", &v[0], &v[1], &v[2]) == 3) return v;
  }
  return {NAN, NAN, NAN};
}

// Oracle by hand: a point dlat, dlon from the origin is M dlat north and N cos(lat) dlon east
// (WGS-84 radii of curvature; second-order terms are centimetres at 400 m).
std::pair<double, double> small_offset_east_north(double lat0_deg, double lon0_deg, double lat_deg,
                                                  double lon_deg) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
  const double rad = std::numbers::pi / 180.0;
  const double s = std::sin(lat0_deg * rad), w = std::sqrt(1.0 - e2 * s * s);
  const double n_radius = a / w, m_radius = a * (1.0 - e2) / (w * w * w);
  return {n_radius * std::cos(lat0_deg * rad) * (lon_deg - lon0_deg) * rad,
          m_radius * (lat_deg - lat0_deg) * rad};
}

TEST_F(WorldCommand, OriginPutsTheCityInThatFramesEnuAndPrintsTheExtent) {
  const fs::path own_obj = dir_ / "own.obj", origin_obj = dir_ / "origin.obj";
  const Result own = canyon("world " + kHelsinki + " --obj " + own_obj.string());
  ASSERT_EQ(own.exit_code, 0) << own.err;
  EXPECT_THAT(own.out, HasSubstr("(centre of the file)"));
  const Extent e0 = extent_of(own.out);
  ASSERT_FALSE(std::isnan(e0.up_max)) << own.out;
  // Negative control: in the file's own frame the city is centred on the origin.
  EXPECT_LT(std::abs(e0.east_min + e0.east_max), 2.0);
  EXPECT_LT(std::abs(e0.north_min + e0.north_max), 2.0);
  EXPECT_GT(e0.east_max - e0.east_min, 500.0);
  EXPECT_GT(e0.up_max, 30.0);  // the tallest buildings
  const auto [lat_c, lon_c] = origin_of(own.out);

  // The default scenario's origin, south-west of the file's centre.
  const double lat0 = 60.1699, lon0 = 24.9384;
  const Result moved =
      canyon("world " + kHelsinki + " --origin 60.1699,24.9384,20 --obj " + origin_obj.string());
  ASSERT_EQ(moved.exit_code, 0) << moved.err;
  EXPECT_THAT(moved.out, HasSubstr("origin: latitude 60.1699000 deg, longitude 24.9384000 deg, "
                                   "altitude 20.00 m (--origin)"));
  const Extent e1 = extent_of(moved.out);
  const auto [east_c, north_c] = small_offset_east_north(lat0, lon0, lat_c, lon_c);
  EXPECT_GT(east_c, 300.0);
  EXPECT_NEAR(e1.east_min - e0.east_min, east_c, 0.5);
  EXPECT_NEAR(e1.east_max - e0.east_max, east_c, 0.5);
  EXPECT_NEAR(e1.north_min - e0.north_min, north_c, 0.5);
  EXPECT_NEAR(e1.north_max - e0.north_max, north_c, 0.5);
  EXPECT_NEAR(e1.up_max, e0.up_max, 0.1);  // extruded on the same ground
  // The exported geometry moved with it.
  const auto v0 = first_vertex(own_obj), v1 = first_vertex(origin_obj);
  EXPECT_NEAR(v1[0] - v0[0], east_c, 0.1);
  EXPECT_NEAR(v1[1] - v0[1], north_c, 0.1);
}

TEST_F(WorldCommand, BadOriginExitsTwo) {
  for (const std::string bad : {"91,24.9", "60.1,x", "60.1", "60,24,3,4", "60,200"}) {
    const Result r = canyon("world procedural --origin " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_THAT(r.err, HasSubstr("--origin: ")) << bad;
  }
}

TEST_F(WorldCommand, ScenarioSwapsTheDefaultCityForTheOsmFile) {
  const fs::path scenario = dir_ / "helsinki.yaml";
  std::ofstream(scenario) << "include: " << (fs::current_path() / "scenarios/default.yaml").string()
                          << R"(
world:
  city: !replace {source: data/cities/helsinki_center_2019.osm.pbf}
  traffic: !delete
)";
  const Result r = canyon("describe " + scenario.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("world.city.source: data/cities/helsinki_center_2019.osm.pbf  # " +
                               scenario.string() + ":3"));
  EXPECT_THAT(r.out, Not(HasSubstr("world.city.procedural")));
  EXPECT_THAT(r.out, Not(HasSubstr("world.traffic")));
  EXPECT_THAT(r.out, HasSubstr("world.origin.latitude_deg"));  // siblings stay

  std::ofstream(dir_ / "typo.yaml")
      << "include: " << scenario.string() << "\nworld:\n  trafic: !delete\n";
  const Result typo = canyon("describe " + (dir_ / "typo.yaml").string());
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_THAT(
      typo.err,
      HasSubstr("typo.yaml:3:3: world.trafic: '!delete': no earlier file sets 'world.trafic'"));
}

}  // namespace
