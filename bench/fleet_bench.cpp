// Fleet-scale benchmarks. Each section times one fleet-level algorithm on a synthetic fleet
// built by the helpers at the top (seeded, so every run measures the same work).
//
//   BM_FleetSeparation/N                  SeparationMonitor::update, N vehicles over 2 km x 2 km
//                                         (density grows with N; docs/models/separation.md)
//   BM_FleetSeparation_ConstantDensity/N  the same at 250 vehicles/km^2 (the square grows
//                                         with N): the broad phase's O(N)
//   BM_Fleet_TruthNav/N/W                 the whole fleet simulation: N S1000s of
//                                         scenarios/fleet/stress_1000.yaml (full plant, FCS,
//                                         FMS, truth navigation, contact with the default
//                                         city, separation monitor, tracks) on W workers
//   BM_Fleet_FullNav/N/W                  the same with each vehicle's navigation suite
//                                         (IMU, baro, mag, GNSS with city line of sight, EKF)
//
// The fleet benchmarks build the scenario (not timed), run the first kWarmupS simulated
// seconds (not timed: every vehicle takes off), then time `timed_s` more seconds of flight
// in wall-clock time (the workers are other threads). Counters: realtime_factor =
// simulated / wall seconds, vehicles, memory_per_vehicle_kB = heap the built and initialised
// simulation holds (world and city included), per vehicle.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <malloc.h>

#include "canyon/core/random.hpp"
#include "canyon/models/fleet/separation.hpp"
#include "canyon/sim/simulation.hpp"

namespace {

using namespace canyon;
using namespace canyon::models::fleet;

// --- Synthetic fleets ------------------------------------------------------------------

/// N vehicles flying seeded random straight lines over a square of side `side_m` centred on
/// the origin (positions wrap round the square, so the density stays uniform), at 30 to
/// 120 m and 5 to 15 m/s, sampled at `rate_hz`. The positions of `frames` consecutive
/// samples are precomputed so that the timed loop does nothing but the algorithm; the
/// timed loop cycles through them with time still advancing (the wrap at the end of the
/// cycle moves each vehicle back along its line by frames / rate_hz seconds of flight).
struct StraightLineFleet {
  StraightLineFleet(std::size_t n, double side_m, double rate_hz, std::size_t frames, std::uint64_t seed)
      : dt_s(1.0 / rate_hz), velocities(n), positions(frames, std::vector<Vec3>(n)) {
    RandomEngine rng(seed);
    std::vector<Vec3> p(n);
    for (std::size_t i = 0; i < n; ++i) {
      p[i] = Vec3((uniform01(rng) - 0.5) * side_m, (uniform01(rng) - 0.5) * side_m, 30.0 + 90.0 * uniform01(rng));
      const double heading_rad = 2.0 * M_PI * uniform01(rng);
      const double speed_mps = 5.0 + 10.0 * uniform01(rng);
      velocities[i] = Vec3(speed_mps * std::cos(heading_rad), speed_mps * std::sin(heading_rad), 0.0);
    }
    const double half = 0.5 * side_m;
    for (std::size_t f = 0; f < frames; ++f) {
      for (std::size_t i = 0; i < n; ++i) {
        p[i] += velocities[i] * dt_s;
        for (int a = 0; a < 2; ++a) {
          if (p[i][a] > half) p[i][a] -= side_m;
          if (p[i][a] < -half) p[i][a] += side_m;
        }
        positions[f][i] = p[i];
      }
    }
  }
  double dt_s;
  std::vector<Vec3> velocities;
  std::vector<std::vector<Vec3>> positions;  ///< [frame][vehicle]
};

// --- Separation monitor ----------------------------------------------------------------

// One 10 Hz update of the separation monitor (default thresholds: 50 m / 15 m well clear,
// sNMAC) for N vehicles over a square of side `side_m`. Time per iteration = time per update.
void run_separation(benchmark::State& state, double side_m) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const StraightLineFleet fleet(n, side_m, 10.0, 64, 20240611);
  SeparationMonitor monitor(SeparationParams{}, n);
  double t = 0.0;
  std::size_t frame = 0;
  auto step = [&] {
    monitor.update(t, fleet.positions[frame], fleet.velocities);
    t += fleet.dt_s;
    frame = (frame + 1) % fleet.positions.size();
  };
  for (std::size_t k = 0; k < 2 * fleet.positions.size(); ++k) step();  // warm-up: buffers sized
  std::uint64_t candidates = 0, close = 0;
  for (auto _ : state) {
    step();
    candidates += monitor.last_candidate_pairs();
    close += monitor.active_encounters().size();
  }
  const auto iters = static_cast<double>(state.iterations());
  state.counters["vehicles"] = static_cast<double>(n);
  state.counters["candidate_pairs"] = static_cast<double>(candidates) / iters;
  state.counters["close_pairs"] = static_cast<double>(close) / iters;
  state.counters["vehicle_updates_per_s"] =
      benchmark::Counter(iters * static_cast<double>(n), benchmark::Counter::kIsRate);
  state.SetItemsProcessed(state.iterations());  // items = monitor updates
}

