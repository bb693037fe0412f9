#include "canyon/apps/commands.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sys/wait.h>  // WEXITSTATUS of std::system (command_plot)

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "canyon/config/config_tree.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/units.hpp"
#include "canyon/models/vehicle/multicopter_plant.hpp"
#include "canyon/models/world/gltf_io.hpp"
#include "canyon/models/world/obj_io.hpp"
#include "canyon/models/world/procedural_city.hpp"
#include "canyon/models/world/world.hpp"
#include "canyon/models/vehicle/trim.hpp"
#include "canyon/models/vehicle/vehicle_model.hpp"
#include "canyon/runtime/module_factory.hpp"
#include "canyon/sim/simulation.hpp"
#include "canyon/sim/world_config.hpp"

namespace canyon::apps {

namespace fs = std::filesystem;

int command_run(const RunArgs& args) {
  runtime::ModuleFactory factory;
  sim::register_builtin_modules(factory);
  sim::RunOptions options;
  options.sets = args.sets;
  options.duration_s = args.duration_s;
  options.seed = args.seed;
  if (args.out_dir) options.out_dir = fs::path(*args.out_dir);
  options.workers = args.workers;
  options.realtime = args.realtime;
  options.realtime_factor = args.realtime_factor;
  auto simulation = sim::Simulation::from_file(args.scenario, options, factory);
  if (!args.quiet) {
    const std::size_t vehicles = simulation->vehicles().vehicles.size();
    std::printf("canyon: running '%s' for %.3f s (%zu modules%s) -> %s\n", simulation->name().c_str(),
                simulation->duration_s(), simulation->scheduler().modules().size(),
                vehicles > 0 ? fmt::format(", {} vehicles", vehicles).c_str() : "",
                simulation->out_dir().string().c_str());
    // Import warnings: one line, the first ones in summary.json, all from `canyon world`.
    if (const auto& w = simulation->world_info(); w && w->warnings > 0) {
      std::printf("world: %zu import warnings, the first %zu in summary.json; `canyon world %s --warnings` lists them\n",
                  w->warnings, std::min(w->warnings, sim::Simulation::kMaxListedWarnings), w->source.c_str());
    }
  }
  const sim::RunStatus status = simulation->run();
  if (status != sim::RunStatus::kCompleted) {
    std::fprintf(stderr, "canyon: run failed; see %s/summary.json (logs left as *.partial)\n",
                 simulation->out_dir().string().c_str());
    return 3;
  }
  if (!args.quiet) {
    // A fleet raises thousands of events: the console shows the first, summary.json all.
    constexpr std::size_t kConsoleEvents = 30;
    const auto& events = simulation->events();
    for (std::size_t i = 0; i < events.size() && i < kConsoleEvents; ++i) {
      std::printf("  event t=%.3f s: %s\n", events[i].time_s, events[i].text.c_str());
    }
    if (events.size() > kConsoleEvents) std::printf("  ... %zu more events in summary.json\n", events.size() - kConsoleEvents);
  }
  // Reaching the end time is not flying the mission: say which it was.
  const auto missions = simulation->mission_summary();
  const bool incomplete = missions.complete < missions.missions;
  if (!args.quiet) {
    const std::string what = missions.missions == 0 ? ""
                             : incomplete ? fmt::format(" at the end time with {} of {} missions NOT complete",
                                                        missions.missions - missions.complete, missions.missions)
                                          : fmt::format(" ({} of {} missions complete)", missions.complete, missions.missions);
    std::printf("canyon: completed%s; wrote %s/summary.json\n", what.c_str(), simulation->out_dir().string().c_str());
  }
  if (incomplete) {
    std::fprintf(stderr, "canyon: mission_complete: false (%zu of %zu missions did not finish; summary.json says why)\n",
                 missions.missions - missions.complete, missions.missions);
    for (std::size_t i = 0; i < missions.incomplete.size() && i < 5; ++i) {
      std::fprintf(stderr, "  %s\n", missions.incomplete[i].c_str());
    }
  }
  return 0;
}

int command_describe(const std::string& file) {
  if (!fs::exists(file)) throw InputError(SourceLocation{file}, "file not found");
  config::LoadOptions opts;
  opts.search_paths = sim::default_search_paths();
  const config::Node root = config::load_file(file, opts);
  std::printf("# %s, merged (each value with the file and line that set it)\n", file.c_str());
  std::fputs(config::describe_leaves(root).c_str(), stdout);
  const bool has_modules = root.find("modules") != nullptr || root.find("vehicles") != nullptr || root.find("fleets") != nullptr;
  if (has_modules && root.find("scenario") != nullptr) {
    runtime::ModuleFactory factory;
    sim::register_builtin_modules(factory);
    sim::RunOptions options;
    options.write_outputs = false;
    auto simulation = sim::Simulation::from_file(file, options, factory);
    std::printf("\n# rate groups\n");
    for (const auto& g : simulation->scheduler().rate_groups()) {
      std::printf("%s: %.6g Hz (every %lld base ticks)\n", g->name.c_str(), g->rate_hz,
                  static_cast<long long>(g->period_ticks));
      for (const auto* m : g->modules) {
        std::printf("  %s (%s)\n", m->name().c_str(), std::string(m->type_name()).c_str());
        for (const auto& in : m->inputs()) {
          std::printf("    in  %-20s %s\n", in->name().c_str(),
                      in->connected() ? (in->source()->owner().name() + "." + in->source()->name()).c_str()
                                      : "(unconnected)");
        }
        for (const auto& out : m->outputs()) std::printf("    out %s\n", out->name().c_str());
      }
    }
  }
  return 0;
}

int command_list(const ListArgs& args) {
  runtime::ModuleFactory factory;
  sim::register_builtin_modules(factory);
  if (args.scenario.empty()) {
    std::printf("module types:\n");
    for (const auto* t : factory.list()) {
      std::printf("  %-24s %s [%s]\n", t->type.c_str(), t->description.c_str(), t->origin.c_str());
    }
    return 0;
  }
  sim::RunOptions options;
  options.write_outputs = false;
  auto simulation = sim::Simulation::from_file(args.scenario, options, factory);
  std::printf("module types:\n");
  for (const auto* t : factory.list()) {
    std::printf("  %-24s %s [%s]\n", t->type.c_str(), t->description.c_str(), t->origin.c_str());
  }
  std::printf("variables (path, kind, type, unit%s):\n", "");
  for (const auto* v : simulation->scheduler().registry().match(args.pattern)) {
    std::printf("  %-48s %-9s %-6s %-8s %s%s\n", v->path().c_str(), std::string(runtime::to_string(v->kind())).c_str(),
                std::string(runtime::to_string(v->type())).c_str(), std::string(v->unit()).c_str(),
                std::string(v->description()).c_str(), v->writable() ? " [settable]" : "");
  }
  return 0;
}

int command_trim(const TrimArgs& args) {
  if (!fs::exists(args.vehicle)) throw InputError(SourceLocation{args.vehicle}, "vehicle file not found");
  models::VehicleParams params = models::load_vehicle_file(args.vehicle, sim::default_search_paths());
  const SourceLocation cli{"--mass-kg"};
  if (!(args.mass_kg >= params.airframe_mass_kg)) {
    throw InputError(cli, fmt::format("take-off mass {} kg is below the airframe mass {} kg of '{}'",
                                      args.mass_kg, params.airframe_mass_kg, params.name));
  }
  if (!(args.airspeed_mps >= 0.0)) throw InputError(SourceLocation{"--airspeed-mps"}, "must be >= 0");
  if (!(args.soc > 0.0 && args.soc <= 1.0)) throw InputError(SourceLocation{"--soc"}, "must be in (0, 1]");
  params.payload_kg = args.mass_kg - params.airframe_mass_kg;
  models::WorldParams world;
  world.origin.alt_m = args.altitude_m;
  const models::VehicleModel model(params, world);
  const models::TrimResult r = models::trim(model, {args.airspeed_mps, args.soc});
  const int n = model.rotor_count();
  double throttle = 0.0, speed = 0.0, current = 0.0;
  for (int i = 0; i < n; ++i) {
    throttle += r.throttle[static_cast<std::size_t>(i)] / n;
    speed += r.rotor_speed_radps[static_cast<std::size_t>(i)] / n;
    current += r.outputs.motor_current_A[static_cast<std::size_t>(i)] / n;
  }
  nlohmann::ordered_json j;
  j["vehicle"] = params.name;
  j["status"] = std::string(models::to_string(r.status));
  j["mass_kg"] = args.mass_kg;
  j["airspeed_mps"] = args.airspeed_mps;
  j["altitude_m"] = args.altitude_m;
  j["battery_soc"] = args.soc;
  j["roll_deg"] = units::rad_to_deg(r.roll_rad);
  j["pitch_deg"] = units::rad_to_deg(r.pitch_rad);
  j["throttle"] = throttle;
  j["rotor_speed_radps"] = speed;
  j["rotor_speed_rpm"] = units::radps_to_rpm(speed);
  j["thrust_per_rotor_N"] = r.outputs.thrust_N[0];
  j["motor_current_A"] = current;
  j["battery_voltage_V"] = r.outputs.bus_voltage_V;
  j["battery_current_A"] = r.outputs.bus_current_A;
  j["electrical_power_W"] = r.electrical_power_W;
  j["mechanical_power_W"] = r.mechanical_power_W;
  j["propulsion_efficiency"] = r.electrical_power_W > 0.0 ? r.mechanical_power_W / r.electrical_power_W : 0.0;
  j["endurance_s"] = r.endurance_s;
  j["endurance_min"] = r.endurance_s / 60.0;
  j["throttle_per_rotor"] = std::vector<double>(r.throttle.begin(), r.throttle.begin() + n);
  j["rotor_speed_radps_per_rotor"] = std::vector<double>(r.rotor_speed_radps.begin(), r.rotor_speed_radps.begin() + n);
  j["iterations"] = r.iterations;
  j["residual"] = r.residual_norm;
  if (args.json) {
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("trim of %s at %.3f kg, %.2f m/s, %.0f m ISA: %s\n", params.name.c_str(), args.mass_kg,
                args.airspeed_mps, args.altitude_m, std::string(models::to_string(r.status)).c_str());
    std::printf("  attitude        roll %.3f deg, pitch %.3f deg\n", j["roll_deg"].get<double>(), j["pitch_deg"].get<double>());
    std::printf("  rotors          %.1f rad/s (%.0f rpm), %.2f N each, throttle %.3f\n", speed,
                units::radps_to_rpm(speed), r.outputs.thrust_N[0], throttle);
    std::printf("  motors          %.2f A each\n", current);
    std::printf("  battery         %.2f V, %.2f A\n", r.outputs.bus_voltage_V, r.outputs.bus_current_A);
    std::printf("  power           %.1f W electrical, %.1f W shaft (%.0f%%)\n", r.electrical_power_W,
                r.mechanical_power_W, 100.0 * j["propulsion_efficiency"].get<double>());
    std::printf("  endurance       %.1f min to the loaded cutoff voltage (constant power)\n", r.endurance_s / 60.0);
  }
  return r.status == models::TrimStatus::kConverged ? 0 : 3;
}

namespace {

/// `--origin lat,lon[,alt]`: degrees, degrees, metres above the ellipsoid (default 0).
models::Geodetic parse_origin(const std::string& text) {
  const SourceLocation where{"--origin"};
  std::vector<double> values;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t comma = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, comma - begin);
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(value)) {
      throw InputError(where, "expected latitude_deg,longitude_deg[,altitude_m], got '" + text + "'");
    }
    values.push_back(value);
    begin = comma + 1;
  }
  if (values.size() < 2 || values.size() > 3) {
    throw InputError(where, "expected latitude_deg,longitude_deg[,altitude_m], got '" + text + "'");
  }
  if (std::abs(values[0]) > 90.0) throw InputError(where, fmt::format("latitude {} deg is outside [-90, 90]", values[0]));
  if (std::abs(values[1]) > 180.0) {
    throw InputError(where, fmt::format("longitude {} deg is outside [-180, 180]", values[1]));
  }
  return {units::deg_to_rad(values[0]), units::deg_to_rad(values[1]), values.size() == 3 ? values[2] : 0.0};
}

}  // namespace

