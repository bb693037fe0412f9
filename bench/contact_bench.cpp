// Collision checking for one vehicle (the S1000's collision volumes) in a procedural city
// of about 2,000 buildings: broad phase (grid over the static mesh) plus narrow phase per
// step, and the full detect + solve of a vehicle resting on the ground.

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "canyon/models/contact/contact_solver.hpp"
#include "canyon/models/contact/contact_world.hpp"
#include "canyon/models/vehicle/vehicle_params.hpp"
#include "canyon/models/world/procedural_city.hpp"

namespace {

using namespace canyon;
using namespace canyon::models;

struct City {
  City() {
    world::WorldBuilder b(Geodetic{0.0, 0.0, 0.0});
    world::ProceduralCityParams p;
    p.blocks_east = 18;
    p.blocks_north = 18;
    buildings = world::add_procedural_city(b, p);
    w = std::make_unique<world::World>(b.build());
    contact_world = std::make_unique<contact::ContactWorld>(w.get());
    const std::filesystem::path root(CANYON_SOURCE_DIR);
    vehicle = load_vehicle_file(root / "data/vehicles/dji_s1000.yaml", {root});
  }
  std::size_t buildings = 0;
  std::unique_ptr<world::World> w;
  std::unique_ptr<contact::ContactWorld> contact_world;
  VehicleParams vehicle;
};

City& city() {
  static City c;
  return c;
}

// A straight low pass across the city at 12 m, 0.1 m per step (10 m/s at 100 Hz): the
// vehicle passes over streets, courtyards and beside (or through) buildings.
void BM_DetectCityPass(benchmark::State& state) {
  City& c = city();
  contact::ContactDetector detector(c.vehicle.collision, *c.contact_world);
  std::vector<contact::BodyContact> contacts;
  contacts.reserve(contact::kMaxBodyContacts);
  const double half_m = 0.5 * 18 * 110.0;
  double s = 0.0;
  std::int64_t touching = 0;
  for (auto _ : state) {
    s += 0.1;
    if (s > 2.0 * half_m) s = 0.0;
    const Vec3 p(-half_m + s, 0.37 * (-half_m + s) + 3.0, 12.0);
    detector.detect(p, Mat3::Identity(), contacts);
    touching += contacts.empty() ? 0 : 1;
    benchmark::DoNotOptimize(contacts.data());
  }
  state.counters["buildings"] = static_cast<double>(c.buildings);
  state.counters["steps_in_contact_fraction"] =
      benchmark::Counter(static_cast<double>(touching) / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_DetectCityPass);

// Standing on the ground in a street: eight skid contacts every step, detected and solved,
// warm-started (`warm`) from the previous step's impulses as the plant does, or cold.
void detect_and_solve_resting(benchmark::State& state, bool warm) {
  City& c = city();
  contact::ContactDetector detector(c.vehicle.collision, *c.contact_world);
  contact::ContactSolver solver;
  std::vector<contact::BodyContact> contacts;
  contacts.reserve(contact::kMaxBodyContacts);
  std::vector<contact::SolverContact> solver_contacts;
  solver_contacts.reserve(contact::kMaxBodyContacts);
  std::vector<contact::ContactImpulse> impulses(contact::kMaxBodyContacts);
  // The street crossing at the city centre (an even block count puts a street there);
  // skid bottoms 0.2921 m below the CG, 0.5 mm into the ground.
  const Vec3 p(0.0, 0.0, 0.2921 - 0.0005);
  std::int64_t sweeps = 0;
  for (auto _ : state) {
    detector.detect(p, Mat3::Identity(), contacts);
    solver_contacts.clear();
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const auto& bc = contacts[i];
      contact::SolverContact sc{bc.geometry.point_W, bc.geometry.normal_W, bc.geometry.depth_m, {0.2, 0.8, 0.6}};
      if (warm) {
        // The same contacts every step (the body is reset): the previous impulses persist.
        sc.warm_normal_Ns = impulses[i].normal_impulse_Ns;
        sc.warm_friction_W_Ns = impulses[i].friction_impulse_W;
      }
      solver_contacts.push_back(sc);
    }
    contact::ContactBody body;
    body.mass_kg = 7.356;
    body.inertia_inv_B = Vec3(1 / 0.3, 1 / 0.3, 1 / 0.6).asDiagonal();
    body.p_W = p;
    body.v_W = Vec3(0.0, 0.0, -0.0245);
    sweeps += solver.solve(body, solver_contacts, 0.0025, impulses).velocity_iterations;
    benchmark::DoNotOptimize(body.p_W.data());
  }
  state.counters["contacts"] = static_cast<double>(contacts.size());
  state.counters["sweeps"] = static_cast<double>(sweeps) / static_cast<double>(state.iterations());
  std::size_t ground_triangles = 0;
  for (const auto& o : c.w->objects()) {
    if (o.kind == world::ObjectKind::kGround) ground_triangles += o.triangle_count;
  }
  state.counters["ground_triangles"] = static_cast<double>(ground_triangles);
}
void BM_DetectAndSolveResting(benchmark::State& state) { detect_and_solve_resting(state, true); }
void BM_DetectAndSolveRestingCold(benchmark::State& state) { detect_and_solve_resting(state, false); }
BENCHMARK(BM_DetectAndSolveRestingCold);
BENCHMARK(BM_DetectAndSolveResting);

}  // namespace
