// The gnss_receiver module: configuration, the world resource, latency, the frame without a
// world, determinism and the zero-allocation step. This executable interposes glibc's
// malloc family with counting wrappers (tests/support/heap_counter.cpp).

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "../../../support/heap_counter.hpp"
#include "canyon/config/config_tree.hpp"
#include "canyon/core/error.hpp"
#include "canyon/models/sensors/gnss/gnss_receiver_module.hpp"
#include "canyon/runtime/registry.hpp"
#include "test_worlds.hpp"

namespace canyon::models::gnss {
namespace {

struct Harness {
  Harness(const std::string& yaml, std::shared_ptr<world::World> world = nullptr)
      : root(config::parse_string(yaml, "inline_gnss.yaml")), params(root) {
    if (world) resources.put("world", std::move(world));
    runtime::ModuleSpec spec{"gps", params, CANYON_SOURCE_DIR, {CANYON_SOURCE_DIR}, &resources};
    module = std::make_unique<GnssReceiverModule>(spec);
    params.finish();
    module->register_variables(reg);
  }
  double* slot(const std::string& path) { return static_cast<double*>(reg.find(path)->data()); }
  config::Node root;
  config::MapReader params;
  runtime::Resources resources;
  runtime::Registry reg;
  std::unique_ptr<GnssReceiverModule> module;
};

const msg::GnssFix& fix_of(Harness& h) {
  return *static_cast<const msg::GnssFix*>(h.module->find_output("fix")->live_ptr());
}

TEST(GnssModule, FixesInTheCanyonWorldWithLatency) {
  Harness h(R"(
constellation: [nominal_gps, nominal_galileo]
epoch: {gps_week: 2300, gps_seconds: 86400}
elevation_mask_deg: 10
antenna_lever_arm_flu_m: [0.0, 0.0, 0.2]
latency_s: 0.4
nlos: {mode: specular, reflection_loss_db: 6}
errors: {code_noise_sigma_m: 0.4}
)",
            std::make_shared<world::World>(test::street_canyon()));
  h.module->initialize({0.2, 99, nullptr, {}});
  *h.slot("gps.truth.position_enu_m.z") = 2.0;
  double* y = h.slot("gps.truth.position_enu_m.y");
  const long before = canyon::test::heap_calls();
  int valid = 0;
  for (int k = 0; k < 300; ++k) {
    *y = -100.0 + 0.5 * k;
    h.module->step({k * 200, 0.2 * k, 0.2});
    const msg::GnssFix& f = fix_of(h);
    if (k < 2) {
      EXPECT_EQ(f.sequence, 0) << "nothing is due before the latency has passed";
      continue;
    }
    // The fix published at step k was measured two steps (0.4 s) earlier.
    EXPECT_EQ(f.sequence, k - 1);
    EXPECT_DOUBLE_EQ(f.time_s, 0.2 * (k - 2));
    EXPECT_GE(f.satellites_visible, f.satellites_used);
    EXPECT_GE(f.satellites_used, f.satellites_nlos);
    if (!f.valid) {
      EXPECT_EQ(f.fix_type, 0);
      continue;
    }
    ++valid;
    EXPECT_EQ(f.fix_type, 3);
    EXPECT_GE(f.satellites_used, 4);
    EXPECT_GT(f.horizontal_accuracy_m, 0.0);
  }
  EXPECT_EQ(canyon::test::heap_calls() - before, 0) << "step() allocated";
  // GPS + Galileo at street level: some fixes, not all.
  EXPECT_GT(valid, 30);
  std::vector<std::pair<std::string, double>> metrics;
  h.module->report_metrics(metrics);
  ASSERT_FALSE(metrics.empty());
  EXPECT_EQ(metrics[0].first, "gnss_fix_availability");
  EXPECT_GT(metrics[0].second, 0.0);
}

// Without a world the ENU frame comes from the truth's geodetic and ENU positions; the fix
// then lands near the true ENU position and the same latitude/longitude.
TEST(GnssModule, OpenSkyWithoutWorldUsesTheTruthFrame) {
  Harness h("epoch: {gps_week: 2300, gps_seconds: 3600}\n");
  h.module->initialize({0.1, 5, nullptr, {}});
  const LocalTangentFrame frame(test::kHelsinki);
  const Vec3 p(120.0, -40.0, 35.0);
  const Geodetic g = frame.geodetic_from_enu(p);
  *h.slot("gps.truth.position_enu_m.x") = p.x();
  *h.slot("gps.truth.position_enu_m.y") = p.y();
  *h.slot("gps.truth.position_enu_m.z") = p.z();
  *h.slot("gps.truth.latitude_rad") = g.lat_rad;
  *h.slot("gps.truth.longitude_rad") = g.lon_rad;
  *h.slot("gps.truth.altitude_msl_m") = g.alt_m;
  for (int k = 0; k < 50; ++k) {
    h.module->step({k * 100, 0.1 * k, 0.1});
    const msg::GnssFix& f = fix_of(h);
    ASSERT_TRUE(f.valid);
    EXPECT_LT((f.position_enu_m - p).head<2>().norm(), 5.0 * f.horizontal_accuracy_m);
    EXPECT_NEAR(f.latitude_rad, g.lat_rad, 5.0 * f.horizontal_accuracy_m / 6.3e6);
    EXPECT_GE(f.satellites_used, 6);
  }
  const LocalTangentFrame recovered = frame_from_truth(p, g);
  EXPECT_NEAR(recovered.origin().lat_rad, test::kHelsinki.lat_rad, 1e-12);
  EXPECT_NEAR(recovered.origin().lon_rad, test::kHelsinki.lon_rad, 1e-12);
  EXPECT_NEAR(recovered.origin().alt_m, test::kHelsinki.alt_m, 1e-6);
}

TEST(GnssModule, SameSeedSameFixes) {
  const auto run = [](std::uint64_t seed) {
    Harness h("nlos: {mode: probability, probability: 0.4}\n",
              std::make_shared<world::World>(test::street_canyon()));
    h.module->initialize({0.2, seed, nullptr, {}});
    std::vector<double> out;
    for (int k = 0; k < 100; ++k) {
      h.module->step({k * 200, 0.2 * k, 0.2});
      const msg::GnssFix& f = fix_of(h);
      out.insert(out.end(), {f.latitude_rad, f.longitude_rad, f.altitude_m, f.velocity_enu_mps.x(),
                             f.hdop, double(f.satellites_used)});
    }
    return out;
  };
  EXPECT_EQ(run(1), run(1));
  EXPECT_NE(run(1), run(2));
}

TEST(GnssModule, BadConfigurationNamesTheKey) {
  const auto error_of = [](const std::string& yaml) -> std::string {
    try {
      Harness h(yaml);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of("elevation_mask_deg: 95\n").find("elevation_mask_deg"), std::string::npos);
  EXPECT_NE(error_of("constellation: no_such_file.alm\n").find("no_such_file.alm"),
            std::string::npos);
  EXPECT_NE(error_of("nlos: {mode: sometimes}\n").find("mode"), std::string::npos);
  EXPECT_NE(error_of("epoch: {gps_week: 2300}\n").find("gps_seconds"), std::string::npos);
  EXPECT_NE(error_of("errors: {code_noise_sigma: 1.0}\n").find("code_noise_sigma"),
            std::string::npos);
  // A probability-mode key in specular mode is unknown there.
  EXPECT_NE(error_of("nlos: {mode: specular, probability: 0.2}\n").find("probability"),
            std::string::npos);
  const std::string line = error_of("\n\nlatency_s: -1\n");
  EXPECT_NE(line.find("inline_gnss.yaml:3"), std::string::npos) << line;
}

}  // namespace
}  // namespace canyon::models::gnss
