#include "canyon/config/config_tree.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/input_error.hpp"
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "canyon/core/error.hpp"

namespace canyon::config {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

/// The message of the InputError `f` throws (a test failure if it throws none).
using canyon::test::input_error_message;

const Node& at(const Node& node, std::string_view key) {
  const Node* child = node.find(key);
  if (child == nullptr) throw std::runtime_error("no key " + std::string(key));
  return *child;
}

TEST(ParseString, RecordsFileLineColumnAndKeyPathOfEveryNode) {
  const Node root = parse_string(R"(vehicle:
  mass_kg: 1.5
  rotors:
    - position_m: [0.1, 0.2, 0.0]
    - position_m: [-0.1, 0.2, 0.0]
)",
                                 "quad.yaml");
  const Node& mass = at(at(root, "vehicle"), "mass_kg");
  EXPECT_EQ(mass.text(), "1.5");
  EXPECT_EQ(mass.location().describe(), "quad.yaml:2:12: vehicle.mass_kg");

  const Node& rotors = at(at(root, "vehicle"), "rotors");
  ASSERT_EQ(rotors.items().size(), 2u);
  const Node& x = at(rotors.items()[1], "position_m").items()[0];
  EXPECT_EQ(x.text(), "-0.1");
  EXPECT_EQ(x.location().describe(), "quad.yaml:5:20: vehicle.rotors[1].position_m[0]");
  // Collections are located at their key, so errors about them point at `rotors:`.
  EXPECT_EQ(rotors.location().describe(), "quad.yaml:3:3: vehicle.rotors");
}

TEST(ParseString, QuotedAndBlockScalarsAreStrings) {
  const Node root = parse_string("a: \"5\"\nb: 5\nc: !!str 5\nd: |\n  text\ne:\n", "t.yaml");
  EXPECT_TRUE(at(root, "a").quoted());
  EXPECT_FALSE(at(root, "b").quoted());
  EXPECT_TRUE(at(root, "c").quoted());
  EXPECT_TRUE(at(root, "d").quoted());
  EXPECT_EQ(at(root, "d").text(), "text\n");
  EXPECT_TRUE(at(root, "e").is_null());
  EXPECT_EQ(at(root, "e").location().line, 6);
}

TEST(ParseString, EmptyTextIsNull) { EXPECT_TRUE(parse_string("", "empty.yaml").is_null()); }

TEST(ParseString, DuplicateKeyIsAnErrorAtTheSecondKey) {
  EXPECT_EQ(input_error_message([] { parse_string("a:\n  b: 1\n  c: 2\n  b: 3\n", "t.yaml"); }),
            "t.yaml:4:3: a.b: duplicate key 'b' (first set at line 2)");
}

TEST(ParseString, MalformedYamlReportsFileLineAndColumn) {
  const std::string message =
      input_error_message([] { parse_string("a: 1\nb: [1, 2\nc: 3\n", "bad.yaml"); });
  EXPECT_THAT(message, StartsWith("bad.yaml:3:"));
  EXPECT_THAT(message, HasSubstr("malformed YAML"));
}

TEST(ParseString, OnlyOneDocumentAndOnlyScalarKeys) {
  EXPECT_THAT(input_error_message([] { parse_string("a: 1\n---\nb: 2\n", "t.yaml"); }),
              HasSubstr("t.yaml:2:1: expected one YAML document"));
  EXPECT_THAT(input_error_message([] { parse_string("? [a, b]\n: 1\n", "t.yaml"); }),
              HasSubstr("map keys must be plain scalars"));
}

TEST(ParseString, AliasCopiesTheAnchoredValueUnderItsOwnKeyPath) {
  const Node root = parse_string("a: &motor {kv: 920}\nb: *motor\n", "t.yaml");
  const Node& kv = at(at(root, "b"), "kv");
  EXPECT_EQ(kv.text(), "920");
  EXPECT_EQ(kv.location().key, "b.kv");
  EXPECT_EQ(kv.location().line, 1);  // where the value was written
}

