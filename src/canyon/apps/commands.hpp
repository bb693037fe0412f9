#pragma once
/// The CLI's commands as functions (testable without a process; the tests also run the
/// binary itself). Each returns the process exit code and throws canyon::InputError for
/// bad input.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace canyon::apps {

struct RunArgs {
  std::string scenario;
  std::vector<std::string> sets;
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> out_dir;
  std::optional<int> workers;
  bool realtime = false;
  double realtime_factor = 1.0;
  bool quiet = false;
};

struct ListArgs {
  std::string scenario;
  std::string pattern = "*";
};

struct TrimArgs {
  std::string vehicle;
  double mass_kg = 0.0;
  double airspeed_mps = 0.0;
  double altitude_m = 0.0;
  double soc = 1.0;
  bool json = false;
};

struct WorldArgs {
  std::string source;  ///< a city file (.osm, .osm.pbf, .geojson, .city.json) or "procedural"
  std::uint64_t seed = 1;
  std::string obj;      ///< write the geometry as OBJ
  std::string geojson;  ///< write the footprints as GeoJSON
  std::string gltf;     ///< write the geometry as glTF 2.0 (.glb: binary)
  /// "lat_deg,lon_deg[,alt_m]": the ENU frame of every export and of the printed extent
  /// (a run with this scenario origin overlays the exports); empty: the file's centre.
  std::string origin;
  bool warnings = false;
};

int command_run(const RunArgs& args);
int command_world(const WorldArgs& args);
int command_describe(const std::string& file);
int command_list(const ListArgs& args);
int command_trim(const TrimArgs& args);
/// Runs python/canyon_plot.py on `out_dir`; `vehicles` are passed as `--vehicle NAME` (fleet
/// runs: per-vehicle plots of OUT/NAME/). Returns 0, 2 (bad input, from the script) or 3.
int command_plot(const std::string& out_dir, const std::vector<std::string>& vehicles = {});

}  // namespace canyon::apps
