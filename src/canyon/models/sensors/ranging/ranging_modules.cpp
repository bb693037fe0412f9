#include "canyon/models/sensors/ranging/ranging_modules.hpp"

#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "canyon/config/config_tree.hpp"
#include "canyon/core/units.hpp"

namespace canyon::models::ranging {
namespace {

using config::MapReader;
using units::deg_to_rad;

const world::World* find_world(const runtime::ModuleSpec& spec) {
  return spec.resources ? spec.resources->find<world::World>("world") : nullptr;
}

/// A value from the module's params, else from the preset, else `fallback`. Both layers are
/// read (and range-checked) so neither reports the key as unknown.
template <class T>
T layered(MapReader& params, MapReader* preset, std::string_view key, T fallback,
          const config::Range& range = {}) {
  if (preset != nullptr) fallback = preset->optional<T>(key, fallback, range);
  return params.optional<T>(key, fallback, range);
}

/// Beam elevations of one layer: an explicit list, or the seed's vertical scan parameters
/// (min, max, count: equally spaced, both ends included). nullopt when the layer has neither.
std::optional<std::vector<double>> read_beams(MapReader& r) {
  const bool list = r.has("beam_elevations_deg");
  const bool range = r.has("vertical_min_deg") || r.has("vertical_max_deg") || r.has("vertical_count");
  if (list && range) {
    throw InputError(r.location(),
                     "give beam_elevations_deg or vertical_min_deg/vertical_max_deg/vertical_count, "
                     "not both");
  }
  if (list) {
    auto deg = r.required<std::vector<double>>("beam_elevations_deg", {.min = -90.0, .max = 90.0});
    if (deg.empty()) throw InputError(r.location(), "beam_elevations_deg: the list is empty");
    for (double& d : deg) d = deg_to_rad(d);
    return deg;
  }
  if (range) {
    const double lo = r.required<double>("vertical_min_deg", {.min = -90.0, .max = 90.0});
    const double hi = r.required<double>("vertical_max_deg", {.min = -90.0, .max = 90.0});
    const int n = r.required<int>("vertical_count", {.min = 1, .max = 1024});
    if (hi < lo) throw InputError(r.location(), "vertical_max_deg must not be below vertical_min_deg");
    if (n == 1 && hi != lo) {
      throw InputError(r.location(), "vertical_count 1 needs vertical_min_deg == vertical_max_deg");
    }
    std::vector<double> el(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) el[i] = deg_to_rad(n == 1 ? lo : lo + (hi - lo) * i / (n - 1));
    return el;
  }
  return std::nullopt;
}

/// Scan period from rotation_rate_hz or time_between_scans_s (one per layer).
std::optional<double> read_period(MapReader& r) {
  if (r.has("rotation_rate_hz") && r.has("time_between_scans_s")) {
    throw InputError(r.location(), "give rotation_rate_hz or time_between_scans_s, not both");
  }
  if (r.has("rotation_rate_hz")) {
    return 1.0 / r.required<double>("rotation_rate_hz", {.min = 0.0, .max = 1000.0, .min_exclusive = true});
  }
  if (r.has("time_between_scans_s")) {
    return r.required<double>("time_between_scans_s", {.min = 0.0, .min_exclusive = true});
  }
  return std::nullopt;
}

Pose read_mount(MapReader& p) {
  const Vec3 position = p.optional<Vec3>("mount_position_m", Vec3::Zero(), {.min = -100.0, .max = 100.0});
  const Vec3 rpy = p.optional<Vec3>("mount_rpy_deg", Vec3::Zero(), {.min = -360.0, .max = 360.0});
  return mount_pose(position, deg_to_rad(rpy.x()), deg_to_rad(rpy.y()), deg_to_rad(rpy.z()));
}

// Relative output directories are relative to the run's output directory (ModuleSpec::
// out_dir: <out>/<vehicle> for a vehicle's module) inside a simulation, else to out/.
std::filesystem::path read_output_dir(MapReader& p, const std::string& module, const std::filesystem::path& run_dir) {
  // Default: the module's own name within its vehicle (`lidar` for `uav1.lidar`; the run
  // directory of a vehicle's module is already <out>/uav1).
  const std::filesystem::path dir = p.optional<std::string>("output_dir", module.substr(module.rfind('.') + 1));
  if (dir.is_absolute()) return dir;
  return (run_dir.empty() ? std::filesystem::path("out") : run_dir) / dir;
}

/// Validation errors of the algorithms, re-thrown at the module's params.
template <class F>
auto at(const SourceLocation& where, F&& make) {
  try {
    return make();
  } catch (const InputError& e) {
    throw InputError(where, e.what());
  }
}

}  // namespace

Pose body_pose(const msg::VehicleTruth& truth) {
  return {truth.position_enu_m, truth.attitude_enu_flu.normalized()};
}

// ---- lidar --------------------------------------------------------------------------------

LidarModule::LidarModule(runtime::ModuleSpec& spec)
    : runtime::Module(spec.name),
      truth_(declare_input<msg::VehicleTruth>("truth", "", "vehicle ground truth (sensor pose)")),
      out_(declare_output<msg::PointCloud>("cloud", "", "LIDAR returns of one scan (or step)")),
      where_(spec.params.location()),
      scene_(find_world(spec)) {
  MapReader& p = spec.params;
  std::optional<config::Node> preset_node;
  std::optional<MapReader> preset;
  if (p.has("preset")) {
    const config::Node& node = p.node("preset");
    std::string name = config::decode<std::string>(node);
    if (name.find('/') == std::string::npos && !name.ends_with(".yaml")) {
      name = "data/sensors/lidar/" + name + ".yaml";
    }
    preset_node = config::load_file(spec.resolve(name, node.location()));
    preset.emplace(*preset_node);
    preset->allow("name").allow("source").allow("notes");
  }
  MapReader* pre = preset ? &*preset : nullptr;

  LidarParams lp;
  std::optional<std::vector<double>> beams = pre ? read_beams(*pre) : std::nullopt;
  if (auto own = read_beams(p)) beams = std::move(own);
  if (!beams) {
    throw InputError(p.location(),
                     "the LIDAR needs beams: a preset, beam_elevations_deg, or "
                     "vertical_min_deg/vertical_max_deg/vertical_count");
  }
  lp.beam_elevations_rad = std::move(*beams);
  lp.scan_period_s = 0.1;
  if (pre != nullptr) {
    if (const auto v = read_period(*pre)) lp.scan_period_s = *v;
  }
  if (const auto v = read_period(p)) lp.scan_period_s = *v;
  lp.min_range_m = layered(p, pre, "min_range_m", 0.5, {.min = 0.0});
  lp.max_range_m = layered(p, pre, "max_range_m", 100.0, {.min = 0.0, .max = 1e5, .min_exclusive = true});
  lp.total_scan_angle_rad =
      deg_to_rad(layered(p, pre, "total_scan_angle_deg", 360.0, {.min = 0.0, .max = 360.0}));
  lp.azimuth_resolution_rad = deg_to_rad(layered(
      p, pre, "azimuth_resolution_deg", 0.2, {.min = 0.0, .max = 360.0, .min_exclusive = true}));
  lp.azimuth_start_rad =
      deg_to_rad(layered(p, pre, "azimuth_start_deg", 0.0, {.min = -360.0, .max = 360.0}));
  std::string spin = pre ? pre->choice("spin", {"ccw", "cw"}, "ccw") : "ccw";
  if (p.has("spin")) spin = p.choice("spin", {"ccw", "cw"});
  lp.clockwise = spin == "cw";
  lp.start_delay_s = layered(p, pre, "start_delay_s", 0.0, {.min = 0.0});
  lp.range_sigma_m = layered(p, pre, "range_sigma_m", 0.0, {.min = 0.0, .max = 100.0});
  lp.dropout_probability = layered(p, pre, "dropout_probability", 0.0, {.min = 0.0, .max = 1.0});
  lp.max_incidence_rad = deg_to_rad(layered(p, pre, "max_incidence_deg", 90.0,
                                            {.min = 0.0, .max = 90.0, .min_exclusive = true}));
  lp.max_rays_per_query = layered(p, pre, "max_rays_per_query", 4096, {.min = 1, .max = 1 << 22});
  if (lp.max_rays_per_query < static_cast<int>(lp.beam_elevations_rad.size())) {
    lp.max_rays_per_query = static_cast<int>(lp.beam_elevations_rad.size());
  }
  lp.mount = read_mount(p);
  if (preset) preset->finish();
  scanner_ = at(where_, [&] { return std::make_unique<LidarScanner>(std::move(lp)); });

  publish_ = p.choice("publish", {"scan", "step"}, "scan") == "step" ? Publish::kStep : Publish::kScan;
  write_every_n_scans_ = p.optional<int>("write_every_n_scans", 0, {.min = 0});
  output_dir_ = read_output_dir(p, spec.name, spec.out_dir);
  const std::string format = p.choice("file_format", {"pcd", "ply", "both"}, "pcd");
  write_pcd_ = format != "ply";
  write_ply_ = format != "pcd";
  encoding_ = p.choice("file_encoding", {"binary", "ascii"}, "binary") == "ascii" ? CloudEncoding::kAscii
                                                                                  : CloudEncoding::kBinary;
  const std::string frame = p.choice("file_frame", {"sensor", "world", "both"}, "sensor");
  frame_sensor_ = frame != "world";
  frame_world_ = frame != "sensor";
}

void LidarModule::register_states(runtime::Registry& reg, const std::string& prefix) {
  using runtime::VariableKind;
  reg.add_fields(prefix + ".scans_completed", scans_completed_, VariableKind::kState, "",
                 "scans fired completely", false);
  reg.add_fields(prefix + ".rays_cast", rays_cast_, VariableKind::kState, "", "rays cast so far", false);
}

void LidarModule::initialize(const runtime::InitContext& ctx) {
  rng_.seed(ctx.seed);
  scanner_->reset();
  previous_.reset();
  scans_completed_ = 0;
  rays_cast_ = 0.0;
  const LidarParams& lp = scanner_->params();
  std::size_t capacity = scanner_->rays_per_scan();
  if (publish_ == Publish::kScan) {
    if (ctx.dt_s > lp.scan_period_s * (1.0 + 1e-9)) {
      throw InputError(where_, fmt::format("publish: scan needs a rate group period ({} s) no longer "
                                           "than the time between scans ({} s): scans would be lost; "
                                           "use a faster rate group or publish: step",
                                           ctx.dt_s, lp.scan_period_s));
    }
  } else {
    // Columns due in one step, plus one for the interval's closed end.
    const double column_period_s = lp.azimuth_resolution_rad / (2.0 * units::kPi) * lp.scan_period_s;
    const double columns = std::ceil(ctx.dt_s / column_period_s) + 1.0;
    capacity = static_cast<std::size_t>(std::min(columns * scanner_->beams(),
                                                 static_cast<double>(capacity) * (std::ceil(ctx.dt_s / lp.scan_period_s) + 1.0)));
  }
  building_ = msg::PointCloud{};
  building_.points.reserve(capacity);
  out_.value() = msg::PointCloud{};
  out_.value().points.reserve(capacity);
  if (write_every_n_scans_ > 0) {
    std::error_code ec;
    std::filesystem::create_directories(output_dir_, ec);
    if (ec) {
      throw InputError(where_, fmt::format("output_dir {}: {}", output_dir_.string(), ec.message()));
    }
  }
}

void LidarModule::finish_scan() {
  rays_cast_ += building_.rays;
  building_.valid = true;
  building_.sequence = out_.value().sequence + 1;
  std::swap(out_.value(), building_);
  building_.clear_points();
  if (write_every_n_scans_ > 0 && scans_completed_ % write_every_n_scans_ == 0) write_files(out_.value());
}

void LidarModule::write_files(const msg::PointCloud& cloud) {
  // File export allocates (paths, stdio buffers); it runs only on the scans selected by
  // write_every_n_scans.
  const auto path = [&](const char* suffix, const char* ext) {
    return output_dir_ / fmt::format("scan_{:06d}{}.{}", cloud.scan_index, suffix, ext);
  };
  for (const bool world : {false, true}) {
    if (world ? !frame_world_ : !frame_sensor_) continue;
    const CloudFrame frame = world ? CloudFrame::kWorld : CloudFrame::kSensor;
    const char* suffix = world ? "_world" : "";
    if (write_pcd_) write_pcd(cloud, path(suffix, "pcd"), frame, encoding_);
    if (write_ply_) write_ply(cloud, path(suffix, "ply"), frame, encoding_);
    files_written_ += int{write_pcd_} + int{write_ply_};
  }
}

void LidarModule::step(const runtime::StepContext& ctx) {
  const PoseSample current{ctx.time_s, body_pose(truth_.get())};
  if (!previous_) {
    scanner_->skip_to(ctx.time_s);
    previous_ = current;
  }
  while (scanner_->fire(*previous_, current, scene_, rng_, building_) == FireStatus::kScanComplete) {
    ++scans_completed_;
    if (publish_ == Publish::kScan) finish_scan();
  }
  if (publish_ == Publish::kStep) {
    rays_cast_ += building_.rays;
    building_.valid = true;
    building_.sequence = out_.value().sequence + 1;
    std::swap(out_.value(), building_);
    building_.clear_points();
  }
  previous_ = current;
}

void LidarModule::report_metrics(std::vector<std::pair<std::string, double>>& out) const {
  out.emplace_back("scans_completed", scans_completed_);
  out.emplace_back("rays_cast", rays_cast_);
  if (files_written_ > 0) out.emplace_back("files_written", files_written_);
}

// ---- sonar / rangefinder -------------------------------------------------------------------

RangeSensorModule::RangeSensorModule(runtime::ModuleSpec& spec, Kind kind)
    : runtime::Module(spec.name),
      kind_(kind),
      truth_(declare_input<msg::VehicleTruth>("truth", "", "vehicle ground truth (sensor pose)")),
      out_(declare_output<msg::RangeMeasurement>("measurement", "", "range to the nearest surface")),
      scene_(find_world(spec)) {
  MapReader& p = spec.params;
  const bool sonar = kind == Kind::kSonar;
  RangeSensorParams rp;
  if (sonar) {
    rp.half_angle_rad = deg_to_rad(p.optional<double>("half_angle_deg", 15.0, {.min = 0.0, .max = 89.0}));
    rp.rings = p.optional<int>("rings", 6, {.min = 0, .max = 64});
  }
  // Defaults (ESTIMATE): a MaxBotix-class ultrasonic sonar 0.2-6 m; a lidar rangefinder
  // (LightWare / Benewake class) 0.1-40 m pointing down.
  rp.min_range_m = p.optional<double>("min_range_m", sonar ? 0.2 : 0.1, {.min = 0.0});
  rp.max_range_m = p.optional<double>("max_range_m", sonar ? 6.0 : 40.0,
                                      {.min = 0.0, .max = 1e5, .min_exclusive = true});
  rp.range_sigma_m = p.optional<double>("range_sigma_m", sonar ? 0.01 : 0.02, {.min = 0.0, .max = 100.0});
  rp.dropout_probability = p.optional<double>("dropout_probability", 0.0, {.min = 0.0, .max = 1.0});
  const Vec3 direction = p.optional<Vec3>("direction_body", sonar ? Vec3::UnitX() : Vec3(-Vec3::UnitZ()));
  if (!(direction.norm() > 1e-9)) throw InputError(p.location(), "direction_body must not be zero");
  rp.mount.p_m = p.optional<Vec3>("mount_position_m", Vec3::Zero(), {.min = -100.0, .max = 100.0});
  rp.mount.q = Quat::FromTwoVectors(Vec3::UnitX(), direction.normalized());
  sensor_ = at(p.location(), [&] { return std::make_unique<RangeSensor>(rp); });
}

void RangeSensorModule::register_states(runtime::Registry& reg, const std::string& prefix) {
  reg.add_fields(prefix + ".nearest_kind", nearest_kind_, runtime::VariableKind::kState, "",
                 "kind of the nearest surface (0 building, 1 ground, 2 obstacle, 3 power line, "
                 "4 actor; -1 none)",
                 false);
}

void RangeSensorModule::initialize(const runtime::InitContext& ctx) { rng_.seed(ctx.seed); }

void RangeSensorModule::step(const runtime::StepContext&) {
  const RangeReading r = sensor_->measure(body_pose(truth_.get()), scene_, rng_);
  out_.value() = r.measurement;
  nearest_kind_ = r.nearest ? static_cast<int>(hit_kind(r.nearest->kind)) : -1;
}

// ---- camera -------------------------------------------------------------------------------

CameraModule::CameraModule(runtime::ModuleSpec& spec)
    : runtime::Module(spec.name),
      truth_(declare_input<msg::VehicleTruth>("truth", "", "vehicle ground truth (camera pose)")),
      scene_(find_world(spec)) {
  MapReader& p = spec.params;
  CameraParams cp;
  cp.width = p.optional<int>("width", 320, {.min = 1, .max = 8192});
  cp.height = p.optional<int>("height", 240, {.min = 1, .max = 8192});
  cp.hfov_rad = deg_to_rad(p.optional<double>("hfov_deg", 90.0, {.min = 0.0, .max = 180.0, .min_exclusive = true, .max_exclusive = true}));
  if (auto v = p.maybe<double>("vfov_deg", {.min = 0.0, .max = 180.0, .min_exclusive = true, .max_exclusive = true})) {
    cp.vfov_rad = deg_to_rad(*v);
  }
  cp.max_range_m = p.optional<double>("max_range_m", 500.0, {.min = 0.0, .min_exclusive = true});
  cp.mount = read_mount(p);
  const double sun_az = deg_to_rad(p.optional<double>("sun_azimuth_deg", 143.0, {.min = -360.0, .max = 360.0}));
  const double sun_el = deg_to_rad(p.optional<double>("sun_elevation_deg", 60.0, {.min = -90.0, .max = 90.0}));
  cp.sun_direction_enu = Vec3(std::sin(sun_az) * std::cos(sun_el), std::cos(sun_az) * std::cos(sun_el), std::sin(sun_el));
  cp.ambient = p.optional<double>("ambient", 0.35, {.min = 0.0, .max = 1.0});
  cp.shadows = p.optional<bool>("shadows", true);
  write_every_n_frames_ = p.optional<int>("write_every_n_frames", 1, {.min = 0});
  output_dir_ = read_output_dir(p, spec.name, spec.out_dir);
  const std::string images = p.choice("images", {"both", "rgb", "depth"}, "both");
  write_rgb_ = images != "depth";
  write_depth_ = images != "rgb";
  renderer_ = at(p.location(), [&] { return std::make_unique<CameraRenderer>(cp); });
}

void CameraModule::register_states(runtime::Registry& reg, const std::string& prefix) {
  using runtime::VariableKind;
  reg.add_fields(prefix + ".frames_rendered", frames_rendered_, VariableKind::kState, "", "frames rendered", false);
  reg.add_fields(prefix + ".frames_written", frames_written_, VariableKind::kState, "", "frames written as PNG", false);
}

void CameraModule::initialize(const runtime::InitContext&) {
  frames_rendered_ = frames_written_ = 0;
  if (write_every_n_frames_ > 0) {
    std::error_code ec;
    std::filesystem::create_directories(output_dir_, ec);
    if (ec) throw InputError(fmt::format("camera {}: output_dir {}: {}", name(), output_dir_.string(), ec.message()));
  }
}

void CameraModule::step(const runtime::StepContext&) {
  renderer_->render(body_pose(truth_.get()), scene_);
  ++frames_rendered_;
  if (write_every_n_frames_ == 0 || (frames_rendered_ - 1) % write_every_n_frames_ != 0) return;
  // PNG export allocates (libpng, paths); only on the frames selected above.
  const int w = renderer_->params().width, h = renderer_->params().height;
  const int frame = frames_rendered_ - 1;
  if (write_rgb_) write_png_rgb(output_dir_ / fmt::format("rgb_{:06d}.png", frame), w, h, renderer_->rgb());
  if (write_depth_) {
    write_png_depth_mm(output_dir_ / fmt::format("depth_{:06d}.png", frame), w, h, renderer_->depth_m());
  }
  ++frames_written_;
}

}  // namespace canyon::models::ranging