/// Writes fragments under a fresh temporary folder, removed afterwards.
class IncludeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() / ("canyon_config_test_" + std::to_string(::getpid())) / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_.parent_path()); }

  fs::path write(const std::string& relative, std::string_view text) {
    const fs::path file = dir_ / relative;
    fs::create_directories(file.parent_path());
    std::ofstream(file) << text;
    return file;
  }

  fs::path dir_;
};

TEST_F(IncludeTest, IncludesMergeInListedOrderThenOwnKeysOverride) {
  write("a.yaml", R"(sim: {dt_s: 0.01, duration_s: 10}
vehicle:
  mass_kg: 1.0
  rotors: [1, 2, 3, 4]
  aero: {cd: 0.5, area_m2: 0.1}
)");
  write("b.yaml", "sim: {duration_s: 20}\nvehicle:\n  rotors: [5, 6]\n");
  const fs::path main = write("main.yaml", R"(include: [a.yaml, b.yaml]
vehicle:
  mass_kg: 2.0
  aero: {cd: 0.7}
)");
  const Node root = load_file(main);
  EXPECT_EQ(root.find("include"), nullptr);
  const Node& sim = at(root, "sim");
  EXPECT_EQ(at(sim, "dt_s").text(), "0.01");
  EXPECT_EQ(at(sim, "duration_s").text(), "20");  // b.yaml after a.yaml
  EXPECT_THAT(at(sim, "duration_s").location().file, HasSubstr("b.yaml"));

  const Node& vehicle = at(root, "vehicle");
  EXPECT_EQ(at(vehicle, "mass_kg").text(), "2.0");  // the including file wins
  EXPECT_EQ(at(vehicle, "mass_kg").location().line, 3);
  EXPECT_THAT(at(vehicle, "mass_kg").location().file, HasSubstr("main.yaml"));
  // Sequences replace, they do not concatenate.
  ASSERT_EQ(at(vehicle, "rotors").items().size(), 2u);
  EXPECT_EQ(at(vehicle, "rotors").items()[0].text(), "5");
  // Maps merge key by key.
  EXPECT_EQ(at(at(vehicle, "aero"), "cd").text(), "0.7");
  EXPECT_EQ(at(at(vehicle, "aero"), "area_m2").text(), "0.1");
  EXPECT_THAT(at(at(vehicle, "aero"), "area_m2").location().file, HasSubstr("a.yaml"));
}

TEST_F(IncludeTest, NestedIncludesResolveRelativeToTheIncludingFileFirst) {
  write("parts/motor.yaml", "motor: {kv: 1}\n");  // must not be picked
  write("vehicles/parts/motor.yaml", "motor: {kv: 920}\n");
  write("vehicles/quad.yaml", "include: parts/motor.yaml\nmass_kg: 1.2\n");
  const fs::path main = write("main.yaml", "include: vehicles/quad.yaml\n");
  const Node root = load_file(main);
  EXPECT_EQ(at(at(root, "motor"), "kv").text(), "920");
  EXPECT_EQ(at(root, "mass_kg").text(), "1.2");
}

TEST_F(IncludeTest, SearchPathsAreTriedAfterTheIncludingDirectory) {
  write("lib/common.yaml", "gravity_mps2: 9.81\n");
  const fs::path main = write("scenarios/main.yaml", "include: common.yaml\n");
  EXPECT_THAT(input_error_message([&] { load_file(main); }), HasSubstr("cannot find include file"));
  const Node root = load_file(main, {.search_paths = {dir_ / "lib"}});
  EXPECT_EQ(at(root, "gravity_mps2").text(), "9.81");

  // Inline text has no directory of its own: only the search paths apply.
  const Node inline_root =
      parse_string("include: common.yaml\nx: 1\n", "inline", {.search_paths = {dir_ / "lib"}});
  EXPECT_EQ(at(inline_root, "gravity_mps2").text(), "9.81");
}

TEST_F(IncludeTest, CycleIsAnErrorNamingTheIncludingFileAndLine) {
  const fs::path a = write("a.yaml", "x: 1\ninclude: b.yaml\n");
  write("b.yaml", "y: 2\ninclude:\n  - a.yaml\n");
  const std::string message = input_error_message([&] { load_file(a); });
  EXPECT_THAT(message, HasSubstr("b.yaml:3:5: include[0]: include cycle: "));
  EXPECT_THAT(message, HasSubstr("a.yaml -> "));
}

