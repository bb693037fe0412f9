#pragma once
/// Separation monitor for a fleet: closest approaches, loss of well clear (LoWC) and near
/// mid-air collisions (NMAC) between every pair of N vehicles, with a uniform hash grid as
/// broad phase so one update costs O(N) at bounded traffic density (docs/models/separation.md).
///
/// Inputs:     at each update, time t [s] (strictly increasing; the caller's fixed rate,
///             SeparationParams::rate_hz) and per vehicle its position [m] and velocity
///             [m/s] in local ENU, optionally an "active" flag (a parked or not yet launched
///             vehicle takes no part).
/// Outputs:    LoWC and NMAC events (pair i < j, start, end or ongoing, minimum horizontal,
///             vertical and 3-D separation), their counts and total durations; per-pair
///             encounters with their closest approach; the fleet minimum separation and each
///             vehicle's minimum separation to any other.
/// State:      the pairs now within the tracking radius (active encounters) with their
///             running closest approach and open events; the event and encounter records.
/// Parameters: SeparationParams (thresholds in metres; read from a config map by
///             read_separation_params in separation_config.hpp).
///
/// Definitions (all horizontal separations are in the ENU x-y plane, vertical is |dz|):
/// - A pair is *close* at an update when its horizontal separation is below the tracking
///   radius = horizontal_well_clear_m (the largest threshold). A maximal run of consecutive
///   updates at which a pair is close is one *encounter*.
/// - LoWC at an update: horizontal < horizontal_well_clear_m AND vertical <
///   vertical_well_clear_m; NMAC likewise with horizontal_nmac_m, vertical_nmac_m. An event
///   starts at the first update where its condition holds and ends at the first update where
///   it no longer does (or the pair is no longer close / a vehicle is inactive); its
///   duration is end - start, or last update - start while it is ongoing. Event minima are
///   over the event's updates.
/// - Closest approach of an encounter: the minimum 3-D distance over [t_prev, t] of every
///   update at which the pair is close, reconstructed from that update's positions and
///   velocities as straight-line motion (exact for straight lines; t_prev is the previous
///   update, the first update has no look-back). Its horizontal and vertical parts and time
///   are those of that moment.
///
/// Defaults (docs/models/separation.md, "Thresholds"): NMAC = the small-UAS NMAC (sNMAC)
/// of Weinert, Alvarez, Owen, Zintak, "A Quantitatively Derived NMAC Analog for Smaller
/// Unmanned Aircraft Systems Based on Unmitigated Collision Risk", MIT Lincoln Laboratory
/// 2020, doi:10.5281/zenodo.3727764: 50 ft (15.24 m) horizontal, 15 ft (4.572 m) vertical.
/// Well clear = 50 m horizontal, 15 m vertical: an ENGINEERING CHOICE for small multicopters
/// among buildings, not a standard. ASTM F3442/F3442M-20's 2000 ft / 250 ft is sUAS vs
/// manned aircraft and would flag most pairs of a city fleet; small-UAS separation studies
/// find lateral separations well under 100 m adequate (Kallinen & McFadyen, Risk Analysis
/// 2021, doi:10.1111/risa.13809).
///
/// After the first updates have sized the buffers (or after reserve()), update() does not
/// allocate unless the number of simultaneously close pairs, of events or of recorded
/// encounters exceeds what was reserved. Non-finite positions or velocities make a vehicle
/// inactive for that update and are counted (non_finite_samples), not thrown.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "canyon/core/frames.hpp"

