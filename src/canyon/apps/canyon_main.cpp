/// The `canyon` command line: run, describe, list, trim, plot.
/// Exit codes: 0 success, 2 bad input (message names file, line and key), 3 the run
/// failed (e.g. non-finite state; logs stay *.partial), 1 internal error.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "canyon/apps/commands.hpp"
#include "canyon/core/error.hpp"

int main(int argc, char** argv) {
  using namespace canyon::apps;
  CLI::App app{"canyon: modeling, simulation and control of small multicopters in urban environments"};
  app.require_subcommand(1);

  RunArgs run;
  auto* run_cmd = app.add_subcommand("run", "fly a scenario and write its logs and summary");
  run_cmd->add_option("scenario", run.scenario, "scenario YAML file")->required();
  run_cmd->add_option("--set", run.sets, "override: variable or config key, path=value (repeatable)");
  run_cmd->add_option("--duration", run.duration_s, "simulated seconds (overrides scenario.duration_s)");
  run_cmd->add_option("--seed", run.seed, "random seed (overrides scenario.seed)");
  run_cmd->add_option("--out", run.out_dir, "output directory (default out/<scenario name>)");
  run_cmd->add_option("--workers", run.workers, "worker threads for rate groups");
  run_cmd->add_flag("--realtime", run.realtime, "pace simulated time to the wall clock");
  run_cmd->add_option("--realtime-factor", run.realtime_factor, "simulated seconds per wall second");
  run_cmd->add_flag("--quiet", run.quiet, "print only errors");

  std::string describe_file;
  auto* describe_cmd = app.add_subcommand("describe", "show a scenario or vehicle file merged, with sources");
  describe_cmd->add_option("file", describe_file, "YAML file")->required();

  ListArgs list;
  auto* list_cmd = app.add_subcommand("list", "list module types, or every variable of a scenario");
  list_cmd->add_option("scenario", list.scenario, "scenario whose variables to list");
  list_cmd->add_option("--match", list.pattern, "glob over variable paths, e.g. 'uav1.rotor*'");

  TrimArgs trim;
  auto* trim_cmd = app.add_subcommand("trim", "hover / forward-flight trim, power and endurance");
  trim_cmd->add_option("vehicle", trim.vehicle, "vehicle file, e.g. data/vehicles/dji_s1000.yaml")->required();
  trim_cmd->add_option("--mass-kg", trim.mass_kg, "take-off mass (payload = mass - airframe mass)")->required();
  trim_cmd->add_option("--airspeed-mps", trim.airspeed_mps, "level forward airspeed (0 = hover)");
  trim_cmd->add_option("--altitude-m", trim.altitude_m, "pressure altitude, ISA");
  trim_cmd->add_option("--soc", trim.soc, "battery state of charge 0..1");
  trim_cmd->add_flag("--json", trim.json, "print one JSON object");

  WorldArgs world;
  auto* world_cmd = app.add_subcommand("world", "load a city (OSM, GeoJSON, CityJSON or procedural) and export it");
  world_cmd->add_option("source", world.source, "city file, or 'procedural'")->required();
  world_cmd->add_option("--seed", world.seed, "seed of the procedural city");
  world_cmd->add_option("--obj", world.obj, "write the geometry as OBJ");
  world_cmd->add_option("--geojson", world.geojson, "write the footprints as GeoJSON");
  world_cmd->add_option("--gltf", world.gltf, "write the geometry as glTF 2.0 (.gltf text, .glb binary)");
  world_cmd->add_option("--origin", world.origin,
                         "lat,lon[,alt]: export in this origin's ENU frame (deg, deg, m above the ellipsoid; "
                         "default: the file's centre)");
  world_cmd->add_flag("--warnings", world.warnings, "list every import warning");

  std::string plot_dir;
  auto* plot_cmd = app.add_subcommand("plot", "plot a run's logs to PNG files next to them");
  plot_cmd->add_option("out_dir", plot_dir, "output directory of a run")->required();
  std::vector<std::string> plot_vehicles;
  plot_cmd->add_option("--vehicle", plot_vehicles, "also plot this vehicle's own logs (fleet runs; repeatable)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (*run_cmd) return command_run(run);
    if (*describe_cmd) return command_describe(describe_file);
    if (*list_cmd) return command_list(list);
    if (*trim_cmd) return command_trim(trim);
    if (*plot_cmd) return command_plot(plot_dir, plot_vehicles);
    if (*world_cmd) return command_world(world);
  } catch (const canyon::InputError& e) {
    std::fprintf(stderr, "canyon: error: %s\n", e.what());
    return 2;
  } catch (const canyon::InternalError& e) {
    std::fprintf(stderr, "canyon: internal error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "canyon: error: %s\n", e.what());
    return 1;
  }
  return 1;
}
