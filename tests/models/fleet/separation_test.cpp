#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include "../../support/heap_counter.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/random.hpp"
#include "canyon/models/fleet/separation.hpp"

namespace canyon::models::fleet {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------
// Oracle: every pair every update (O(N^2)), written from the definitions in separation.hpp
// with ordered maps and no grid, so it shares no code with the monitor.
class BruteForceSeparation {
 public:
  struct Event {
    SeparationEventKind kind;
    std::uint32_t a, b;
    double start_s;
    std::optional<double> end_s;
    double min_h = kInf, min_v = kInf, min_d = kInf;
  };
  struct Pair {
    double start_s = 0.0;
    std::optional<double> end_s;
    ClosestApproach closest;
    bool had_lowc = false;
    int open_lowc = -1, open_nmac = -1;
  };

  BruteForceSeparation(const SeparationParams& p, std::size_t n) : vehicle_min_(n, kInf), p_(p) {}

  void update(double t, const std::vector<Vec3>& pos, const std::vector<Vec3>& vel,
              const std::vector<std::uint8_t>& active) {
    const double look_back = last_t_ ? t - *last_t_ : 0.0;
    std::map<std::pair<std::uint32_t, std::uint32_t>, bool> seen;
    const std::size_t n = pos.size();
    auto usable = [&](std::size_t i) {
      return (active.empty() || active[i]) && std::isfinite(pos[i].sum()) && std::isfinite(vel[i].sum());
    };
    for (std::uint32_t i = 0; i < n; ++i) {
      for (std::uint32_t j = i + 1; j < n; ++j) {
        if (!usable(i) || !usable(j)) continue;
        const double dx = pos[j].x() - pos[i].x(), dy = pos[j].y() - pos[i].y(), dz = pos[j].z() - pos[i].z();
        const double h = std::sqrt(dx * dx + dy * dy);
        if (h >= p_.horizontal_well_clear_m) continue;
        const auto key = std::make_pair(i, j);
        seen[key] = true;
        auto it = active_.find(key);
        if (it == active_.end()) {
          it = active_.emplace(key, Pair{}).first;
          it->second.start_s = t;
        }
        Pair& pr = it->second;
        // Closest approach over [t - look_back, t]: minimise |r + w tau|^2, a parabola in tau.
        const double wx = vel[j].x() - vel[i].x(), wy = vel[j].y() - vel[i].y(), wz = vel[j].z() - vel[i].z();
        const double a = wx * wx + wy * wy + wz * wz;
        const double bq = dx * wx + dy * wy + dz * wz;
        double tau = 0.0;
        if (a > 0.0 && look_back > 0.0) tau = std::min(0.0, std::max(-look_back, -bq / a));
        const double cx = dx + wx * tau, cy = dy + wy * tau, cz = dz + wz * tau;
        const double d = std::sqrt(cx * cx + cy * cy + cz * cz);
        if (d < pr.closest.distance_m) {
          pr.closest = {d, std::sqrt(cx * cx + cy * cy), std::abs(cz), t + tau};
          vehicle_min_[i] = std::min(vehicle_min_[i], d);
          vehicle_min_[j] = std::min(vehicle_min_[j], d);
          if (!fleet_min_ || d < fleet_min_->closest.distance_m) fleet_min_ = FleetMinimum{i, j, pr.closest};
        }
        const double v = std::abs(dz);
        const double sd = std::sqrt(dx * dx + dy * dy + dz * dz);
        const bool lowc = h < p_.horizontal_well_clear_m && v < p_.vertical_well_clear_m;
        const bool nmac = h < p_.horizontal_nmac_m && v < p_.vertical_nmac_m;
        pr.had_lowc = pr.had_lowc || lowc;
        step_event(pr.open_lowc, SeparationEventKind::kLossOfWellClear, lowc, i, j, t, h, v, sd);
        step_event(pr.open_nmac, SeparationEventKind::kNmac, nmac, i, j, t, h, v, sd);
      }
    }
    for (auto it = active_.begin(); it != active_.end();) {
      if (seen.count(it->first)) {
        ++it;
        continue;
      }
      Pair& pr = it->second;
      if (pr.open_lowc >= 0) events_[pr.open_lowc].end_s = t;
      if (pr.open_nmac >= 0) events_[pr.open_nmac].end_s = t;
      pr.end_s = t;
      finished_.emplace_back(it->first, pr);
      it = active_.erase(it);
    }
    last_t_ = t;
  }