int command_world(const WorldArgs& args) {
  namespace w = models::world;
  const auto t0 = std::chrono::steady_clock::now();
  const std::optional<models::Geodetic> given_origin =
      args.origin.empty() ? std::nullopt : std::optional<models::Geodetic>(parse_origin(args.origin));
  std::optional<w::WorldBuilder> builder;
  w::ImportReport report;
  if (args.source == "procedural") {
    builder.emplace(given_origin.value_or(models::Geodetic{}));
    w::ProceduralCityParams p;
    p.seed = args.seed;
    const std::size_t n = w::add_procedural_city(*builder, p);
    report.objects_added = n;
  } else {
    const w::CityData city = sim::import_city_file(args.source);
    const auto centre = city.center();
    if (!centre) throw InputError(SourceLocation{args.source}, "no usable geometry");
    // With --origin the city lands in that frame: exports overlay a run with that origin.
    builder.emplace(given_origin.value_or(*centre));
    report = builder->add_city(city);
  }
  const w::World world = builder->build();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("world from %s: %zu buildings, %zu objects, loaded in %.3f s\n", args.source.c_str(),
              world.count(w::ObjectKind::kBuilding), world.objects().size(), seconds);
  const models::Geodetic& origin = world.origin();
  std::printf("  origin: latitude %.7f deg, longitude %.7f deg, altitude %.2f m (%s)\n",
              units::rad_to_deg(origin.lat_rad), units::rad_to_deg(origin.lon_rad), origin.alt_m,
              given_origin ? "--origin" : args.source == "procedural" ? "default" : "centre of the file");
  // Extent of everything but the ground and the moving actors (their bounds are in their
  // own body frame), in the frame every export uses.
  std::optional<w::Aabb> extent;
  std::size_t counted = 0;
  for (const auto& object : world.objects()) {
    if (object.kind == w::ObjectKind::kGround || object.kind == w::ObjectKind::kActor) continue;
    ++counted;
    if (!extent) {
      extent = object.bounds;
    } else {
      extent->min_m = extent->min_m.cwiseMin(object.bounds.min_m);
      extent->max_m = extent->max_m.cwiseMax(object.bounds.max_m);
    }
  }
  if (extent) {
    std::printf("  ENU extent of %zu buildings and objects [m]: east %.1f .. %.1f, north %.1f .. %.1f, up %.1f .. %.1f\n",
                counted, extent->min_m.x(), extent->max_m.x(), extent->min_m.y(), extent->max_m.y(),
                extent->min_m.z(), extent->max_m.z());
  } else {
    std::printf("  ENU extent: no buildings or objects\n");
  }
  std::printf("  features read %zu, skipped %zu; heights from tags %zu, from levels %zu, defaulted %zu; %zu warnings\n",
              report.features_read, report.features_skipped, report.heights_from_tag, report.heights_from_levels,
              report.heights_defaulted, report.warnings.size());
  if (args.warnings) {
    for (const auto& wr : report.warnings) std::printf("  warning: %s: %s: %s\n", wr.file.c_str(), wr.feature_id.c_str(), wr.message.c_str());
  }
  if (!args.obj.empty()) {
    w::write_obj(args.obj, world);
    std::printf("  wrote %s\n", args.obj.c_str());
  }
  if (!args.geojson.empty()) {
    w::write_footprints_geojson(args.geojson, world);
    std::printf("  wrote %s\n", args.geojson.c_str());
  }
  if (!args.gltf.empty()) {
    w::write_gltf(args.gltf, world);
    std::printf("  wrote %s\n", args.gltf.c_str());
  }
  return 0;
}

int command_plot(const std::string& out_dir, const std::vector<std::string>& vehicles) {
  if (!fs::is_directory(out_dir)) throw InputError(SourceLocation{out_dir}, "not a run output directory");
  const fs::path script = fs::path(CANYON_SOURCE_DIR) / "python" / "canyon_plot.py";
  // Debian's interpreter has python3-matplotlib; a python3 earlier on PATH may not.
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  // Arguments go through the shell in single quotes; a quote inside one is closed, escaped
  // and reopened.
  auto quoted = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  std::string cmd = fmt::format("{} {} {}", python, quoted(script.string()), quoted(out_dir));
  for (const std::string& v : vehicles) cmd += " --vehicle " + quoted(v);
  const int rc = std::system(cmd.c_str());
  if (rc == -1 || !WIFEXITED(rc)) return 3;
  // The script exits 2 on bad input (missing log, unknown vehicle): the CLI's "bad input".
  const int status = WEXITSTATUS(rc);
  return status == 0 ? 0 : status == 2 ? 2 : 3;
}

}  // namespace canyon::apps
