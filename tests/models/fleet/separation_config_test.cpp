#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../../support/input_error.hpp"
#include "canyon/config/config_tree.hpp"
#include "canyon/models/fleet/separation_config.hpp"

namespace canyon::models::fleet {
namespace {

using ::testing::HasSubstr;
using canyon::test::input_error_message;

SeparationParams read(const std::string& yaml) {
  const config::Node root = config::parse_string(yaml, "s.yaml");
  config::MapReader r(root);
  SeparationParams p = read_separation_params(r);
  r.finish();
  return p;
}

TEST(SeparationConfig, EmptyMapGivesTheCitedDefaults) {
  const SeparationParams p = read("{}");
  EXPECT_DOUBLE_EQ(p.horizontal_well_clear_m, 50.0);
  EXPECT_DOUBLE_EQ(p.vertical_well_clear_m, 15.0);
  EXPECT_DOUBLE_EQ(p.horizontal_nmac_m, 50 * 0.3048);  // sNMAC 50 ft
  EXPECT_DOUBLE_EQ(p.vertical_nmac_m, 15 * 0.3048);    // sNMAC 15 ft
  EXPECT_DOUBLE_EQ(p.rate_hz, 10.0);
  EXPECT_FALSE(p.record_all_encounters);
}

TEST(SeparationConfig, ReadsEveryKey) {
  const SeparationParams p = read(
      "horizontal_well_clear_m: 80\nvertical_well_clear_m: 20\nhorizontal_nmac_m: 10\n"
      "vertical_nmac_m: 3\nrate_hz: 5\nrecord_all_encounters: true\n");
  EXPECT_DOUBLE_EQ(p.horizontal_well_clear_m, 80.0);
  EXPECT_DOUBLE_EQ(p.vertical_well_clear_m, 20.0);
  EXPECT_DOUBLE_EQ(p.horizontal_nmac_m, 10.0);
  EXPECT_DOUBLE_EQ(p.vertical_nmac_m, 3.0);
  EXPECT_DOUBLE_EQ(p.rate_hz, 5.0);
  EXPECT_TRUE(p.record_all_encounters);
}

TEST(SeparationConfig, RejectsNonPositiveThresholds) {
  EXPECT_THAT(input_error_message([] { read("horizontal_nmac_m: 0\n"); }),
              HasSubstr("s.yaml:1:20: horizontal_nmac_m"));
  EXPECT_THAT(input_error_message([] { read("vertical_well_clear_m: -5\n"); }), HasSubstr("vertical_well_clear_m"));
  EXPECT_THAT(input_error_message([] { read("rate_hz: 0\n"); }), HasSubstr("rate_hz"));
  EXPECT_THAT(input_error_message([] { read("horizontal_well_clear_m: fifty\n"); }),
              HasSubstr("expected a number"));
}

TEST(SeparationConfig, RejectsThresholdsInOtherUnitsOrWithoutOne) {
  EXPECT_THAT(input_error_message([] { read("horizontal_well_clear_ft: 164\n"); }),
              HasSubstr("s.yaml:1:27: horizontal_well_clear_ft: separation thresholds are in metres: use "
                        "'horizontal_well_clear_m'"));
  EXPECT_THAT(input_error_message([] { read("vertical_nmac: 4\n"); }), HasSubstr("use 'vertical_nmac_m'"));
  EXPECT_THAT(input_error_message([] { read("horizontal_nmac_km: 0.015\n"); }), HasSubstr("use 'horizontal_nmac_m'"));
  // Any other stray key is the caller's finish() to report.
  EXPECT_THAT(input_error_message([] { read("rate_Hz: 10\n"); }), HasSubstr("unknown key 'rate_Hz'"));
}

TEST(SeparationConfig, RejectsNmacLargerThanWellClear) {
  EXPECT_THAT(input_error_message([] { read("horizontal_nmac_m: 60\n"); }),
              HasSubstr("horizontal_nmac_m (60 m) must not exceed horizontal_well_clear_m (50 m)"));
  EXPECT_THAT(input_error_message([] { read("vertical_well_clear_m: 3\n"); }),
              HasSubstr("vertical_nmac_m (4.572 m) must not exceed vertical_well_clear_m (3 m)"));
}

}  // namespace
}  // namespace canyon::models::fleet
