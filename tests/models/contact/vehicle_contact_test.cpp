// Vehicles colliding with each other: the two-body algorithm against the closed-form
// central impact and the conservation laws, then two S1000s flown into each other through
// a whole scenario (sim/vehicle_contact_hook.hpp), with a negative control and worker
// count independence.

#include "canyon/models/contact/vehicle_contact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "canyon/models/vehicle/multicopter_plant.hpp"
#include "canyon/sim/simulation.hpp"
#include "canyon/sim/vehicle_contact_hook.hpp"

namespace canyon::models::contact {
namespace {

CollisionModel one_sphere(double radius_m, const Vec3& offset_B, double restitution) {
  CollisionModel m;
  m.materials.push_back({"m", restitution, 0.0, 0.0});  // frictionless: the normal law alone
  CollisionShape s;
  s.name = "ball";
  s.kind = ShapeKind::kSphere;
  s.radius_m = radius_m;
  s.position_B_m = offset_B;
  m.shapes.push_back(s);
  return m;
}

// Central impact of two spheres (masses 2 and 3 kg, e = 0.5): Newton's law with both
// bodies free gives v_a' = (m_a v_a + m_b v_b - m_b e (v_a - v_b)) / (m_a + m_b) and
// v_b' = (m_a v_a + m_b v_b + m_a e (v_a - v_b)) / (m_a + m_b).
TEST(VehicleContact, CentralImpactMatchesNewtonWithBothBodiesFree) {
  const CollisionModel ma = one_sphere(0.5, Vec3::Zero(), 0.5), mb = one_sphere(0.5, Vec3::Zero(), 0.8);
  VehicleContactBody a{&ma, Vec3(0, 0, 0), {}}, b{&mb, Vec3(0.99, 0, 0), {}};
  a.body.mass_kg = 2.0;
  b.body.mass_kg = 3.0;
  a.body.p_W = a.origin_W;
  b.body.p_W = b.origin_W;
  a.body.v_W = Vec3(3.0, 0, 0);
  b.body.v_W = Vec3(-1.0, 0, 0);
  const VehicleContactResult r = resolve_vehicle_contact(a, b);
  ASSERT_GE(r.contacts, 1);
  EXPECT_NEAR(r.approach_speed_mps, 4.0, 1e-9);
  const double e = 0.5;  // min(0.5, 0.8)
  EXPECT_NEAR(a.body.v_W.x(), (2.0 * 3.0 + 3.0 * -1.0 - 3.0 * e * 4.0) / 5.0, 1e-5);
  EXPECT_NEAR(b.body.v_W.x(), (2.0 * 3.0 + 3.0 * -1.0 + 2.0 * e * 4.0) / 5.0, 1e-5);
  EXPECT_NEAR(r.impulse_on_b_W_Ns.x(), 3.0 * (b.body.v_W.x() + 1.0), 1e-9);
  // The penetration (1 cm) is removed by moving the poses apart.
  EXPECT_GT(b.body.p_W.x() - a.body.p_W.x(), 0.99 + 0.009);
}

// An off-centre impact (the shapes sit off the CGs): linear and angular momentum about
// the origin are conserved, and the normal relative speed at the contact is -e times the
// approach.
TEST(VehicleContact, OffCentreImpactConservesMomentum) {
  const CollisionModel ma = one_sphere(0.3, Vec3(0.0, 0.2, 0.1), 0.4), mb = one_sphere(0.3, Vec3(0.0, -0.1, 0.0), 0.4);
  VehicleContactBody a{&ma, Vec3(0, 0, 0), {}}, b{&mb, Vec3(0.5, 0.3, 0.1), {}};
  a.body.mass_kg = 7.0;
  b.body.mass_kg = 4.0;
  a.body.inertia_inv_B = Vec3(1 / 0.3, 1 / 0.35, 1 / 0.5).asDiagonal();
  b.body.inertia_inv_B = Vec3(1 / 0.1, 1 / 0.2, 1 / 0.25).asDiagonal();
  a.body.q_WB = Quat(Eigen::AngleAxisd(0.2, Vec3(0, 0, 1)));
  a.body.p_W = a.origin_W;
  b.body.p_W = b.origin_W;
  a.body.v_W = Vec3(2.0, 0.1, 0);
  b.body.v_W = Vec3(-1.0, 0, 0.2);
  a.body.w_B = Vec3(0.1, 0, 0.3);
  auto momentum = [](const VehicleContactBody& x) { return x.body.mass_kg * x.body.v_W; };
  auto angular = [](const VehicleContactBody& x) {
    const Mat3 R = x.body.q_WB.toRotationMatrix();
    const Mat3 I_W = R * x.body.inertia_inv_B.inverse() * R.transpose();
    return Vec3(x.body.p_W.cross(x.body.mass_kg * x.body.v_W) + I_W * (R * x.body.w_B));
  };
  const Vec3 p0 = momentum(a) + momentum(b);
  // Angular momentum of the impulse exchange, about the origin, before any pose shift.
  VehicleContactBody a1 = a, b1 = b;
  const Vec3 l0 = angular(a) + angular(b);
  const VehicleContactResult r = resolve_vehicle_contact(a1, b1);
  ASSERT_GE(r.contacts, 1);
  EXPECT_NEAR((momentum(a1) + momentum(b1) - p0).norm(), 0.0, 1e-9);
  // Evaluate the angular momentum at the pre-shift positions (the shift is a pose fix).
  a1.body.p_W = a.body.p_W;
  b1.body.p_W = b.body.p_W;
  EXPECT_NEAR((angular(a1) + angular(b1) - l0).norm(), 0.0, 1e-9);
}

// Bounding spheres apart: no contact, nothing changes.
TEST(VehicleContact, ApartMeansNoContact) {
  const CollisionModel m = one_sphere(0.5, Vec3::Zero(), 0.5);
  VehicleContactBody a{&m, Vec3(0, 0, 0), {}}, b{&m, Vec3(1.01, 0, 0), {}};
  b.body.p_W = b.origin_W;
  a.body.v_W = Vec3(1, 0, 0);
  const VehicleContactResult r = resolve_vehicle_contact(a, b);
  EXPECT_EQ(r.contacts, 0);
  EXPECT_EQ(a.body.v_W, Vec3(1, 0, 0));
}

/// Two S1000 plants (motors off) at 30 m, `gap_m` between their CGs, a flying east at
/// 3 m/s and b west at 1 m/s.
std::string two_vehicles(double gap_m) {
  return R"(
scenario: {name: vehicle_contact_test, duration_s: 0.4, seed: 1}
rate_groups: {flight: {rate_hz: 100}}
world:
  origin: {latitude_deg: 60.1699, longitude_deg: 24.9384, altitude_m: 20.0}
  city: {source: none}
separation: {enabled: false}
templates:
  s1000:
    modules:
      self:
        type: multicopter_plant
        rate_group: flight
        params:
          vehicle_file: data/vehicles/dji_s1000.yaml
          initial: {rotor_speed: 0.0}
vehicles:
  a:
    template: s1000
    position_enu_m: [0.0, 0.0, 30.0]
    modules: {self: {params: {initial: {velocity_enu_mps: [3.0, 0.0, 0.0]}}}}
  b:
    template: s1000
    position_enu_m: [)" + std::to_string(gap_m) + R"(, 0.0, 30.0]
    modules: {self: {params: {initial: {velocity_enu_mps: [-1.0, 0.0, 0.0]}}}}
)";
}

struct Flight {
  std::unique_ptr<sim::Simulation> sim;
  MulticopterPlant* a = nullptr;
  MulticopterPlant* b = nullptr;
  std::size_t pass_vehicles = 0;
};

Flight fly(double gap_m, int workers) {
  runtime::ModuleFactory factory;
  sim::register_builtin_modules(factory);
  sim::RunOptions options;
  options.write_outputs = false;
  options.workers = workers;
  Flight f;
  f.sim = sim::Simulation::from_string(two_vehicles(gap_m), "vehicle_contact.yaml", options, factory);
  f.sim->step();  // initialises
  f.a = dynamic_cast<MulticopterPlant*>(f.sim->scheduler().find_module("a"));
  f.b = dynamic_cast<MulticopterPlant*>(f.sim->scheduler().find_module("b"));
  // Simulation::initialize adds the pass; a second call finds it (and adds nothing).
  f.pass_vehicles = sim::add_vehicle_contact_hook(f.sim->scheduler(), f.sim->vehicles(), f.sim->resources());
  return f;
}

// Head-on: the rotor-disk slabs (carbon, restitution 0.3) meet; the vehicles separate
// with the closing speed times e, momentum is conserved, and both plants list the event.
TEST(VehicleContact, TwoS1000sFlownHeadOnSeparateWithTheMaterialsRestitution) {
  Flight f = fly(1.8, 1);
  ASSERT_NE(f.a, nullptr);
  ASSERT_NE(f.b, nullptr);
  EXPECT_EQ(f.pass_vehicles, 2u);
  const double m_a = f.a->model().mass_properties().mass_kg, m_b = f.b->model().mass_properties().mass_kg;
  // Normal (x) velocity of b relative to a at the point where the rotor-disk slabs meet.
  auto slab_W = [](const MulticopterPlant& p) {
    for (const auto& shape : p.collision_model()->shapes) {
      if (shape.name == "rotor_disk") return Vec3(p.collision_origin_W() + p.contact_body().q_WB * shape.position_B_m);
    }
    return Vec3(Vec3::Constant(NAN));
  };
  auto relative_x = [&](const MulticopterPlant& pa, const MulticopterPlant& pb) {
    const ContactBody a = pa.contact_body(), b = pb.contact_body();
    const Vec3 point = 0.5 * (slab_W(pa) + slab_W(pb));
    const Vec3 ua = a.v_W + (a.q_WB * a.w_B).cross(point - a.p_W), ub = b.v_W + (b.q_WB * b.w_B).cross(point - b.p_W);
    return (ub - ua).x();
  };
  Vec3 va_before = Vec3::Zero(), vb_before = Vec3::Zero();
  double relative_before = 0.0;
  bool hit = false;
  while (f.sim->scheduler().time_s() < 0.4 && !hit) {
    va_before = f.a->contact_body().v_W;
    vb_before = f.b->contact_body().v_W;
    relative_before = relative_x(*f.a, *f.b);
    const std::size_t events_before = f.sim->events().size();
    f.sim->step();
    hit = f.sim->events().size() > events_before;
  }
  ASSERT_TRUE(hit);
  // The pass ran at the start of this tick, then the plants stepped once (0.01 s of drag
  // and gravity, no thrust): along x only drag acts (~0.003 m/s).
  const Vec3 va = f.a->contact_body().v_W, vb = f.b->contact_body().v_W;
  ASSERT_LT(relative_before, -3.9);
  EXPECT_NEAR(m_a * va.x() + m_b * vb.x(), m_a * va_before.x() + m_b * vb_before.x(), 0.01 * (m_a + m_b));
  // Newton's law at the contact (carbon on carbon: e = 0.3); the CGs separate a little
  // slower, since the contact sits above them and part of the impulse pitches the vehicles.
  EXPECT_NEAR(relative_x(*f.a, *f.b) / relative_before, -0.3, 0.3 * 0.03);
  EXPECT_GT(vb.x() - va.x(), 0.0);
  int named = 0;
  for (const auto& e : f.sim->events()) {
    if (e.text.find("collision a / b:") != std::string::npos) ++named;
  }
  EXPECT_EQ(named, 2);  // once in each plant's list ("a: collision a / b: 4.0 m/s", "b: ...")
  for (int k = 0; k < 200; ++k) f.sim->step();  // 0.2 s at the 1 kHz base rate
  EXPECT_GT(f.b->truth().position_enu_m.x() - f.a->truth().position_enu_m.x(), 1.43);  // apart again
}

// Negative control: 5 m apart, 0.4 s of flight closes 1.6 m: no contact, no event, and
// the velocities are those of two independent vehicles (drag only).
TEST(VehicleContact, VehiclesApartDoNotTouch) {
  Flight f = fly(5.0, 1);
  while (f.sim->scheduler().time_s() < 0.4 - 1e-9) f.sim->step();
  for (const auto& e : f.sim->events()) EXPECT_EQ(e.text.find("collision"), std::string::npos) << e.text;
  EXPECT_GT(f.a->contact_body().v_W.x(), 2.8);   // 3 m/s less drag
  EXPECT_LT(f.b->contact_body().v_W.x(), -0.95);  // -1 m/s less drag
}

// The pass runs serially between ticks: one and two workers give bit-identical states.
TEST(VehicleContact, SameResultWithOneAndTwoWorkers) {
  auto final_state = [](int workers) {
    Flight f = fly(1.8, workers);
    while (f.sim->scheduler().time_s() < 0.4 - 1e-9) f.sim->step();
    return std::make_pair(f.a->state(), f.b->state());
  };
  const auto one = final_state(1), two = final_state(2);
  EXPECT_EQ(one.first, two.first);
  EXPECT_EQ(one.second, two.second);
}

}  // namespace
}  // namespace canyon::models::contact