namespace canyon::models::fleet {

struct SeparationParams {
  double horizontal_well_clear_m = 50.0;  ///< ENGINEERING CHOICE (header comment)
  double vertical_well_clear_m = 15.0;    ///< ENGINEERING CHOICE (header comment)
  double horizontal_nmac_m = 15.24;       ///< sNMAC, 50 ft (Weinert et al. 2020)
  double vertical_nmac_m = 4.572;         ///< sNMAC, 15 ft (Weinert et al. 2020)
  /// Rate at which the caller updates the monitor [Hz]; the monitor itself only uses the
  /// times it is given (the look-back of the closest approach is the actual interval).
  double rate_hz = 10.0;
  /// Keep every finished encounter (memory grows with the number of distinct pairs that
  /// ever came close); when false only those that had a LoWC are kept.
  bool record_all_encounters = false;
};

/// Throws canyon::InputError naming `where` and the field: a threshold or the rate not
/// positive and finite, an NMAC threshold above the matching well-clear threshold.
void check_separation_params(const SeparationParams& p, const std::string& where);

enum class SeparationEventKind : std::uint8_t { kLossOfWellClear, kNmac };

/// "lowc" / "nmac" (for logs and summaries).
const char* to_string(SeparationEventKind kind);

struct ClosestApproach {
  double distance_m = std::numeric_limits<double>::infinity();  ///< 3-D
  double horizontal_m = std::numeric_limits<double>::infinity();
  double vertical_m = std::numeric_limits<double>::infinity();
  double time_s = 0.0;
};

/// One stay of a pair within the tracking radius.
struct Encounter {
  std::uint32_t vehicle_a = 0;  ///< a < b, indices into the update's arrays
  std::uint32_t vehicle_b = 0;
  double start_s = 0.0;            ///< first close update
  std::optional<double> end_s;     ///< first update no longer close; empty while ongoing
  ClosestApproach closest;
  bool had_loss_of_well_clear = false;
};

struct SeparationEvent {
  SeparationEventKind kind = SeparationEventKind::kLossOfWellClear;
  std::uint32_t vehicle_a = 0;  ///< a < b
  std::uint32_t vehicle_b = 0;
  double start_s = 0.0;
  std::optional<double> end_s;  ///< empty while ongoing
  double min_horizontal_m = std::numeric_limits<double>::infinity();
  double min_vertical_m = std::numeric_limits<double>::infinity();
  double min_distance_m = std::numeric_limits<double>::infinity();  ///< 3-D
};

/// The closest approach of the whole fleet so far and the pair it belongs to.
struct FleetMinimum {
  std::uint32_t vehicle_a = 0;
  std::uint32_t vehicle_b = 0;
  ClosestApproach closest;
};

class SeparationMonitor {
 public:
  /// Checks `params` (check_separation_params, where = "separation"). `vehicle_count` is
  /// fixed for the monitor's life; every update passes that many vehicles.
  SeparationMonitor(const SeparationParams& params, std::size_t vehicle_count);

  /// Pre-sizes the active-pair table, the event list and the encounter list.
  void reserve(std::size_t close_pairs, std::size_t events, std::size_t encounters);

  /// One sample of the fleet at `time_s`. `positions_enu_m` and `velocities_enu_mps` have
  /// vehicle_count() entries; `active` is empty (all active) or has vehicle_count() entries
  /// (non-zero = active). Throws InternalError on a size mismatch or a time not after the
  /// previous update's.
  void update(double time_s, std::span<const Vec3> positions_enu_m,
              std::span<const Vec3> velocities_enu_mps,
              std::span<const std::uint8_t> active = {});

  // --- Events -----------------------------------------------------------------------
  /// Every event so far, in order of start (within one update in the sweep's order,
  /// deterministic for the same inputs).
  std::span<const SeparationEvent> events() const { return events_; }
  std::size_t event_count(SeparationEventKind kind) const;
  /// Sum of event durations [s]; ongoing events count up to the last update.
  double total_duration_s(SeparationEventKind kind) const;
  /// Duration of one event [s] (ongoing: up to the last update).
  double duration_s(const SeparationEvent& e) const;

  // --- Encounters and minima ----------------------------------------------------------
  /// Pairs close at the last update, with their running closest approach (end_s empty).
  std::span<const Encounter> active_encounters() const { return active_; }
  /// Finished encounters that had a LoWC (all of them with record_all_encounters), in
  /// order of ending.
  std::span<const Encounter> finished_encounters() const { return finished_; }
  /// Encounters started so far (recorded or not).
  std::uint64_t encounter_count() const { return encounter_count_; }
  /// Smallest closest approach of any pair so far; empty if no pair was ever close.
  const std::optional<FleetMinimum>& fleet_minimum() const { return fleet_minimum_; }
  /// Per vehicle, the smallest closest-approach distance [m] to any other vehicle so far;
  /// +infinity for a vehicle never within the tracking radius of another.
  std::span<const double> vehicle_min_separation_m() const { return vehicle_min_m_; }

