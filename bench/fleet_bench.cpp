// Fleet-scale benchmarks. Each section times one fleet-level algorithm on a synthetic fleet
// built by the helpers at the top (seeded, so every run measures the same work).
//
//   BM_FleetSeparation/N                  SeparationMonitor::update, N vehicles over 2 km x 2 km
//                                         (density grows with N; docs/models/separation.md)
//   BM_FleetSeparation_ConstantDensity/N  the same at 250 vehicles/km^2 (the square grows
//                                         with N): the broad phase's O(N)

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "canyon/core/random.hpp"
#include "canyon/models/fleet/separation.hpp"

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