  std::vector<Event> events_;
  std::map<std::pair<std::uint32_t, std::uint32_t>, Pair> active_;
  std::vector<std::pair<std::pair<std::uint32_t, std::uint32_t>, Pair>> finished_;
  std::vector<double> vehicle_min_;
  std::optional<FleetMinimum> fleet_min_;

 private:
  void step_event(int& open, SeparationEventKind kind, bool on, std::uint32_t i, std::uint32_t j, double t,
                  double h, double v, double d) {
    if (on) {
      if (open < 0) {
        open = static_cast<int>(events_.size());
        events_.push_back(Event{kind, i, j, t, std::nullopt});
      }
      Event& e = events_[open];
      e.min_h = std::min(e.min_h, h);
      e.min_v = std::min(e.min_v, v);
      e.min_d = std::min(e.min_d, d);
    } else if (open >= 0) {
      events_[open].end_s = t;
      open = -1;
    }
  }

  SeparationParams p_;
  std::optional<double> last_t_;
};

// A seeded random fleet in a square, some climbing, all turning slowly, bouncing off the
// square's walls; a few vehicles switch off and on, one reports NaN for a while.
struct RandomFleet {
  RandomFleet(std::uint64_t seed, std::size_t n, double half_m) : rng(seed), half(half_m), pos(n), vel(n) {
    for (std::size_t i = 0; i < n; ++i) {
      pos[i] = Vec3((2 * uniform01(rng) - 1) * half, (2 * uniform01(rng) - 1) * half, 20 + 40 * uniform01(rng));
      const double heading = 2 * M_PI * uniform01(rng);
      const double speed = 3 + 12 * uniform01(rng);
      vel[i] = Vec3(speed * std::cos(heading), speed * std::sin(heading), (2 * uniform01(rng) - 1) * 2);
    }
    active.assign(n, 1);
  }
  void step(double dt, std::size_t k) {
    for (std::size_t i = 0; i < pos.size(); ++i) {
      const double turn = 0.05 * (2 * uniform01(rng) - 1);
      const Vec3 v = vel[i];
      vel[i].x() = v.x() * std::cos(turn) - v.y() * std::sin(turn);
      vel[i].y() = v.x() * std::sin(turn) + v.y() * std::cos(turn);
      pos[i] += vel[i] * dt;
      for (int a = 0; a < 2; ++a) {
        if (std::abs(pos[i][a]) > half) vel[i][a] = -vel[i][a];
      }
      if (pos[i].z() < 5 || pos[i].z() > 80) vel[i].z() = -vel[i].z();
    }
    // Vehicle 3 parks for a while, vehicle 5 reports NaN for a while.
    if (pos.size() > 5) {
      active[3] = (k % 200) < 150 ? 1 : 0;
      sampled = pos;
      if (k % 170 > 160) sampled[5].x() = std::numeric_limits<double>::quiet_NaN();
    } else {
      sampled = pos;
    }
  }
  RandomEngine rng;
  double half;
  std::vector<Vec3> pos, vel, sampled;
  std::vector<std::uint8_t> active;
};

using EventKey = std::tuple<int, std::uint32_t, std::uint32_t, double>;

EventKey key_of(SeparationEventKind k, std::uint32_t a, std::uint32_t b, double start) {
  return {static_cast<int>(k), a, b, start};
}

void expect_same_as_oracle(const SeparationMonitor& m, const BruteForceSeparation& o) {
  // Events: the same set (order within one update may differ), field by field.
  ASSERT_EQ(m.events().size(), o.events_.size());
  std::map<EventKey, BruteForceSeparation::Event> expected;
  for (const auto& e : o.events_) expected.emplace(key_of(e.kind, e.a, e.b, e.start_s), e);
  for (const SeparationEvent& e : m.events()) {
    const auto it = expected.find(key_of(e.kind, e.vehicle_a, e.vehicle_b, e.start_s));
    ASSERT_NE(it, expected.end()) << "unexpected event " << e.vehicle_a << "-" << e.vehicle_b << " at " << e.start_s;
    EXPECT_EQ(e.end_s, it->second.end_s);
    EXPECT_DOUBLE_EQ(e.min_horizontal_m, it->second.min_h);
    EXPECT_DOUBLE_EQ(e.min_vertical_m, it->second.min_v);
    EXPECT_DOUBLE_EQ(e.min_distance_m, it->second.min_d);
  }
  // Encounters: active and finished, with their closest approaches.
  ASSERT_EQ(m.active_encounters().size(), o.active_.size());
  for (const Encounter& e : m.active_encounters()) {
    const auto it = o.active_.find({e.vehicle_a, e.vehicle_b});
    ASSERT_NE(it, o.active_.end());
    EXPECT_EQ(e.start_s, it->second.start_s);
    EXPECT_FALSE(e.end_s.has_value());
    EXPECT_NEAR(e.closest.distance_m, it->second.closest.distance_m, 1e-9);
    EXPECT_NEAR(e.closest.horizontal_m, it->second.closest.horizontal_m, 1e-9);
    EXPECT_NEAR(e.closest.vertical_m, it->second.closest.vertical_m, 1e-9);
    EXPECT_NEAR(e.closest.time_s, it->second.closest.time_s, 1e-9);
  }
  ASSERT_EQ(m.finished_encounters().size(), o.finished_.size());
  std::map<std::tuple<std::uint32_t, std::uint32_t, double>, BruteForceSeparation::Pair> finished;
  for (const auto& [k, p] : o.finished_) finished.emplace(std::make_tuple(k.first, k.second, p.start_s), p);
  for (const Encounter& e : m.finished_encounters()) {
    const auto it = finished.find({e.vehicle_a, e.vehicle_b, e.start_s});
    ASSERT_NE(it, finished.end());
    EXPECT_EQ(e.end_s, it->second.end_s);
    EXPECT_EQ(e.had_loss_of_well_clear, it->second.had_lowc);
    EXPECT_NEAR(e.closest.distance_m, it->second.closest.distance_m, 1e-9);
    EXPECT_NEAR(e.closest.time_s, it->second.closest.time_s, 1e-9);
  }
  // Minima.
  ASSERT_EQ(m.fleet_minimum().has_value(), o.fleet_min_.has_value());
  if (o.fleet_min_) {
    EXPECT_NEAR(m.fleet_minimum()->closest.distance_m, o.fleet_min_->closest.distance_m, 1e-9);
    EXPECT_EQ(m.fleet_minimum()->vehicle_a, o.fleet_min_->vehicle_a);
    EXPECT_EQ(m.fleet_minimum()->vehicle_b, o.fleet_min_->vehicle_b);
  }
  for (std::size_t i = 0; i < o.vehicle_min_.size(); ++i) {
    if (std::isinf(o.vehicle_min_[i])) {
      EXPECT_TRUE(std::isinf(m.vehicle_min_separation_m()[i]));
    } else {
      EXPECT_NEAR(m.vehicle_min_separation_m()[i], o.vehicle_min_[i], 1e-9);
    }
  }
}

TEST(SeparationMonitor, MatchesBruteForceOnSeededRandomFleets) {
  for (const std::uint64_t seed : {1u, 2u, 3u, 42u}) {
    SCOPED_TRACE(seed);
    SeparationParams p;
    p.record_all_encounters = true;
    // A dense fleet (120 vehicles in 500 m x 500 m) so that there are many NMACs.
    RandomFleet fleet(seed, 120, 250.0);
    SeparationMonitor monitor(p, fleet.pos.size());
    BruteForceSeparation oracle(p, fleet.pos.size());
    for (std::size_t k = 0; k < 600; ++k) {
      fleet.step(0.1, k);
      const double t = 0.1 * static_cast<double>(k);
      monitor.update(t, fleet.sampled, fleet.vel, fleet.active);
      oracle.update(t, fleet.sampled, fleet.vel, fleet.active);
      if (k % 97 == 0 || k == 599) {
        expect_same_as_oracle(monitor, oracle);
        if (::testing::Test::HasFailure()) return;
      }
    }
    EXPECT_GT(monitor.event_count(SeparationEventKind::kLossOfWellClear), 50u);
    EXPECT_GT(monitor.event_count(SeparationEventKind::kNmac), 5u);
    EXPECT_GT(monitor.finished_encounters().size(), 100u);
    EXPECT_GT(monitor.non_finite_samples(), 0u);
    // The broad phase hands over far fewer pairs than all of them.
    EXPECT_LT(monitor.last_candidate_pairs(), 120u * 119u / 2u / 4u);
  }
}

TEST(SeparationMonitor, DefaultRecordsOnlyEncountersWithLossOfWellClear) {
  SeparationParams p;  // record_all_encounters = false
  RandomFleet fleet(7, 120, 250.0);
  SeparationMonitor monitor(p, fleet.pos.size());
  BruteForceSeparation oracle(p, fleet.pos.size());
  for (std::size_t k = 0; k < 400; ++k) {
    fleet.step(0.1, k);
    monitor.update(0.1 * static_cast<double>(k), fleet.sampled, fleet.vel, fleet.active);
    oracle.update(0.1 * static_cast<double>(k), fleet.sampled, fleet.vel, fleet.active);
  }
  std::size_t with_lowc = 0;
  for (const auto& [k, pr] : oracle.finished_) with_lowc += pr.had_lowc ? 1 : 0;
  EXPECT_EQ(monitor.finished_encounters().size(), with_lowc);
  EXPECT_LT(with_lowc, oracle.finished_.size());
  EXPECT_EQ(monitor.encounter_count(), oracle.finished_.size() + oracle.active_.size());
  for (const Encounter& e : monitor.finished_encounters()) EXPECT_TRUE(e.had_loss_of_well_clear);
}

// Two vehicles on crossing straight lines at 10 m/s, 3 m east and 4 m above each other's
// paths: A (-100 + 10t, 0, 30), B (3, -100 + 10t, 34). Relative position
// r = (103 - 10t, 10t - 100, 4): closest at t = 10.15 s (between two 10 Hz samples), with
// horizontal separation 1.5 sqrt(2) m, vertical 4 m, 3-D sqrt(20.5) m. Horizontal
// separation below h where (103 - u)^2 + (u - 100)^2 < h^2, u = 10t: LoWC (h = 50 m) for
// t in (6.618, 13.682) s, NMAC (h = 15.24 m, 4 m < 4.572 m) for t in (9.083, 11.217) s.
struct Crossing {
  static constexpr double kDt = 0.1;
  explicit Crossing(double dz = 4.0) : dz_m(dz) {}
  void fly(SeparationMonitor& m, int steps = 250) {
    std::vector<Vec3> pos(2), vel{Vec3(10, 0, 0), Vec3(0, 10, 0)};
    for (int k = 0; k <= steps; ++k) {
      const double t = k * kDt;
      pos[0] = Vec3(-100 + 10 * t, 0, 30);
      pos[1] = Vec3(3, -100 + 10 * t, 30 + dz_m);
      m.update(t, pos, vel);
    }
  }
  double dz_m;
};

TEST(SeparationMonitor, CrossingGivesAnalyticClosestApproachAndEvents) {
  SeparationParams p;
  p.record_all_encounters = true;
  SeparationMonitor m(p, 2);
  Crossing().fly(m);
  ASSERT_EQ(m.finished_encounters().size(), 1u);
  const Encounter& e = m.finished_encounters()[0];
  EXPECT_EQ(e.vehicle_a, 0u);
  EXPECT_EQ(e.vehicle_b, 1u);
  EXPECT_NEAR(e.closest.time_s, 10.15, 1e-9);
  EXPECT_NEAR(e.closest.horizontal_m, 1.5 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(e.closest.vertical_m, 4.0, 1e-12);
  EXPECT_NEAR(e.closest.distance_m, std::sqrt(20.5), 1e-9);
  ASSERT_TRUE(m.fleet_minimum().has_value());
  EXPECT_NEAR(m.fleet_minimum()->closest.distance_m, std::sqrt(20.5), 1e-9);
  EXPECT_NEAR(m.vehicle_min_separation_m()[0], std::sqrt(20.5), 1e-9);
  EXPECT_NEAR(m.vehicle_min_separation_m()[1], std::sqrt(20.5), 1e-9);

  ASSERT_EQ(m.event_count(SeparationEventKind::kLossOfWellClear), 1u);
  ASSERT_EQ(m.event_count(SeparationEventKind::kNmac), 1u);
  for (const SeparationEvent& ev : m.events()) {
    ASSERT_TRUE(ev.end_s.has_value());
    if (ev.kind == SeparationEventKind::kLossOfWellClear) {
      EXPECT_NEAR(ev.start_s, 6.7, 1e-9);  // first 10 Hz sample after 6.618 s
      EXPECT_NEAR(*ev.end_s, 13.7, 1e-9);  // first sample after 13.682 s
    } else {
      EXPECT_NEAR(ev.start_s, 9.1, 1e-9);
      EXPECT_NEAR(*ev.end_s, 11.3, 1e-9);
    }
    // The closest samples are t = 10.1 and 10.2 s: horizontal (2, 1) or (1, 2) m.
    EXPECT_NEAR(ev.min_horizontal_m, std::sqrt(5.0), 1e-9);
    EXPECT_NEAR(ev.min_vertical_m, 4.0, 1e-12);
    EXPECT_NEAR(ev.min_distance_m, std::sqrt(21.0), 1e-9);
  }
  EXPECT_NEAR(m.total_duration_s(SeparationEventKind::kLossOfWellClear), 7.0, 1e-9);
  EXPECT_NEAR(m.total_duration_s(SeparationEventKind::kNmac), 2.2, 1e-9);
}

TEST(SeparationMonitor, OngoingEventHasNoEndAndCountsUpToTheLastUpdate) {
  SeparationMonitor m(SeparationParams{}, 2);
  Crossing().fly(m, 100);  // stops at t = 10 s, inside both events
  ASSERT_EQ(m.events().size(), 2u);
  for (const SeparationEvent& ev : m.events()) EXPECT_FALSE(ev.end_s.has_value());
  EXPECT_NEAR(m.total_duration_s(SeparationEventKind::kLossOfWellClear), 10.0 - 6.7, 1e-9);
  EXPECT_NEAR(m.total_duration_s(SeparationEventKind::kNmac), 10.0 - 9.1, 1e-9);
  ASSERT_EQ(m.active_encounters().size(), 1u);
  EXPECT_FALSE(m.active_encounters()[0].end_s.has_value());
}

TEST(SeparationMonitor, NegativeControlsGiveNoEvents) {
  {  // Same crossing 20 m apart vertically: close horizontally, never LoWC.
    SeparationParams p;
    p.record_all_encounters = true;
    SeparationMonitor m(p, 2);
    Crossing(20.0).fly(m);
    EXPECT_TRUE(m.events().empty());
    EXPECT_EQ(m.encounter_count(), 1u);
    EXPECT_NEAR(m.fleet_minimum()->closest.distance_m, std::sqrt(4.5 + 400.0), 1e-9);
  }
  {  // Same crossing with thresholds shrunk below its miss distance.
    SeparationParams p;
    p.horizontal_well_clear_m = 2.0;
    p.vertical_well_clear_m = 2.0;
    p.horizontal_nmac_m = 1.0;
    p.vertical_nmac_m = 1.0;
    SeparationMonitor m(p, 2);
    Crossing().fly(m);
    EXPECT_TRUE(m.events().empty());
    EXPECT_EQ(m.total_duration_s(SeparationEventKind::kLossOfWellClear), 0.0);
  }
  {  // A 20 x 20 fleet on a 5 km grid over 100 km x 95 km: nothing ever close.
    SeparationMonitor m(SeparationParams{}, 400);
    std::vector<Vec3> pos(400), vel(400, Vec3(5, 0, 0));
    for (int k = 0; k < 50; ++k) {
      for (int i = 0; i < 400; ++i) pos[i] = Vec3(-50000 + 5000.0 * (i % 20) + 0.5 * k, 5000.0 * (i / 20), 30);
      m.update(0.1 * k, pos, vel);
    }
    EXPECT_TRUE(m.events().empty());
    EXPECT_EQ(m.encounter_count(), 0u);
    EXPECT_FALSE(m.fleet_minimum().has_value());
    for (double d : m.vehicle_min_separation_m()) EXPECT_TRUE(std::isinf(d));
  }
}

TEST(SeparationMonitor, InactiveVehicleEndsItsEvents) {
  SeparationMonitor m(SeparationParams{}, 2);
  std::vector<Vec3> pos{Vec3(0, 0, 10), Vec3(5, 0, 10)}, vel(2, Vec3::Zero());
  std::vector<std::uint8_t> active{1, 1};
  m.update(0.0, pos, vel, active);
  m.update(0.1, pos, vel, active);
  active[1] = 0;
  m.update(0.2, pos, vel, active);
  ASSERT_EQ(m.events().size(), 2u);
  for (const SeparationEvent& ev : m.events()) {
    EXPECT_EQ(ev.start_s, 0.0);
    EXPECT_EQ(ev.end_s, 0.2);
  }
  EXPECT_TRUE(m.active_encounters().empty());
  EXPECT_EQ(m.finished_encounters().size(), 1u);  // it had a LoWC
}

TEST(SeparationMonitor, RejectsBadCallsAndParameters) {
  SeparationMonitor m(SeparationParams{}, 2);
  std::vector<Vec3> two(2, Vec3::Zero()), one(1, Vec3::Zero());
  EXPECT_THROW(m.update(0.0, one, two), InternalError);
  m.update(1.0, two, two);
  EXPECT_THROW(m.update(1.0, two, two), InternalError);  // time must advance
  SeparationParams bad;
  bad.vertical_nmac_m = 0.0;
  EXPECT_THROW(SeparationMonitor(bad, 2), InputError);
  bad = SeparationParams{};
  bad.horizontal_nmac_m = 60.0;  // above the 50 m well clear
  EXPECT_THROW(SeparationMonitor(bad, 2), InputError);
}

TEST(SeparationMonitor, SteadyStateUpdateDoesNotAllocate) {
  SeparationParams p;
  RandomFleet fleet(11, 300, 300.0);
  SeparationMonitor m(p, fleet.pos.size());
  m.reserve(4000, 100000, 20000);
  for (std::size_t k = 0; k < 100; ++k) {
    fleet.step(0.1, k);
    m.update(0.1 * static_cast<double>(k), fleet.sampled, fleet.vel, fleet.active);
  }
  const std::size_t events_before = m.events().size();
  const long before = canyon::test::heap_calls();
  for (std::size_t k = 100; k < 400; ++k) {
    fleet.step(0.1, k);  // the fleet's own vectors are preallocated; step does not allocate
    m.update(0.1 * static_cast<double>(k), fleet.sampled, fleet.vel, fleet.active);
  }
  const long after = canyon::test::heap_calls();
  // `sampled = pos` in RandomFleet::step copies into an existing vector of equal size: no
  // allocation either. New events and encounters did happen in the measured window.
  EXPECT_EQ(after - before, 0);
  EXPECT_GT(m.events().size(), events_before);
}

}  // namespace
}  // namespace canyon::models::fleet
