#include "canyon/sim/vehicle_contact_hook.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "canyon/models/contact/vehicle_contact.hpp"
#include "canyon/models/vehicle/multicopter_plant.hpp"

namespace canyon::sim {

namespace {

class VehicleContactPass {
 public:
  explicit VehicleContactPass(std::vector<models::MulticopterPlant*> plants) : plants_(std::move(plants)) {
    last_steps_.assign(plants_.size(), -1);
    for (const auto* p : plants_) cell_m_ = std::max(cell_m_, 2.0 * p->contact_bounding_radius_m());
    cells_.reserve(plants_.size());
  }

  std::size_t vehicles() const { return plants_.size(); }

  void on_tick() {
    // Only after a plant step (its rate group ran): the states have moved since the last pass.
    bool stepped = false;
    for (std::size_t i = 0; i < plants_.size(); ++i) {
      const std::int64_t steps = plants_[i]->steps();
      stepped = stepped || steps != last_steps_[i];
      last_steps_[i] = steps;
    }
    if (!stepped) return;
    // Broad phase: a uniform hash grid over the bounding spheres' centres (the CGs).
    cells_.clear();
    for (std::size_t i = 0; i < plants_.size(); ++i) {
      const Vec3 p = plants_[i]->truth().position_enu_m;
      cells_.push_back({key(cell(p.x()), cell(p.y()), cell(p.z())), static_cast<std::uint32_t>(i)});
    }
    std::sort(cells_.begin(), cells_.end());
    pairs_.clear();
    for (std::size_t i = 0; i < plants_.size(); ++i) {
      const Vec3 p = plants_[i]->truth().position_enu_m;
      const std::int64_t cx = cell(p.x()), cy = cell(p.y()), cz = cell(p.z());
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        for (std::int64_t dy = -1; dy <= 1; ++dy) {
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            const std::uint64_t k = key(cx + dx, cy + dy, cz + dz);
            auto it = std::lower_bound(cells_.begin(), cells_.end(), std::pair<std::uint64_t, std::uint32_t>{k, 0});
            for (; it != cells_.end() && it->first == k; ++it) {
              const std::size_t j = it->second;
              if (j <= i) continue;
              const double reach = plants_[i]->contact_bounding_radius_m() + plants_[j]->contact_bounding_radius_m();
              if ((plants_[j]->truth().position_enu_m - p).squaredNorm() <= reach * reach) {
                pairs_.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
              }
            }
          }
        }
      }
    }
    std::sort(pairs_.begin(), pairs_.end());  // vehicle order: deterministic
    touching_now_.clear();
    for (const auto& [i, j] : pairs_) resolve(i, j);
    touching_.swap(touching_now_);
  }

 private:
  std::int64_t cell(double x) const { return static_cast<std::int64_t>(std::floor(x / cell_m_)); }
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    // 21 bits per axis (cells of ~1.5 m: +-1,500 km), wrapped: a collision of keys only
    // adds a candidate pair, which the distance test rejects.
    constexpr std::uint64_t kMask = (std::uint64_t{1} << 21) - 1;
    return (static_cast<std::uint64_t>(x) & kMask) << 42 | (static_cast<std::uint64_t>(y) & kMask) << 21 |
           (static_cast<std::uint64_t>(z) & kMask);
  }

  void resolve(std::uint32_t i, std::uint32_t j) {
    models::MulticopterPlant& a = *plants_[i];
    models::MulticopterPlant& b = *plants_[j];
    models::contact::VehicleContactBody ba{a.collision_model(), a.collision_origin_W(), a.contact_body()};
    models::contact::VehicleContactBody bb{b.collision_model(), b.collision_origin_W(), b.contact_body()};
    const models::contact::VehicleContactResult r = models::contact::resolve_vehicle_contact(ba, bb);
    if (r.contacts == 0) return;
    a.apply_contact_response(ba.body);
    b.apply_contact_response(bb.body);
    touching_now_.push_back({i, j});
    if (std::binary_search(touching_.begin(), touching_.end(), std::pair{i, j})) return;
    const std::string text = fmt::format("collision {} / {}: {:.1f} m/s", a.name(), b.name(), r.approach_speed_mps);
    a.record_vehicle_collision(text, r.approach_speed_mps);
    b.record_vehicle_collision(text, r.approach_speed_mps);
  }

  std::vector<models::MulticopterPlant*> plants_;
  std::vector<std::int64_t> last_steps_;
  double cell_m_ = 0.0;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> cells_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_, touching_, touching_now_;
};

}  // namespace

std::size_t add_vehicle_contact_hook(runtime::Scheduler& scheduler, const VehicleSet& vehicles,
                                     runtime::Resources& resources) {
  if (const auto* added = resources.find<VehicleContactPass>("vehicle_contact")) return added->vehicles();
  std::vector<models::MulticopterPlant*> plants;
  for (const auto& v : vehicles.vehicles) {
    auto* plant = dynamic_cast<models::MulticopterPlant*>(scheduler.find_module(v->name));
    if (plant != nullptr && plant->collision_model() != nullptr && plant->contact_bounding_radius_m() > 0.0) {
      plants.push_back(plant);
    }
  }
  if (plants.size() < 2) return 0;
  const std::size_t count = plants.size();
  auto pass = std::make_shared<VehicleContactPass>(std::move(plants));
  resources.put("vehicle_contact", pass);
  scheduler.add_tick_hook([pass](std::int64_t, double) { pass->on_tick(); });
  return count;
}

}  // namespace canyon::sim
