#pragma once
/// Reads SeparationParams from a config map (a scenario's `separation:` section, say):
///
///   horizontal_well_clear_m: 50     # > 0
///   vertical_well_clear_m: 15       # > 0
///   horizontal_nmac_m: 15.24        # > 0, <= horizontal_well_clear_m
///   vertical_nmac_m: 4.572          # > 0, <= vertical_well_clear_m
///   rate_hz: 10                     # > 0, <= 1000
///   record_all_encounters: false
///
/// Every key is optional (defaults: separation.hpp). Thresholds are metres and the unit is
/// part of the key: a threshold given in another unit (`horizontal_nmac_ft`, `..._km`,
/// `..._nmi`) or without one (`horizontal_nmac`) is an InputError naming the key to use;
/// other unknown keys are left to the caller's MapReader::finish(). Throws InputError with
/// file, line and key for non-positive or non-numeric values and for an NMAC threshold
/// above its well-clear threshold.

#include "canyon/config/config_tree.hpp"
#include "canyon/models/fleet/separation.hpp"

namespace canyon::models::fleet {

SeparationParams read_separation_params(config::MapReader& reader);

}  // namespace canyon::models::fleet