TEST_F(IncludeTest, MissingIncludeFileNamesTheIncludingFileAndLine) {
  const fs::path main = write("main.yaml", "sim: {}\ninclude:\n  - here.yaml\n  - nope.yaml\n");
  write("here.yaml", "a: 1\n");
  const std::string message = input_error_message([&] { load_file(main); });
  EXPECT_THAT(message,
              HasSubstr("main.yaml:4:5: include[1]: cannot find include file 'nope.yaml'"));
}

TEST_F(IncludeTest, IncludeMustNameFilesAndFilesMustHoldMaps) {
  const fs::path bad_key = write("bad_key.yaml", "include: {a: 1}\n");
  EXPECT_THAT(input_error_message([&] { load_file(bad_key); }),
              HasSubstr("bad_key.yaml:1:1: include: expected a file name or a list"));
  write("list.yaml", "- 1\n- 2\n");
  const fs::path main = write("main.yaml", "include: list.yaml\n");
  EXPECT_THAT(input_error_message([&] { load_file(main); }),
              HasSubstr("list.yaml:1:1: an included file must hold a map"));
  EXPECT_THAT(input_error_message([&] { load_file(dir_ / "absent.yaml"); }), HasSubstr("cannot read file"));
}

// A default city swapped for a file: `!replace` takes the inherited map wholesale instead
// of merging into it, `!delete` removes the inherited key; siblings are untouched.
const char* const kCityBase = R"(world:
  origin: {latitude_deg: 60.17, longitude_deg: 24.94}
  city:
    source: procedural
    procedural: {seed: 1, blocks_east: 8}
  traffic: {cars: 40}
)";

TEST_F(IncludeTest, ReplaceTakesTheInheritedMapWholesale) {
  write("city.yaml", kCityBase);
  const fs::path main = write("main.yaml", R"(include: city.yaml
world:
  city: !replace {source: data/cities/helsinki.osm.pbf}
)");
  const Node root = load_file(main);
  const Node& city = at(at(root, "world"), "city");
  ASSERT_EQ(city.entries().size(), 1u);  // no `procedural:` left over
  EXPECT_EQ(at(city, "source").text(), "data/cities/helsinki.osm.pbf");
  EXPECT_EQ(city.directive(), Node::Directive::kMerge);  // resolved
  EXPECT_EQ(at(at(at(root, "world"), "traffic"), "cars").text(), "40");
  // Negative control: without the tag the maps merge and `procedural:` survives.
  const Node merged = load_file(write("plain.yaml", "include: city.yaml\nworld:\n  city: {source: x.osm}\n"));
  EXPECT_NE(at(at(merged, "world"), "city").find("procedural"), nullptr);
}

TEST_F(IncludeTest, DeleteRemovesTheInheritedKey) {
  write("city.yaml", kCityBase);
  const fs::path main = write("main.yaml", "include: city.yaml\nworld:\n  city: !delete\n  traffic: !delete null\n");
  const Node root = load_file(main);
  const Node& world = at(root, "world");
  EXPECT_EQ(world.find("city"), nullptr);
  EXPECT_EQ(world.find("traffic"), nullptr);
  EXPECT_NE(world.find("origin"), nullptr);
  // The whole section, replaced by a file city.
  const Node swapped = load_file(write(
      "swapped.yaml", "include: city.yaml\nworld: !replace\n  city: {source: data/cities/helsinki.osm.pbf}\n"));
  ASSERT_EQ(at(swapped, "world").entries().size(), 1u);
  EXPECT_EQ(at(at(at(swapped, "world"), "city"), "source").text(), "data/cities/helsinki.osm.pbf");
}

