#include "canyon/models/fleet/separation.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include <fmt/format.h>

#include "canyon/core/error.hpp"

namespace canyon::models::fleet {

namespace {

std::uint64_t pair_key(std::uint32_t i, std::uint32_t j) {
  return (static_cast<std::uint64_t>(i) << 32) | j;
}

std::uint64_t mix(std::uint64_t k) {
  // splitmix64 finaliser: spreads neighbouring cells and pair keys over the table.
  k ^= k >> 30;
  k *= 0xBF58476D1CE4E5B9ull;
  k ^= k >> 27;
  k *= 0x94D049BB133111EBull;
  k ^= k >> 31;
  return k;
}

bool finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

void check_positive(double value, const char* field, const std::string& where) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw InputError(fmt::format("{}: {} must be positive and finite, got {}", where, field, value));
  }
}

}  // namespace

void check_separation_params(const SeparationParams& p, const std::string& where) {
  check_positive(p.horizontal_well_clear_m, "horizontal_well_clear_m", where);
  check_positive(p.vertical_well_clear_m, "vertical_well_clear_m", where);
  check_positive(p.horizontal_nmac_m, "horizontal_nmac_m", where);
  check_positive(p.vertical_nmac_m, "vertical_nmac_m", where);
  check_positive(p.rate_hz, "rate_hz", where);
  if (p.horizontal_nmac_m > p.horizontal_well_clear_m) {
    throw InputError(fmt::format("{}: horizontal_nmac_m ({} m) must not exceed horizontal_well_clear_m ({} m)",
                                 where, p.horizontal_nmac_m, p.horizontal_well_clear_m));
  }
  if (p.vertical_nmac_m > p.vertical_well_clear_m) {
    throw InputError(fmt::format("{}: vertical_nmac_m ({} m) must not exceed vertical_well_clear_m ({} m)", where,
                                 p.vertical_nmac_m, p.vertical_well_clear_m));
  }
}

const char* to_string(SeparationEventKind kind) {
  return kind == SeparationEventKind::kNmac ? "nmac" : "lowc";
}

SeparationMonitor::SeparationMonitor(const SeparationParams& params, std::size_t vehicle_count)
    : params_(params), vehicle_count_(vehicle_count) {
  check_separation_params(params_, "separation");
  if (vehicle_count_ > std::numeric_limits<std::uint32_t>::max() / 2) {
    throw InputError(fmt::format("separation: {} vehicles is too many", vehicle_count_));
  }
  // The tracking radius is the largest threshold (NMAC <= well clear is checked), and a
  // cell at least that wide means every close pair sits in neighbouring cells.
  cell_m_ = params_.horizontal_well_clear_m;
  tracking_radius_sq_m2_ = params_.horizontal_well_clear_m * params_.horizontal_well_clear_m;

  const std::size_t n = vehicle_count_;
  cell_x_.resize(n);
  cell_y_.resize(n);
  bucket_of_vehicle_.resize(n);
  sorted_.resize(n);
  active_now_.resize(n);
  const std::size_t buckets = std::bit_ceil(std::max<std::size_t>(16, 2 * n));
  bucket_mask_ = buckets - 1;
  bucket_start_.resize(buckets + 1);
  bucket_fill_.resize(buckets);
  vehicle_min_m_.assign(n, std::numeric_limits<double>::infinity());
  // Bounded density: a few close pairs per vehicle; events and encounters are the output.
  reserve(n + 16, 256, params_.record_all_encounters ? n + 16 : 256);
}

void SeparationMonitor::reserve(std::size_t close_pairs, std::size_t events, std::size_t encounters) {
  active_.reserve(close_pairs);
  active_state_.reserve(close_pairs);
  events_.reserve(events);
  finished_.reserve(encounters);
  rebuild_pair_table(close_pairs);
}

