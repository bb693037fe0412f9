#include "vehicle_test_util.hpp"

#include <filesystem>

#include "canyon/config/config_tree.hpp"
#include "canyon/runtime/module_factory.hpp"

namespace canyon::models::test {

VehicleParams load_vehicle(const std::string& name) {
  const std::filesystem::path root(CANYON_SOURCE_DIR);
  const std::filesystem::path file = root / "data" / "vehicles" / (name + ".yaml");
  config::LoadOptions opts;
  opts.search_paths = {root};
  const config::Node doc = config::load_file(file, opts);
  config::MapReader top(doc);
  top.allow("schema");
  config::MapReader vehicle = top.map("vehicle");
  runtime::ModuleSpec spec{"test", vehicle, file.parent_path(), opts.search_paths};
  VehicleParams params = load_vehicle_params(vehicle, spec);
  top.finish();
  return params;
}

VehicleParams load_vehicle_text(std::string_view yaml) {
  const std::filesystem::path root(CANYON_SOURCE_DIR);
  config::LoadOptions opts;
  opts.search_paths = {root};
  const config::Node doc = config::parse_string(yaml, "inline_vehicle.yaml", opts);
  config::MapReader top(doc);
  top.allow("schema");
  config::MapReader vehicle = top.map("vehicle");
  runtime::ModuleSpec spec{"test", vehicle, root, opts.search_paths};
  VehicleParams params = load_vehicle_params(vehicle, spec);
  top.finish();
  return params;
}

namespace {
config::Node parse_plant_params(std::string_view yaml) {
  config::LoadOptions opts;
  opts.search_paths = {std::filesystem::path(CANYON_SOURCE_DIR)};
  return config::parse_string(yaml, "inline_plant.yaml", opts);
}
}  // namespace

PlantFixture::PlantFixture(std::string_view params_yaml, double dt, runtime::Resources* resources, bool initialize)
    : node(parse_plant_params(params_yaml)), dt_s(dt) {
  const std::filesystem::path root(CANYON_SOURCE_DIR);
  params = std::make_unique<config::MapReader>(node);
  runtime::ModuleSpec spec{"uav1", *params, root, {root}};
  spec.resources = resources;
  plant = std::make_unique<MulticopterPlant>(spec);
  params->finish();
  plant->find_input("actuators")->bind(source.commands, true);
  if (initialize) plant->initialize({dt_s, 1});
}

void PlantFixture::step() {
  plant->step({tick, static_cast<double>(tick) * dt_s, dt_s});
  ++tick;
}

WorldParams sea_level() { return WorldParams{}; }

void Rollout::step(double h) {
  auto f = [this](const StateVector& xs, StateVector& x_dot) { model.derivative(xs, u, x_dot); };
  integrate_step(IntegratorKind::kRk4, f, x, h, scratch);
  VehicleModel::normalize(x);
}

void Rollout::step_clamped(double h) {
  auto f = [this](const StateVector& xs, StateVector& x_dot) {
    model.derivative(xs, u, x_dot);
    x_dot.head<13>().setZero();
  };
  integrate_step(IntegratorKind::kRk4, f, x, h, scratch);
}

VehicleOutputs Rollout::outputs() const {
  StateVector x_dot(model.layout().size);
  VehicleOutputs out;
  model.derivative(x, u, x_dot, &out);
  return out;
}

StateVector Rollout::derivative() const {
  StateVector x_dot(model.layout().size);
  model.derivative(x, u, x_dot);
  return x_dot;
}

VehicleParams mirrored(const VehicleParams& p) {
  VehicleParams m = p;
  m.name = p.name + "_mirrored";
  const Mat3 reflect = Vec3(1.0, -1.0, 1.0).asDiagonal();
  m.airframe_inertia_kgm2 = reflect * p.airframe_inertia_kgm2 * reflect;
  m.payload_offset_B_m = reflect * p.payload_offset_B_m;
  for (RotorParams& r : m.rotors) {
    r.position_B_m = reflect * r.position_B_m;
    r.axis_B = reflect * r.axis_B;
    r.spin = -r.spin;  // a reflection reverses the sense of rotation
  }
  return m;
}

StateVector mirror_state(const VehicleModel& model, const StateVector& x, const int* rotor_map) {
  StateVector y = x;
  // World reflection S = diag(-1, 1, 1) (ENU east), body reflection P = diag(1, -1, 1)
  // (FLU left): a body vector b' = P b maps to the world vector S R b, so R' = S R P, a
  // proper rotation (det S = det P = -1).
  y[0] = -x[0];
  y[3] = -x[3];
  const Quat q(x[6], x[7], x[8], x[9]);
  const Mat3 S = Vec3(-1.0, 1.0, 1.0).asDiagonal();
  const Mat3 P = Vec3(1.0, -1.0, 1.0).asDiagonal();
  const Quat qm(Mat3(S * q.normalized().toRotationMatrix() * P));
  y[6] = qm.w();
  y[7] = qm.x();
  y[8] = qm.y();
  y[9] = qm.z();
  // Body rates are axial vectors in the body: w' = det(P) P w = (-p, q, -r).
  y[10] = -x[10];
  y[12] = -x[12];
  const StateLayout& l = model.layout();
  for (int i = 0; i < l.rotors; ++i) y[l.rotor_speed + rotor_map[i]] = x[l.rotor_speed + i];
  return y;
}

}  // namespace canyon::models::test