void BM_FleetSeparation(benchmark::State& state) { run_separation(state, 2000.0); }
BENCHMARK(BM_FleetSeparation)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

void BM_FleetSeparation_ConstantDensity(benchmark::State& state) {
  // 250 vehicles/km^2: 1000 vehicles over 2 km x 2 km.
  run_separation(state, 2000.0 * std::sqrt(static_cast<double>(state.range(0)) / 1000.0));
}
BENCHMARK(BM_FleetSeparation_ConstantDensity)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

}  // namespace

namespace {

// --- Whole fleets ------------------------------------------------------------------------

const std::filesystem::path kRoot = CANYON_SOURCE_DIR;
/// Simulated seconds run before timing: all vehicles take off together (no staggered
/// departure) and climb out of the streets.
constexpr double kWarmupS = 8.0;

/// Heap in use by this process [kB] (glibc mallinfo2: small blocks and mmapped ones): what
/// the simulation holds while it exists, independent of what earlier iterations freed.
double heap_in_use_kB() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd) / 1024.0;
}

/// The stress scenario resized to `vehicles` (crossings share them, closer together when
/// there are more than 13 per crossing), optionally with the navigation suite.
std::string fleet_yaml(int vehicles, bool full_navigation) {
  const int per_site = (vehicles + 80) / 81;
  const int side = static_cast<int>(std::ceil(std::sqrt(per_site)));
  const double spacing_m = std::min(4.0, 16.0 / std::max(1, side - 1));
  std::string yaml = "include:\n  - stress_1000.yaml\n";
  if (full_navigation) yaml += "  - ../fragments/s1000_navigation.yaml\n";
  yaml += "fleets:\n  swarm:\n    count: " + std::to_string(vehicles) +
          "\n    departure_interval_s: 0.0\n    placement: {sites: {per_site: " + std::to_string(per_site) +
          ", spacing_m: " + std::to_string(spacing_m) + "}}\n";
  if (full_navigation) yaml += "templates:\n  s1000:\n    connections: {fms.sensors: nav.sensors}\n";
  return yaml;
}

void run_fleet(benchmark::State& state, bool full_navigation) {
  const int vehicles = static_cast<int>(state.range(0));
  const int workers = static_cast<int>(state.range(1));
  const double timed_s = vehicles >= 5000 ? 2.0 : 10.0;
  canyon::runtime::ModuleFactory factory;
  canyon::sim::register_builtin_modules(factory);
  canyon::sim::RunOptions options;
  options.write_outputs = false;
  options.workers = workers;
  double simulated = 0.0, wall = 0.0, memory_kB = 0.0;
  for (auto _ : state) {
    const double before_kB = heap_in_use_kB();
    auto sim = canyon::sim::Simulation::from_string(fleet_yaml(vehicles, full_navigation),
                                                    (kRoot / "scenarios/fleet/bench.yaml").string(), options, factory);
    const std::int64_t warmup = sim->scheduler().ticks_for(kWarmupS);
    while (sim->scheduler().tick() < warmup) sim->step();
    memory_kB = heap_in_use_kB() - before_kB;
    const std::int64_t end = warmup + sim->scheduler().ticks_for(timed_s);
    const auto t0 = std::chrono::steady_clock::now();
    while (sim->scheduler().tick() < end) sim->step();
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(elapsed);
    simulated += timed_s;
    wall += elapsed;
  }
  state.counters["vehicles"] = vehicles;
  state.counters["workers"] = workers;
  state.counters["realtime_factor"] = simulated / wall;
  state.counters["memory_per_vehicle_kB"] = memory_kB / vehicles;
}

void BM_Fleet_TruthNav(benchmark::State& state) { run_fleet(state, false); }
BENCHMARK(BM_Fleet_TruthNav)
    ->ArgsProduct({{10, 100, 1000}, {1, 2}})
    ->Args({10000, 2})
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

void BM_Fleet_FullNav(benchmark::State& state) { run_fleet(state, true); }
BENCHMARK(BM_Fleet_FullNav)->Args({100, 2})->Args({500, 1})->Args({500, 2})->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