std::size_t SeparationMonitor::bucket_of(std::int64_t cx, std::int64_t cy) const {
  const std::uint64_t k = static_cast<std::uint64_t>(cx) * 0x9E3779B97F4A7C15ull ^
                          static_cast<std::uint64_t>(cy) * 0xC2B2AE3D27D4EB4Full;
  return static_cast<std::size_t>(mix(k)) & bucket_mask_;
}

void SeparationMonitor::build_grid(std::span<const Vec3> positions, std::span<const Vec3> velocities) {
  std::fill(bucket_start_.begin(), bucket_start_.end(), 0u);
  for (std::size_t i = 0; i < vehicle_count_; ++i) {
    if (!active_now_[i]) continue;
    cell_x_[i] = static_cast<std::int64_t>(std::floor(positions[i].x() / cell_m_));
    cell_y_[i] = static_cast<std::int64_t>(std::floor(positions[i].y() / cell_m_));
    const auto b = static_cast<std::uint32_t>(bucket_of(cell_x_[i], cell_y_[i]));
    bucket_of_vehicle_[i] = b;
    ++bucket_start_[b + 1];
  }
  for (std::size_t b = 1; b < bucket_start_.size(); ++b) bucket_start_[b] += bucket_start_[b - 1];
  std::copy(bucket_start_.begin(), bucket_start_.end() - 1, bucket_fill_.begin());
  // A stable counting sort (ascending vehicle index within each bucket), with each
  // vehicle's cell, position and velocity copied next to it so a bucket is read in order.
  for (std::size_t i = 0; i < vehicle_count_; ++i) {
    if (!active_now_[i]) continue;
    const std::uint32_t s = bucket_fill_[bucket_of_vehicle_[i]]++;
    sorted_[s] = SortedVehicle{cell_x_[i], cell_y_[i], positions[i], velocities[i], static_cast<std::uint32_t>(i)};
  }
  grid_count_ = bucket_start_.back();
}

void SeparationMonitor::rebuild_pair_table(std::size_t min_capacity) {
  const std::size_t want = std::bit_ceil(std::max<std::size_t>({16, 2 * min_capacity, 2 * active_.size()}));
  if (want > table_.size()) table_.resize(want);
  table_mask_ = table_.size() - 1;
  std::fill(table_.begin(), table_.end(), TableSlot{});
  for (std::size_t k = 0; k < active_.size(); ++k) {
    const std::uint64_t key = pair_key(active_[k].vehicle_a, active_[k].vehicle_b);
    std::size_t slot = static_cast<std::size_t>(mix(key)) & table_mask_;
    while (table_[slot].key != kEmptyKey) slot = (slot + 1) & table_mask_;
    table_[slot] = TableSlot{key, static_cast<std::uint32_t>(k)};
  }
}

std::size_t SeparationMonitor::find_or_add_pair(std::uint32_t i, std::uint32_t j, double time_s) {
  const std::uint64_t key = pair_key(i, j);
  std::size_t slot = static_cast<std::size_t>(mix(key)) & table_mask_;
  while (table_[slot].key != kEmptyKey) {
    if (table_[slot].key == key) return table_[slot].index;
    slot = (slot + 1) & table_mask_;
  }
  // A new encounter. Keep the table at most half full.
  const std::size_t index = active_.size();
  Encounter e;
  e.vehicle_a = i;
  e.vehicle_b = j;
  e.start_s = time_s;
  active_.push_back(e);
  active_state_.push_back(PairState{});
  ++encounter_count_;
  if (2 * active_.size() > table_.size()) {
    rebuild_pair_table(active_.size());
  } else {
    table_[slot] = TableSlot{key, static_cast<std::uint32_t>(index)};
  }
  return index;
}

