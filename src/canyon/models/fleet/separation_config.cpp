#include "canyon/models/fleet/separation_config.hpp"

#include <array>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "canyon/core/error.hpp"

namespace canyon::models::fleet {

namespace {

constexpr std::array<std::string_view, 4> kThresholdStems = {"horizontal_well_clear", "vertical_well_clear",
                                                             "horizontal_nmac", "vertical_nmac"};
/// Suffixes that mean "a length, but not in metres" (or no unit at all).
constexpr std::array<std::string_view, 7> kWrongUnitSuffixes = {"", "_ft", "_feet", "_km", "_nmi", "_mi", "_cm"};

void reject_wrong_units(config::MapReader& r) {
  for (std::string_view stem : kThresholdStems) {
    for (std::string_view suffix : kWrongUnitSuffixes) {
      const std::string key = fmt::format("{}{}", stem, suffix);
      if (!r.has(key)) continue;
      const config::Node& node = r.node(key);
      throw InputError(node.location(),
                       fmt::format("separation thresholds are in metres: use '{}_m' (convert the value; "
                                   "1 ft = 0.3048 m)",
                                   stem));
    }
  }
}

}  // namespace

SeparationParams read_separation_params(config::MapReader& r) {
  reject_wrong_units(r);
  const config::Range positive{.min = 0.0, .min_exclusive = true};
  SeparationParams p;
  p.horizontal_well_clear_m = r.optional<double>("horizontal_well_clear_m", p.horizontal_well_clear_m, positive);
  p.vertical_well_clear_m = r.optional<double>("vertical_well_clear_m", p.vertical_well_clear_m, positive);
  p.horizontal_nmac_m = r.optional<double>("horizontal_nmac_m", p.horizontal_nmac_m, positive);
  p.vertical_nmac_m = r.optional<double>("vertical_nmac_m", p.vertical_nmac_m, positive);
  p.rate_hz = r.optional<double>("rate_hz", p.rate_hz, {.min = 0.0, .max = 1000.0, .min_exclusive = true});
  p.record_all_encounters = r.optional<bool>("record_all_encounters", p.record_all_encounters);
  if (p.horizontal_nmac_m > p.horizontal_well_clear_m) {
    throw InputError(r.location(), fmt::format("horizontal_nmac_m ({} m) must not exceed horizontal_well_clear_m ({} m)",
                                               p.horizontal_nmac_m, p.horizontal_well_clear_m));
  }
  if (p.vertical_nmac_m > p.vertical_well_clear_m) {
    throw InputError(r.location(), fmt::format("vertical_nmac_m ({} m) must not exceed vertical_well_clear_m ({} m)",
                                               p.vertical_nmac_m, p.vertical_well_clear_m));
  }
  return p;
}

}  // namespace canyon::models::fleet