// Directives act on everything merged before them in include order (depth first), however
// deep the file that carries them: top includes [city, mid], mid includes [no_city].
TEST_F(IncludeTest, DirectivesWorkThroughAnyDepthOfIncludes) {
  write("city.yaml", kCityBase);
  write("no_city.yaml", "world:\n  city: !delete\n");
  write("mid.yaml", "include: no_city.yaml\nworld:\n  traffic: {cars: 5}\n");
  const Node deleted = load_file(write("top.yaml", "include: [city.yaml, mid.yaml]\n"));
  EXPECT_EQ(at(deleted, "world").find("city"), nullptr);
  EXPECT_EQ(at(at(at(deleted, "world"), "traffic"), "cars").text(), "5");

  // A value set after a delete does not merge with what came before the delete.
  write("file_city.yaml", "include: no_city.yaml\nworld:\n  city: {source: a.osm}\n");
  const Node refilled = load_file(write("top2.yaml", "include: [city.yaml, file_city.yaml]\n"));
  const Node& city = at(at(refilled, "world"), "city");
  ASSERT_EQ(city.entries().size(), 1u);
  EXPECT_EQ(at(city, "source").text(), "a.osm");

  // A `!replace` deep down replaces at the outer level too, and later plain keys merge on top.
  write("replacing.yaml", "world:\n  city: !replace {source: b.osm}\n");
  write("mid3.yaml", "include: replacing.yaml\nworld:\n  city: {origin_note: x}\n");
  const Node replaced = load_file(write("top3.yaml", "include: [city.yaml, mid3.yaml]\n"));
  const Node& city3 = at(at(replaced, "world"), "city");
  ASSERT_EQ(city3.entries().size(), 2u);
  EXPECT_EQ(at(city3, "source").text(), "b.osm");
  EXPECT_EQ(city3.find("procedural"), nullptr);
}

TEST_F(IncludeTest, DirectiveErrorsNameFileLineAndKey) {
  write("city.yaml", kCityBase);
  const auto error = [&](const std::string& name, const std::string& text) {
    const fs::path file = write(name, text);
    return input_error_message([&] { load_file(file); });
  };
  // Nothing to delete (a misspelt key must not pass silently).
  EXPECT_THAT(error("typo.yaml", "include: city.yaml\nworld:\n  ctiy: !delete\n"),
              HasSubstr("typo.yaml:3:3: world.ctiy: '!delete': no earlier file sets 'world.ctiy'"));
  EXPECT_THAT(error("unknown.yaml", "include: city.yaml\nworld:\n  city: !replce {source: a.osm}\n"),
              HasSubstr("unknown.yaml:3:3: world.city: unknown tag '!replce' (known: !replace, !delete)"));
  EXPECT_THAT(error("standard.yaml", "a: !!int 5\n"), HasSubstr("standard.yaml:1:4: a: unknown tag '!!int'"));
  EXPECT_THAT(error("valued.yaml", "include: city.yaml\nworld:\n  city: !delete {a: 1}\n"),
              HasSubstr("valued.yaml:3:3: world.city: '!delete' takes no value"));
  EXPECT_THAT(error("valued2.yaml", "include: city.yaml\nworld: {traffic: !delete 5}\n"),
              HasSubstr("valued2.yaml:2:9: world.traffic: '!delete' takes no value"));
  EXPECT_THAT(error("scalar.yaml", "a: !replace 5\n"),
              HasSubstr("scalar.yaml:1:4: a: '!replace' applies to a map or a sequence"));
  EXPECT_THAT(error("key.yaml", "!replace a: 1\n"), HasSubstr("key.yaml:1:1: a map key cannot carry a tag"));
  EXPECT_THAT(error("item.yaml", "a: [1, !delete]\n"),
              HasSubstr("item.yaml:1:8: a[1]: '!delete' removes a map key, not a sequence item"));
  // Inline text too.
  EXPECT_THAT(input_error_message([] { parse_string("x: !delete\n", "inline.yaml"); }),
              HasSubstr("inline.yaml:1:1: x: '!delete': no earlier file sets 'x'"));
}

const SourceLocation kCommandLine{"--set", 0, 0, ""};

Node sample() {
  return parse_string(R"(vehicle:
  mass_kg: 1.5
  rotors:
    - {kv: 920}
    - {kv: 920}
wind:
)",
                      "s.yaml");
}

TEST(ApplyOverride, ReplacesAnExistingValueAndRecordsTheOrigin) {
  Node root = sample();
  apply_override(root, "vehicle.mass_kg=2.5", kCommandLine);
  const Node& mass = at(at(root, "vehicle"), "mass_kg");
  EXPECT_EQ(mass.text(), "2.5");
  EXPECT_EQ(mass.location().describe(), "--set: vehicle.mass_kg");
}