void SeparationMonitor::update_event(std::int64_t& open, SeparationEventKind kind, bool violated, std::uint32_t i,
                                     std::uint32_t j, double horizontal_m, double vertical_m, double distance_m,
                                     double time_s) {
  if (violated) {
    if (open < 0) {
      SeparationEvent e;
      e.kind = kind;
      e.vehicle_a = i;
      e.vehicle_b = j;
      e.start_s = time_s;
      open = static_cast<std::int64_t>(events_.size());
      events_.push_back(e);
    }
    SeparationEvent& e = events_[static_cast<std::size_t>(open)];
    e.min_horizontal_m = std::min(e.min_horizontal_m, horizontal_m);
    e.min_vertical_m = std::min(e.min_vertical_m, vertical_m);
    e.min_distance_m = std::min(e.min_distance_m, distance_m);
  } else if (open >= 0) {
    events_[static_cast<std::size_t>(open)].end_s = time_s;
    open = -1;
  }
}

void SeparationMonitor::visit_pair(std::uint32_t i, std::uint32_t j, const Vec3& r, double horizontal_sq,
                                   const Vec3& w, double time_s, double look_back_s) {
  const std::size_t k = find_or_add_pair(i, j, time_s);
  Encounter& enc = active_[k];
  PairState& st = active_state_[k];
  st.stamp = updates_;

  // Closest approach over [t - look_back, t] for straight-line relative motion r + w tau.
  double tau = 0.0;
  const double ww = w.dot(w);
  if (ww > 0.0 && look_back_s > 0.0) tau = std::clamp(-r.dot(w) / ww, -look_back_s, 0.0);
  const Vec3 d = r + w * tau;
  const double distance = d.norm();
  if (distance < enc.closest.distance_m) {
    enc.closest.distance_m = distance;
    enc.closest.horizontal_m = std::sqrt(d.x() * d.x() + d.y() * d.y());
    enc.closest.vertical_m = std::abs(d.z());
    enc.closest.time_s = time_s + tau;
    vehicle_min_m_[i] = std::min(vehicle_min_m_[i], distance);
    vehicle_min_m_[j] = std::min(vehicle_min_m_[j], distance);
    if (!fleet_minimum_ || distance < fleet_minimum_->closest.distance_m) {
      fleet_minimum_ = FleetMinimum{i, j, enc.closest};
    }
  }

  // Events are judged at the sample itself.
  const double horizontal = std::sqrt(horizontal_sq);
  const double vertical = std::abs(r.z());
  const double sample_distance = std::sqrt(horizontal_sq + r.z() * r.z());
  const bool lowc = horizontal < params_.horizontal_well_clear_m && vertical < params_.vertical_well_clear_m;
  const bool nmac = horizontal < params_.horizontal_nmac_m && vertical < params_.vertical_nmac_m;
  if (lowc) enc.had_loss_of_well_clear = true;
  update_event(st.open_lowc, SeparationEventKind::kLossOfWellClear, lowc, i, j, horizontal, vertical,
               sample_distance, time_s);
  update_event(st.open_nmac, SeparationEventKind::kNmac, nmac, i, j, horizontal, vertical, sample_distance,
               time_s);
}

void SeparationMonitor::end_stale_encounters(double time_s) {
  std::size_t kept = 0;
  bool removed = false;
  for (std::size_t k = 0; k < active_.size(); ++k) {
    PairState& st = active_state_[k];
    if (st.stamp == updates_) {
      if (kept != k) {
        active_[kept] = active_[k];
        active_state_[kept] = st;
      }
      ++kept;
      continue;
    }
    removed = true;
    if (st.open_lowc >= 0) events_[static_cast<std::size_t>(st.open_lowc)].end_s = time_s;
    if (st.open_nmac >= 0) events_[static_cast<std::size_t>(st.open_nmac)].end_s = time_s;
    Encounter& e = active_[k];
    e.end_s = time_s;
    if (e.had_loss_of_well_clear || params_.record_all_encounters) finished_.push_back(e);
  }
  active_.resize(kept);
  active_state_.resize(kept);
  if (removed) rebuild_pair_table(0);
}

