#include "canyon/sim/fleet_monitor.hpp"

#include <cmath>

#include <fmt/format.h>

#include "canyon/core/error.hpp"
#include "canyon/models/fleet/separation_config.hpp"

namespace canyon::sim {

namespace {

/// Events listed by name in summary.json (the counts and durations cover all of them).
constexpr std::size_t kMaxListedSeparationEvents = 100;

std::int64_t period_ticks(double rate_hz, std::int64_t base_rate_hz, const char* what) {
  const double period = static_cast<double>(base_rate_hz) / rate_hz;
  const auto ticks = static_cast<std::int64_t>(std::llround(period));
  if (ticks < 1 || std::abs(period - static_cast<double>(ticks)) > 1e-9 * period) {
    throw InputError(fmt::format("{}: rate_hz {} is not a whole number of base ticks at {} Hz", what, rate_hz, base_rate_hz));
  }
  return ticks;
}

}  // namespace

FleetMonitorConfig read_fleet_monitor_config(const config::Node* separation, const config::Node* tracks) {
  FleetMonitorConfig c;
  if (separation != nullptr && !separation->is_null()) {
    config::MapReader r(*separation);
    c.separation = r.optional<bool>("enabled", true);
    c.separation_params = models::fleet::read_separation_params(r);
    r.finish();
  }
  if (tracks != nullptr && !tracks->is_null()) {
    config::MapReader r(*tracks);
    c.tracks = r.optional<bool>("enabled", true);
    c.tracks_rate_hz = r.optional<double>("rate_hz", c.tracks_rate_hz, {.min = 0.0, .max = 1000.0, .min_exclusive = true});
    r.finish();
  }
  return c;
}

FleetMonitor::FleetMonitor(const FleetMonitorConfig& config, std::vector<const msg::VehicleTruth*> truths,
                           std::vector<std::string> names, std::vector<double> start_z_m, std::int64_t base_rate_hz,
                           std::filesystem::path tracks_file)
    : truths_(std::move(truths)), names_(std::move(names)), start_z_m_(std::move(start_z_m)),
      positions_(truths_.size()), velocities_(truths_.size()), active_(truths_.size(), 0) {
  if (config.separation && truths_.size() >= 2) {
    separation_ = std::make_unique<models::fleet::SeparationMonitor>(config.separation_params, truths_.size());
    separation_period_ticks_ = period_ticks(config.separation_params.rate_hz, base_rate_hz, "separation");
  }
  if (config.tracks && !tracks_file.empty() && !truths_.empty()) {
    tracks_period_ticks_ = period_ticks(config.tracks_rate_hz, base_rate_hz, "tracks");
    tracks_file_ = std::move(tracks_file);
    std::filesystem::create_directories(tracks_file_.parent_path());
    tracks_.open(tracks_file_.string() + ".partial", std::ios::trunc);
    if (!tracks_) throw InputError(SourceLocation{tracks_file_.string()}, "cannot write the fleet tracks");
    tracks_ << "time_s,vehicle,x_m,y_m,z_m,speed_mps\n";
  }
}

void FleetMonitor::on_tick(std::int64_t tick, double time_s) {
  const bool separation_due = separation_ && tick % separation_period_ticks_ == 0;
  const bool tracks_due = tracks_.is_open() && tick % tracks_period_ticks_ == 0;
  if (!separation_due && !tracks_due) return;
  for (std::size_t i = 0; i < truths_.size(); ++i) {
    positions_[i] = truths_[i]->position_enu_m;
    velocities_[i] = truths_[i]->velocity_enu_mps;
    active_[i] = positions_[i].z() > start_z_m_[i] + kAirborneHeightM ? 1 : 0;
  }
  // The separation monitor needs strictly increasing times; tick 0 is a sample too.
  if (separation_due) separation_->update(time_s, positions_, velocities_, active_);
  if (tracks_due) write_tracks(time_s);
}

void FleetMonitor::write_tracks(double time_s) {
  for (std::size_t i = 0; i < truths_.size(); ++i) {
    const Vec3& p = positions_[i];
    line_.clear();
    fmt::format_to(std::back_inserter(line_), "{:.3f},{},{:.3f},{:.3f},{:.3f},{:.3f}\n", time_s, names_[i], p.x(), p.y(),
                   p.z(), velocities_[i].norm());
    tracks_ << line_;
  }
}

void FleetMonitor::finish(bool completed) {
  if (!tracks_.is_open()) return;
  tracks_.close();
  if (completed) std::filesystem::rename(tracks_file_.string() + ".partial", tracks_file_);
}

void FleetMonitor::drain_events(std::vector<std::string>& out) {
  if (!separation_) return;
  const auto events = separation_->events();
  for (; reported_events_ < events.size(); ++reported_events_) {
    const auto& e = events[reported_events_];
    if (e.kind != models::fleet::SeparationEventKind::kNmac) continue;
    out.push_back(fmt::format("NMAC {} / {}: horizontal {:.1f} m, vertical {:.1f} m", names_[e.vehicle_a],
                              names_[e.vehicle_b], e.min_horizontal_m, e.min_vertical_m));
  }
}

std::optional<double> FleetMonitor::vehicle_min_separation_m(std::size_t vehicle) const {
  if (!separation_) return std::nullopt;
  const double d = separation_->vehicle_min_separation_m()[vehicle];
  return std::isfinite(d) ? std::optional<double>(d) : std::nullopt;
}

nlohmann::ordered_json FleetMonitor::separation_summary() const {
  if (!separation_) return nullptr;
  using models::fleet::SeparationEventKind;
  const auto& m = *separation_;
  const auto& p = m.params();
  nlohmann::ordered_json j;
  j["thresholds"] = {{"horizontal_well_clear_m", p.horizontal_well_clear_m},
                     {"vertical_well_clear_m", p.vertical_well_clear_m},
                     {"horizontal_nmac_m", p.horizontal_nmac_m},
                     {"vertical_nmac_m", p.vertical_nmac_m},
                     {"rate_hz", p.rate_hz}};
  j["updates"] = m.updates();
  j["encounters"] = m.encounter_count();
  j["loss_of_well_clear"] = {{"count", m.event_count(SeparationEventKind::kLossOfWellClear)},
                             {"total_duration_s", m.total_duration_s(SeparationEventKind::kLossOfWellClear)}};
  j["nmac"] = {{"count", m.event_count(SeparationEventKind::kNmac)},
               {"total_duration_s", m.total_duration_s(SeparationEventKind::kNmac)}};
  if (const auto& min = m.fleet_minimum()) {
    j["minimum"] = {{"vehicles", {names_[min->vehicle_a], names_[min->vehicle_b]}},
                    {"distance_m", min->closest.distance_m},
                    {"horizontal_m", min->closest.horizontal_m},
                    {"vertical_m", min->closest.vertical_m},
                    {"time_s", min->closest.time_s}};
  }
  nlohmann::ordered_json events = nlohmann::ordered_json::array();
  for (const auto& e : m.events()) {
    if (events.size() >= kMaxListedSeparationEvents) break;
    nlohmann::ordered_json ev = {{"kind", models::fleet::to_string(e.kind)},
                                 {"vehicles", {names_[e.vehicle_a], names_[e.vehicle_b]}},
                                 {"start_s", e.start_s},
                                 {"duration_s", m.duration_s(e)},
                                 {"min_horizontal_m", e.min_horizontal_m},
                                 {"min_vertical_m", e.min_vertical_m}};
    if (!e.end_s) ev["ongoing"] = true;
    events.push_back(std::move(ev));
  }
  j["events"] = std::move(events);
  if (m.non_finite_samples() > 0) j["non_finite_samples"] = m.non_finite_samples();
  return j;
}

}  // namespace canyon::sim