  // --- Bookkeeping ------------------------------------------------------------------
  std::size_t vehicle_count() const { return vehicle_count_; }
  const SeparationParams& params() const { return params_; }
  std::uint64_t updates() const { return updates_; }
  std::optional<double> last_time_s() const { return last_time_s_; }
  /// Vehicle samples skipped for non-finite position or velocity.
  std::uint64_t non_finite_samples() const { return non_finite_samples_; }
  /// Candidate pairs the broad phase handed to the exact test in the last update.
  std::uint64_t last_candidate_pairs() const { return last_candidate_pairs_; }

 private:
  struct PairState {
    std::uint64_t stamp = 0;  ///< update number at which the pair was last close
    std::int64_t open_lowc = -1;  ///< index into events_, -1 when none open
    std::int64_t open_nmac = -1;
  };

  /// A vehicle in the broad phase's bucket order, with what the pair test reads.
  struct SortedVehicle {
    std::int64_t cell_x = 0;
    std::int64_t cell_y = 0;
    Vec3 position = Vec3::Zero();
    Vec3 velocity = Vec3::Zero();
    std::uint32_t index = 0;
  };

  void build_grid(std::span<const Vec3> positions, std::span<const Vec3> velocities);
  void visit_pair(std::uint32_t i, std::uint32_t j, const Vec3& r, double horizontal_sq,
                  const Vec3& relative_velocity, double time_s, double look_back_s);
  void update_event(std::int64_t& open, SeparationEventKind kind, bool violated, std::uint32_t i,
                    std::uint32_t j, double horizontal_m, double vertical_m, double distance_m,
                    double time_s);
  void end_stale_encounters(double time_s);
  std::size_t find_or_add_pair(std::uint32_t i, std::uint32_t j, double time_s);
  void rebuild_pair_table(std::size_t min_capacity);
  std::size_t bucket_of(std::int64_t cx, std::int64_t cy) const;

  SeparationParams params_;
  std::size_t vehicle_count_;
  double cell_m_;
  double tracking_radius_sq_m2_;

  // Broad phase: vehicles sorted by hash bucket (counting sort), rebuilt every update.
  std::vector<std::int64_t> cell_x_, cell_y_;
  std::vector<std::uint32_t> bucket_of_vehicle_;
  std::vector<std::uint32_t> bucket_start_;  ///< size buckets + 1
  std::vector<std::uint32_t> bucket_fill_;
  std::vector<SortedVehicle> sorted_;
  std::vector<std::uint8_t> active_now_;
  std::size_t bucket_mask_ = 0;
  std::size_t grid_count_ = 0;  ///< active vehicles in sorted_

  // Active encounters (parallel arrays) and an open-addressing table pair key -> index.
  std::vector<Encounter> active_;
  std::vector<PairState> active_state_;
  static constexpr std::uint64_t kEmptyKey = ~std::uint64_t{0};
  struct TableSlot {
    std::uint64_t key = kEmptyKey;  ///< (a << 32) | b
    std::uint32_t index = 0;        ///< into active_
  };
  std::vector<TableSlot> table_;
  std::size_t table_mask_ = 0;

  std::vector<SeparationEvent> events_;
  std::vector<Encounter> finished_;
  std::vector<double> vehicle_min_m_;
  std::optional<FleetMinimum> fleet_minimum_;

  std::uint64_t updates_ = 0;
  std::uint64_t encounter_count_ = 0;
  std::uint64_t non_finite_samples_ = 0;
  std::uint64_t last_candidate_pairs_ = 0;
  std::optional<double> last_time_s_;
};

}  // namespace canyon::models::fleet