void SeparationMonitor::update(double time_s, std::span<const Vec3> positions_enu_m,
                               std::span<const Vec3> velocities_enu_mps, std::span<const std::uint8_t> active) {
  if (positions_enu_m.size() != vehicle_count_ || velocities_enu_mps.size() != vehicle_count_ ||
      (!active.empty() && active.size() != vehicle_count_)) {
    throw InternalError(fmt::format("SeparationMonitor::update: {} vehicles expected, got {} positions, {} "
                                    "velocities, {} active flags",
                                    vehicle_count_, positions_enu_m.size(), velocities_enu_mps.size(),
                                    active.size()));
  }
  if (!std::isfinite(time_s) || (last_time_s_ && !(time_s > *last_time_s_))) {
    throw InternalError(fmt::format("SeparationMonitor::update: time {} s is not after the previous update ({} s)",
                                    time_s, last_time_s_.value_or(-1.0)));
  }
  const double look_back_s = last_time_s_ ? time_s - *last_time_s_ : 0.0;
  ++updates_;

  for (std::size_t i = 0; i < vehicle_count_; ++i) {
    const bool wanted = active.empty() || active[i] != 0;
    const bool ok = finite(positions_enu_m[i]) && finite(velocities_enu_mps[i]);
    if (wanted && !ok) ++non_finite_samples_;
    active_now_[i] = (wanted && ok) ? 1 : 0;
  }
  build_grid(positions_enu_m, velocities_enu_mps);

  // Half neighbourhood: each vehicle meets the later vehicles of its own cell and all
  // vehicles of four forward cells; the other four neighbours see it from their side, so
  // every pair within one cell of each other is tested exactly once.
  static constexpr std::int64_t kForward[4][2] = {{1, -1}, {1, 0}, {1, 1}, {0, 1}};
  std::uint64_t candidates = 0;
  auto test = [&](const SortedVehicle& p, const SortedVehicle& q) {
    ++candidates;
    const bool p_first = p.index < q.index;
    const SortedVehicle& a = p_first ? p : q;
    const SortedVehicle& b = p_first ? q : p;
    const Vec3 r = b.position - a.position;
    const double horizontal_sq = r.x() * r.x() + r.y() * r.y();
    if (horizontal_sq >= tracking_radius_sq_m2_) return;
    visit_pair(a.index, b.index, r, horizontal_sq, b.velocity - a.velocity, time_s, look_back_s);
  };
  for (std::uint32_t s = 0; s < grid_count_; ++s) {
    const SortedVehicle& p = sorted_[s];
    // Own cell: the vehicles after this one in its bucket (buckets hold whole cells).
    const std::uint32_t own_end = bucket_start_[bucket_of(p.cell_x, p.cell_y) + 1];
    for (std::uint32_t u = s + 1; u < own_end; ++u) {
      const SortedVehicle& q = sorted_[u];
      if (q.cell_x == p.cell_x && q.cell_y == p.cell_y) test(p, q);
    }
    for (const auto& f : kForward) {
      const std::int64_t cx = p.cell_x + f[0];
      const std::int64_t cy = p.cell_y + f[1];
      const std::size_t b = bucket_of(cx, cy);
      // Only vehicles really in that cell: cells whose hashes collide share a bucket.
      for (std::uint32_t u = bucket_start_[b]; u < bucket_start_[b + 1]; ++u) {
        const SortedVehicle& q = sorted_[u];
        if (q.cell_x == cx && q.cell_y == cy) test(p, q);
      }
    }
  }
  last_candidate_pairs_ = candidates;
  end_stale_encounters(time_s);
  last_time_s_ = time_s;
}

std::size_t SeparationMonitor::event_count(SeparationEventKind kind) const {
  return static_cast<std::size_t>(
      std::count_if(events_.begin(), events_.end(), [kind](const SeparationEvent& e) { return e.kind == kind; }));
}

double SeparationMonitor::duration_s(const SeparationEvent& e) const {
  if (e.end_s) return *e.end_s - e.start_s;
  return last_time_s_.value_or(e.start_s) - e.start_s;
}

double SeparationMonitor::total_duration_s(SeparationEventKind kind) const {
  double sum = 0.0;
  for (const SeparationEvent& e : events_) {
    if (e.kind == kind) sum += duration_s(e);
  }
  return sum;
}

}  // namespace canyon::models::fleet