TEST(ApplyOverride, CreatesMissingIntermediateMaps) {
  Node root = sample();
  apply_override(root, "sim.logging.rate_hz=50", kCommandLine);
  apply_override(root, "wind.speed_mps=3", kCommandLine);  // `wind:` was null
  const Node& rate = at(at(at(root, "sim"), "logging"), "rate_hz");
  EXPECT_EQ(rate.text(), "50");
  EXPECT_EQ(rate.location().describe(), "--set: sim.logging.rate_hz");
  EXPECT_EQ(at(at(root, "wind"), "speed_mps").text(), "3");
  EXPECT_EQ(at(at(root, "vehicle"), "mass_kg").text(), "1.5");  // untouched
}

TEST(ApplyOverride, IndexesIntoSequences) {
  Node root = sample();
  apply_override(root, "vehicle.rotors[1].kv=880", kCommandLine);
  const Node& rotors = at(at(root, "vehicle"), "rotors");
  EXPECT_EQ(at(rotors.items()[0], "kv").text(), "920");
  EXPECT_EQ(at(rotors.items()[1], "kv").text(), "880");

  apply_override(root, "vehicle.rotors[0]={kv: 700, cw: true}", kCommandLine);
  const Node& first = at(at(root, "vehicle"), "rotors").items()[0];
  EXPECT_EQ(at(first, "kv").text(), "700");
  EXPECT_EQ(at(first, "cw").location().describe(), "--set: vehicle.rotors[0].cw");
}

TEST(ApplyOverride, ValueIsParsedAsYaml) {
  Node root = sample();
  apply_override(root, "vehicle.position_m=[1, 2, 3]", kCommandLine);
  const Node& position = at(at(root, "vehicle"), "position_m");
  ASSERT_TRUE(position.is_sequence());
  ASSERT_EQ(position.items().size(), 3u);
  EXPECT_EQ(position.items()[2].location().key, "vehicle.position_m[2]");
  apply_override(root, "name=\"5\"", kCommandLine);
  EXPECT_TRUE(at(root, "name").quoted());
  apply_override(root, "vehicle=~", kCommandLine);  // maps are replaced, not merged
  EXPECT_TRUE(at(root, "vehicle").is_null());
}

TEST(ApplyOverride, BadPathsAndValuesAreErrorsAtTheOrigin) {
  Node root = sample();
  const auto error = [&](std::string_view assignment) {
    return input_error_message([&] { apply_override(root, assignment, kCommandLine); });
  };
  EXPECT_EQ(error("vehicle.rotors[2].kv=1"),
            "--set: vehicle.rotors[2].kv: index 2 is past the end of 'vehicle.rotors' (2 items)");
  EXPECT_THAT(error("vehicle.mass_kg.x=1"),
              HasSubstr("cannot set key 'x' inside 'vehicle.mass_kg': it is a scalar"));
  EXPECT_THAT(error("vehicle[0]=1"), HasSubstr("cannot index 'vehicle': it is a map"));
  EXPECT_THAT(error("vehicle.mass_kg"), HasSubstr("expected key.path=value"));
  EXPECT_THAT(error("=1"), HasSubstr("empty key"));
  EXPECT_THAT(error("a..b=1"), HasSubstr("empty key"));
  EXPECT_THAT(error("a.=1"), HasSubstr("empty key"));
  EXPECT_THAT(error("a]=1"), HasSubstr("unexpected ']'"));
  EXPECT_THAT(error("a[x]=1"), HasSubstr("index 'x' is not a non-negative integer"));
  EXPECT_THAT(error("a[-1]=1"), HasSubstr("not a non-negative integer"));
  EXPECT_THAT(error("a[1=1"), HasSubstr("missing ']'"));
  EXPECT_THAT(error("a[1]b=1"), HasSubstr("unexpected 'b'"));
  EXPECT_THAT(error("extra.rotors[0]=1"), HasSubstr("cannot index 'extra.rotors': it is a map"));
  EXPECT_THAT(error("vehicle.mass_kg=[1,"),
              StartsWith("--set: vehicle.mass_kg: value '[1,' is not valid YAML: malformed YAML"));
  // Failed assignments change nothing, not even the maps they would have created.
  EXPECT_EQ(root, sample());
}

