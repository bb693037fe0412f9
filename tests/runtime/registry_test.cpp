// Registry (named variables) and Fields<T> (paths of struct members): the layer every tool
// uses to reach a module's variables (`--set`, logs, `canyon list`).

#include "canyon/runtime/registry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/input_error.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "canyon/core/error.hpp"
#include "canyon/core/frames.hpp"

namespace canyon::runtime {

/// A message with every kind of member Fields<T> knows: Vec3, Quat, arrays of scalars and of
/// vectors, int and bool.
struct ProbeMessage {
  Vec3 position_m = Vec3(1.0, 2.0, 3.0);
  Quat attitude = Quat::Identity();
  std::array<double, 3> gains{0.1, 0.2, 0.3};
  std::array<Vec3, 2> corners_m{Vec3(10.0, 11.0, 12.0), Vec3(20.0, 21.0, 22.0)};
  int mode = 4;
  bool armed = true;
};

template <>
struct Fields<ProbeMessage> {
  static void visit(ProbeMessage& m, FieldVisitor& f, std::string_view) {
    visit_field(f, "position_m", m.position_m, "m");
    visit_field(f, "attitude", m.attitude, "1");
    visit_field(f, "gains", m.gains, "1");
    visit_field(f, "corners_m", m.corners_m, "m");
    visit_field(f, "mode", m.mode);
    visit_field(f, "armed", m.armed);
  }
};

namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

using canyon::test::input_error_message;

VariableSpec make_double(const std::string& path, double* data, bool writable, double min = -INFINITY,
                     double max = INFINITY) {
  VariableSpec v;
  v.path = path;
  v.type = ScalarType::kDouble;
  v.kind = writable ? VariableKind::kParameter : VariableKind::kOutput;
  v.unit = "kg";
  v.min = min;
  v.max = max;
  v.writable = writable;
  v.data = data;
  return v;
}

std::vector<std::string> paths(const std::vector<const Variable*>& vars) {
  std::vector<std::string> out;
  for (const Variable* v : vars) out.push_back(v->path());
  return out;
}

TEST(Registry, FindsAddedVariablesByExactPath) {
  Registry reg;
  double mass = 1.5;
  const Variable& added = reg.add(make_double("uav1.payload_kg", &mass, true));
  EXPECT_EQ(added.path(), "uav1.payload_kg");
  const Variable* found = reg.find("uav1.payload_kg");
  ASSERT_NE(found, nullptr);
  EXPECT_EQ(found, &added);
  EXPECT_EQ(found->read(), 1.5);
  mass = 2.5;  // the registry reads the module's live storage, not a copy
  EXPECT_EQ(found->read(), 2.5);
  EXPECT_EQ(reg.find("uav1.payload"), nullptr);
  EXPECT_EQ(reg.find("uav1.payload_kg.x"), nullptr);
}

TEST(Registry, DuplicatePathIsAnInternalError) {
  Registry reg;
  double a = 0.0, b = 0.0;
  reg.add(make_double("m.x", &a, true));
  EXPECT_THROW(reg.add(make_double("m.x", &b, true)), InternalError);
  EXPECT_EQ(reg.all().size(), 1u);
}

TEST(Registry, MatchesGlobsInRegistrationOrder) {
  Registry reg;
  double d[6] = {};
  reg.add(make_double("uav1.rotor1.speed_radps", &d[0], false));
  reg.add(make_double("uav1.rotor0.speed_radps", &d[1], false));
  reg.add(make_double("uav1.rotor0.current_A", &d[2], false));
  reg.add(make_double("uav2.rotor0.speed_radps", &d[3], false));
  reg.add(make_double("uav1.cmd.motor[0]", &d[4], true));
  reg.add(make_double("uav1.cmd.motor[10]", &d[5], true));

  EXPECT_THAT(paths(reg.match("uav1.rotor*.speed_radps")),
              ElementsAre("uav1.rotor1.speed_radps", "uav1.rotor0.speed_radps"));
  EXPECT_THAT(
      paths(reg.match("uav?.rotor0.*")),
      ElementsAre("uav1.rotor0.speed_radps", "uav1.rotor0.current_A", "uav2.rotor0.speed_radps"));
  // '[' is literal; '?' is exactly one character.
  EXPECT_THAT(paths(reg.match("uav1.cmd.motor[?]")), ElementsAre("uav1.cmd.motor[0]"));
  EXPECT_THAT(paths(reg.match("uav1.cmd.motor[*]")),
              ElementsAre("uav1.cmd.motor[0]", "uav1.cmd.motor[10]"));
  EXPECT_EQ(reg.match("*").size(), 6u);
  EXPECT_TRUE(reg.match("uav3.*").empty());
  // A pattern without wildcards matches only the exact path.
  EXPECT_THAT(paths(reg.match("uav1.rotor0.current_A")), ElementsAre("uav1.rotor0.current_A"));
}

TEST(Registry, UnknownPathIsAnInputErrorWithASuggestion) {
  Registry reg;
  double mass = 1.0, other = 0.0;
  reg.add(make_double("uav1.payload_kg", &mass, true));
  reg.add(make_double("uav1.airframe_mass_kg", &other, true));
  EXPECT_EQ(reg.suggest("uav1.payload_kgg"), "uav1.payload_kg");
  EXPECT_EQ(reg.suggest("something.else.entirely"), "");
  const std::string msg = input_error_message([&] { reg.write("uav1.paylod_kg", 2.0); });
  EXPECT_THAT(msg, HasSubstr("unknown variable 'uav1.paylod_kg'"));
  EXPECT_THAT(msg, HasSubstr("did you mean 'uav1.payload_kg'"));
  EXPECT_EQ(mass, 1.0);
  // Far from anything: no misleading suggestion.
  EXPECT_THAT(input_error_message([&] { reg.write("zzz", 1.0); }),
              ::testing::Not(HasSubstr("did you mean")));
}

TEST(Registry, WriteRejectsVariablesThatAreNotWritable) {
  Registry reg;
  double speed = 400.0;
  VariableSpec v = make_double("uav1.rotor0.speed_radps", &speed, false);
  v.kind = VariableKind::kState;
  reg.add(v);
  const std::string msg = input_error_message([&] { reg.write("uav1.rotor0.speed_radps", 1.0); });
  EXPECT_THAT(msg, HasSubstr("uav1.rotor0.speed_radps"));
  EXPECT_THAT(msg, HasSubstr("state"));
  EXPECT_THAT(msg, HasSubstr("cannot be set"));
  EXPECT_EQ(speed, 400.0);
}

TEST(Registry, WriteRejectsOutOfRangeAndKeepsTheValue) {
  Registry reg;
  double soc = 0.5;
  reg.add(make_double("uav1.initial.battery_soc", &soc, true, 0.0, 1.0));
  reg.write("uav1.initial.battery_soc", 1.0);  // bounds are inclusive
  EXPECT_EQ(soc, 1.0);
  reg.write("uav1.initial.battery_soc", 0.0);
  EXPECT_EQ(soc, 0.0);
  const std::string msg = input_error_message([&] { reg.write("uav1.initial.battery_soc", 1.5); });
  EXPECT_THAT(msg, HasSubstr("uav1.initial.battery_soc"));
  EXPECT_THAT(msg, HasSubstr("outside its range"));
  EXPECT_THAT(msg, HasSubstr("kg"));  // the unit
  EXPECT_THROW(reg.write("uav1.initial.battery_soc", -1e-9), InputError);
  EXPECT_EQ(soc, 0.0);
}

TEST(Registry, WriteRejectsNonFiniteValues) {
  Registry reg;
  double x = 3.0;
  reg.add(make_double("m.x", &x, true));  // unbounded: only finiteness stops NaN
  EXPECT_THAT(input_error_message([&] { reg.write("m.x", std::nan("")); }), HasSubstr("finite"));
  EXPECT_THROW(reg.write("m.x", std::numeric_limits<double>::infinity()), InputError);
  EXPECT_THROW(reg.write("m.x", -std::numeric_limits<double>::infinity()), InputError);
  EXPECT_EQ(x, 3.0);
}

TEST(Registry, IntAndBoolVariablesAcceptOnlyRepresentableValues) {
  Registry reg;
  int count = 1;
  bool flag = false;
  VariableSpec vi;
  vi.path = "m.count";
  vi.type = ScalarType::kInt;
  vi.writable = true;
  vi.data = &count;
  reg.add(vi);
  VariableSpec vb;
  vb.path = "m.flag";
  vb.type = ScalarType::kBool;
  vb.writable = true;
  vb.data = &flag;
  reg.add(vb);

  reg.write("m.count", 7.0);
  EXPECT_EQ(count, 7);
  reg.write("m.count", -3.0);
  EXPECT_EQ(count, -3);
  EXPECT_EQ(reg.find("m.count")->read(), -3.0);
  EXPECT_THAT(input_error_message([&] { reg.write("m.count", 2.5); }), HasSubstr("integer"));
  EXPECT_EQ(count, -3);

  reg.write("m.flag", 1.0);
  EXPECT_TRUE(flag);
  EXPECT_EQ(reg.find("m.flag")->read(), 1.0);
  reg.write("m.flag", 0.0);
  EXPECT_FALSE(flag);
  EXPECT_THAT(input_error_message([&] { reg.write("m.flag", 0.5); }), HasSubstr("boolean"));
  EXPECT_THROW(reg.write("m.flag", 2.0), InputError);
  EXPECT_FALSE(flag);
}

// Regression (found by this test, fixed in fabc104): an int variable without an explicit
// range used to take any whole double through static_cast<int>, undefined behaviour
// outside the int range (it stored INT_MIN).
TEST(Registry, IntVariableRejectsValuesOutsideTheIntRange) {
  Registry reg;
  int count = 1;
  VariableSpec vi;
  vi.path = "m.count";
  vi.type = ScalarType::kInt;
  vi.writable = true;
  vi.data = &count;
  reg.add(vi);
  EXPECT_THROW(reg.write("m.count", 3e9), InputError) << "stored " << count;
  EXPECT_THROW(reg.write("m.count", -1e12), InputError) << "stored " << count;
  EXPECT_EQ(count, 1);
}

TEST(Fields, StructMembersGetDottedAndIndexedPaths) {
  Registry reg;
  ProbeMessage m;
  reg.add_fields("uav1.probe", m, VariableKind::kOutput, "", "probe message", false);

  const std::vector<std::string> expected = {
      "uav1.probe.position_m.x",   "uav1.probe.position_m.y",   "uav1.probe.position_m.z",
      "uav1.probe.attitude.w",     "uav1.probe.attitude.x",     "uav1.probe.attitude.y",
      "uav1.probe.attitude.z",     "uav1.probe.gains[0]",       "uav1.probe.gains[1]",
      "uav1.probe.gains[2]",       "uav1.probe.corners_m[0].x", "uav1.probe.corners_m[0].y",
      "uav1.probe.corners_m[0].z", "uav1.probe.corners_m[1].x", "uav1.probe.corners_m[1].y",
      "uav1.probe.corners_m[1].z", "uav1.probe.mode",           "uav1.probe.armed"};
  std::vector<std::string> got;
  for (const auto& v : reg.all()) got.push_back(v->path());
  EXPECT_EQ(got, expected);

  // Each leaf points at its member, with its unit and scalar type.
  const Variable* y = reg.find("uav1.probe.position_m.y");
  ASSERT_NE(y, nullptr);
  EXPECT_EQ(y->data(), &m.position_m.y());
  EXPECT_EQ(y->unit(), "m");
  EXPECT_EQ(y->type(), ScalarType::kDouble);
  EXPECT_EQ(y->kind(), VariableKind::kOutput);
  EXPECT_EQ(y->description(), "probe message");
  EXPECT_FALSE(y->writable());
  EXPECT_EQ(reg.find("uav1.probe.corners_m[1].z")->data(), &m.corners_m[1].z());
  EXPECT_EQ(reg.find("uav1.probe.corners_m[1].z")->read(), 22.0);
  EXPECT_EQ(reg.find("uav1.probe.attitude.w")->read(), 1.0);
  EXPECT_EQ(reg.find("uav1.probe.gains[2]")->read(), 0.3);
  EXPECT_EQ(reg.find("uav1.probe.mode")->type(), ScalarType::kInt);
  EXPECT_EQ(reg.find("uav1.probe.mode")->read(), 4.0);
  EXPECT_EQ(reg.find("uav1.probe.armed")->type(), ScalarType::kBool);
  EXPECT_EQ(reg.find("uav1.probe.armed")->read(), 1.0);
  EXPECT_EQ(reg.find("uav1.probe.gains[2]")->unit(), "1");
  EXPECT_EQ(reg.find("uav1.probe.mode")->unit(), "");
}

TEST(Fields, WritableFieldsWriteThroughToTheStruct) {
  Registry reg;
  ProbeMessage m;
  reg.add_fields("in", m, VariableKind::kInput, "", "", true);
  reg.write("in.corners_m[0].y", -5.0);
  reg.write("in.gains[1]", 0.75);
  reg.write("in.mode", 2.0);
  reg.write("in.armed", 0.0);
  EXPECT_EQ(m.corners_m[0].y(), -5.0);
  EXPECT_EQ(m.gains[1], 0.75);
  EXPECT_EQ(m.mode, 2);
  EXPECT_FALSE(m.armed);
  EXPECT_THROW(reg.write("in.mode", 0.5), InputError);
}

TEST(Fields, ScalarAndVectorValuesAtTheTopLevel) {
  Registry reg;
  double d = 0.25;
  Vec3 v(1.0, 2.0, 3.0);
  std::array<int, 2> counts{5, 6};
  reg.add_fields("m.d", d, VariableKind::kState, "s", "", false);
  reg.add_fields("m.v", v, VariableKind::kState, "m/s", "", false);
  reg.add_fields("m.counts", counts, VariableKind::kState, "", "", false);
  EXPECT_EQ(reg.find("m.d")->read(), 0.25);
  EXPECT_EQ(reg.find("m.d")->unit(), "s");
  EXPECT_EQ(reg.find("m.v.z")->read(), 3.0);
  EXPECT_EQ(reg.find("m.v.z")->unit(), "m/s");
  EXPECT_EQ(reg.find("m.counts[1]")->read(), 6.0);
  EXPECT_EQ(reg.find("m.counts[1]")->type(), ScalarType::kInt);
  EXPECT_EQ(reg.all().size(), 6u);
}

// The registry stores a variable as three pointers and interns the rest (registry.hpp);
// each variable still answers with its own path, owner, range and value.
TEST(Registry, VariablesOfIdenticalVehiclesShareMetadataButKeepTheirOwnPathOwnerAndValue) {
  Registry reg;
  double a = 1.0, b = 2.0, top = 3.0;
  const int owner_a = 0, owner_b = 0;
  reg.set_owner(&owner_a);
  reg.add("uav1.fcs.gain", ScalarType::kDouble, VariableKind::kParameter, "1/s", "roll gain", true, &a, 0.0, 10.0);
  reg.set_owner(&owner_b);
  reg.add("uav2.fcs.gain", ScalarType::kDouble, VariableKind::kParameter, "1/s", "roll gain", true, &b, 0.0, 10.0);
  reg.set_owner(nullptr);
  reg.add(VariableSpec{.path = "wind", .kind = VariableKind::kState, .unit = "m/s", .data = &top});  // no '.'
  const Variable* v1 = reg.find("uav1.fcs.gain");
  const Variable* v2 = reg.find("uav2.fcs.gain");
  ASSERT_NE(v1, nullptr);
  ASSERT_NE(v2, nullptr);
  EXPECT_EQ(v1->path(), "uav1.fcs.gain");
  EXPECT_EQ(v2->path(), "uav2.fcs.gain");
  EXPECT_EQ(v1->owner(), &owner_a);
  EXPECT_EQ(v2->owner(), &owner_b);
  EXPECT_EQ(v2->unit(), "1/s");
  EXPECT_EQ(v2->description(), "roll gain");
  EXPECT_EQ(v2->max(), 10.0);
  EXPECT_EQ(v1->unit().data(), v2->unit().data()) << "one copy of the metadata";
  reg.write("uav2.fcs.gain", 4.0);
  EXPECT_EQ(a, 1.0);
  EXPECT_EQ(b, 4.0);
  EXPECT_THROW(reg.write("uav1.fcs.gain", 11.0), InputError);
  EXPECT_EQ(reg.find("wind")->path(), "wind");
  EXPECT_EQ(reg.find("wind")->read(), 3.0);
  EXPECT_EQ(reg.find("wind")->owner(), nullptr);
  EXPECT_EQ(reg.find("win"), nullptr);
  EXPECT_EQ(reg.find("wind."), nullptr);
  EXPECT_EQ(reg.find("uav1"), nullptr);
  EXPECT_EQ(reg.find(""), nullptr);
  EXPECT_THAT(paths(reg.match("wind*")), ElementsAre("wind"));
  EXPECT_TRUE(reg.match("wind.*").empty());
  EXPECT_THAT(paths(reg.match("*")), ElementsAre("uav1.fcs.gain", "uav2.fcs.gain", "wind"));
}

// `match` visits only the variables of a literal first segment; a segment registered in
// several runs (a vehicle's modules between others) still comes back in registration order.
TEST(Registry, MatchUnderALiteralFirstSegmentKeepsRegistrationOrderAcrossRuns) {
  Registry reg;
  std::vector<double> d(400);
  std::vector<std::string> expected;
  for (int i = 0; i < 400; ++i) {  // enough to grow the index several times
    const std::string path = (i % 3 == 0 ? "uav1" : i % 3 == 1 ? "uav2" : "uav10") + std::string(".m") +
                             std::to_string(i / 7) + ".x" + std::to_string(i);
    reg.add(path, ScalarType::kDouble, VariableKind::kOutput, "", "", false, &d[static_cast<std::size_t>(i)]);
    if (i % 3 == 0 && path.find(".m1") != std::string::npos) expected.push_back(path);
  }
  ASSERT_EQ(reg.all().size(), 400u);
  std::size_t index = 0;
  for (const Variable* v : reg.all()) {
    EXPECT_EQ(reg.find(v->path()), v);
    EXPECT_EQ(v->data(), &d[index++]);
  }
  EXPECT_EQ(reg.all()[5], reg.find(reg.all()[5]->path()));
  EXPECT_EQ(paths(reg.match("uav1.m1*")), expected);
  EXPECT_EQ(reg.match("uav1.*").size(), 134u);
  EXPECT_EQ(reg.match("uav1*").size(), 400u - 133u);  // uav1 and uav10
  EXPECT_EQ(reg.match("uav?.*").size(), 267u);
  EXPECT_TRUE(reg.match("uav3.*").empty());
}

TEST(Registry, KindAndTypeNames) {
  EXPECT_EQ(to_string(VariableKind::kParameter), "parameter");
  EXPECT_EQ(to_string(VariableKind::kInput), "input");
  EXPECT_EQ(to_string(VariableKind::kOutput), "output");
  EXPECT_EQ(to_string(VariableKind::kState), "state");
  EXPECT_EQ(to_string(ScalarType::kDouble), "double");
  EXPECT_EQ(to_string(ScalarType::kInt), "int");
  EXPECT_EQ(to_string(ScalarType::kBool), "bool");
}

}  // namespace
}  // namespace canyon::runtime