TEST(ApplyOverride, DeleteRemovesAKeyAndReplaceIsTheDefault) {
  Node root = sample();
  apply_override(root, "vehicle.mass_kg=!delete", kCommandLine);
  EXPECT_EQ(at(root, "vehicle").find("mass_kg"), nullptr);
  EXPECT_NE(at(root, "vehicle").find("rotors"), nullptr);
  apply_override(root, "vehicle=!replace {mass_kg: 3}", kCommandLine);
  EXPECT_EQ(at(root, "vehicle").entries().size(), 1u);
  EXPECT_EQ(at(root, "vehicle").directive(), Node::Directive::kMerge);

  Node fresh = sample();
  const auto error = [&](std::string_view assignment) {
    return input_error_message([&] { apply_override(fresh, assignment, kCommandLine); });
  };
  EXPECT_EQ(error("vehicle.masss_kg=!delete"),
            "--set: vehicle.masss_kg: '!delete': there is no 'vehicle.masss_kg' to delete");
  EXPECT_THAT(error("nothing.here=!delete"), HasSubstr("there is no 'nothing.here' to delete"));
  EXPECT_THAT(error("wind.x=!delete"), HasSubstr("there is no 'wind.x' to delete"));
  EXPECT_THAT(error("vehicle.rotors[0]=!delete"), HasSubstr("not a sequence item"));
  EXPECT_THAT(error("vehicle={mass_kg: !delete}"),
              HasSubstr("--set: vehicle: value '{mass_kg: !delete}': '!delete': no earlier file sets"));
  EXPECT_THAT(error("vehicle=!bogus {}"), HasSubstr("unknown tag '!bogus'"));
  EXPECT_EQ(fresh, sample());
}

TEST(ToYaml, RoundTripsToAnEqualTree) {
  const Node root = parse_string(R"(name: "x500"
number_as_string: "42"
mass_kg: 1.5
flags: {armed: false, note: ~}
empty_map: {}
empty_list: []
rotors:
  - position_m: [0.1, -0.2, 0]
    spin: cw
  - position_m: [-0.1, 0.2, 0]
    spin: ccw
nested:
  - [1, 2]
  - [3, 4]
)",
                                 "t.yaml");
  const std::string yaml = to_yaml(root);
  EXPECT_THAT(yaml, HasSubstr("position_m: [0.1, -0.2, 0]"));
  EXPECT_THAT(yaml, HasSubstr("number_as_string: \"42\""));
  EXPECT_EQ(parse_string(yaml, "again.yaml"), root);

  Node changed = root;
  apply_override(changed, "flags.armed=true", kCommandLine);
  EXPECT_FALSE(changed == root);
}

TEST_F(IncludeTest, LeavesListTheFileAndLineOfEveryFinalValue) {
  write("base.yaml", "sim:\n  dt_s: 0.01\nvehicle:\n  mass_kg: 1.0\n  rotors: []\n");
  Node root = load_file(write("main.yaml", "include: base.yaml\nvehicle:\n  arm_m: 0.2\n"));
  apply_override(root, "vehicle.mass_kg=2.5", kCommandLine);

  std::vector<std::string> keys;
  for (const Node* leaf : leaves(root)) keys.push_back(leaf->location().key);
  EXPECT_EQ(keys, (std::vector<std::string>{"sim.dt_s", "vehicle.mass_kg", "vehicle.rotors",
                                            "vehicle.arm_m"}));
  const std::string listing = describe_leaves(root);
  EXPECT_THAT(listing,
              HasSubstr("sim.dt_s: 0.01  # " + (dir_ / "base.yaml").generic_string() + ":2\n"));
  EXPECT_THAT(listing, HasSubstr("vehicle.mass_kg: 2.5  # --set\n"));
  EXPECT_THAT(listing, HasSubstr("vehicle.rotors: []  # "));
  EXPECT_THAT(listing,
              HasSubstr("vehicle.arm_m: 0.2  # " + (dir_ / "main.yaml").generic_string() + ":3\n"));
}

}  // namespace
}  // namespace canyon::config
