#include "app/scenario/dataset_spec.hpp"

#include "app/scenario/sensor_timing_keys.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "app/infra/errors.hpp"
#include "app/infra/files.hpp"
#include "app/scenario/yaml_reader.hpp"
#include "sim/scene_builder.hpp"

namespace sm7::app {
namespace fs = std::filesystem;
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError(path + ": cannot be read");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A number, or [lo, hi] with lo <= hi, each inside [min, max].
Range read_range(const YamlValue& v, double min, double max, const std::string& unit) {
  if (!v.is_sequence()) {
    const double x = v.number_in(min, max, false, false, unit);
    return {x, x};
  }
  const auto items = v.sequence();
  if (items.size() != 2) v.fail("a number or [lo, hi]");
  Range r{items[0].number_in(min, max, false, false, unit),
          items[1].number_in(min, max, false, false, unit)};
  if (r.lo > r.hi) v.fail("[lo, hi] with lo <= hi");
  return r;
}

void read_range_key(const YamlValue& map, const std::string& key, Range& r, double min, double max,
                    const std::string& unit) {
  if (const auto v = map.find(key)) r = read_range(*v, min, max, unit);
}

// Paths in a spec are relative to the spec's folder.
std::string relative_to(const std::string& spec_path, const std::string& path) {
  const fs::path p(path);
  if (p.is_absolute()) return path;
  return (fs::path(spec_path).parent_path() / p).lexically_normal().string();
}

void read_poses(const YamlValue& v, DatasetSpec& s) {
  const std::string mode = v.at("mode").string();
  if (mode == "joint_limits") {
    s.pose_mode = PoseMode::kJointLimits;
    read_range_key(v, "theta1_deg", s.theta1_deg, -110, 110, "degrees (the SM7's limits)");
    read_range_key(v, "theta2_deg", s.theta2_deg, -145, 145, "degrees (the SM7's limits)");
    read_range_key(v, "d3_mm", s.d3_mm, 0, 200, "mm (the SM7's limits)");
    read_range_key(v, "tool_yaw_deg", s.tool_yaw_deg, -180, 180, "degrees");
  } else if (mode == "trajectory") {
    s.pose_mode = PoseMode::kTrajectory;
    const auto list = v.find("scenarios");
    if (list) {
      const auto items = list->sequence();
      if (items.empty()) list->fail("a list of at least one scenario file");
      for (const auto& item : items)
        s.trajectory_files.push_back(relative_to(s.file, item.string()));
    } else {
      s.trajectory_files.push_back(s.scene_file);
    }
    for (const auto& f : s.trajectory_files) s.trajectories.push_back(load_scenario(f));
  } else {
    v.at("mode").fail("joint_limits or trajectory");
  }
  v.expect_no_other_keys();
}

void read_cameras(const YamlValue& v, DatasetSpec& s) {
  s.position_jitter_mm = v.number_or("position_jitter_mm", 0.0);
  if (s.position_jitter_mm < 0 || s.position_jitter_mm > 500) {
    v.at("position_jitter_mm").number_in(0, 500, false, false, "mm");
  }
  s.look_at_jitter_mm = v.number_or("look_at_jitter_mm", 0.0);
  if (s.look_at_jitter_mm < 0 || s.look_at_jitter_mm > 500) {
    v.at("look_at_jitter_mm").number_in(0, 500, false, false, "mm");
  }
  read_range_key(v, "fovy_scale", s.fovy_scale, 0.5, 2.0, "(times each camera's fovy_deg)");
  if (const auto res = v.find("resolution_px")) {
    // Calibrated intrinsics and distortion belong to their camera's own resolution and focal length.
    for (const auto& c : s.scene.cameras)
      if (c.intrinsics || !c.distortion.is_zero())
        res->fail("no resolution_px: camera '" + c.name +
                  "' has calibrated intrinsics or distortion, which hold for its own resolution");
    const auto wh = res->sequence();
    if (wh.size() != 2) res->fail("[width, height] in pixels");
    const int w = static_cast<int>(wh[0].integer_in(16, sim::kMaxImageSidePx)),
              h = static_cast<int>(wh[1].integer_in(16, sim::kMaxImageSidePx));
    check_pixel_budget(w, h, *res);
    for (auto& c : s.scene.cameras) c.width_px = w, c.height_px = h;
  }
  for (const auto& c : s.scene.cameras) {
    if (c.fovy_deg * s.fovy_scale.hi >= 179.0)
      v.at("fovy_scale").fail("a scale that keeps every fovy_deg below 179");
    if ((c.intrinsics || !c.distortion.is_zero()) &&
        (s.fovy_scale.lo != 1.0 || s.fovy_scale.hi != 1.0))
      v.at("fovy_scale")
          .fail("no fovy_scale: camera '" + c.name +
                "' has calibrated intrinsics or distortion, which hold for its own "
                "focal length");
  }
  v.expect_no_other_keys();
}

void read_optional_range(const YamlValue& map, const std::string& key, std::optional<Range>& r,
                         double min, double max, const std::string& unit) {
  if (const auto v = map.find(key)) r = read_range(*v, min, max, unit);
}

// The timing keys of `sensor` (TimingSpec).
void read_sensor_timing(const YamlValue& v, DatasetSpec& s) {
  TimingSpec& t = s.timing;
  read_optional_range(v, "exposure_ms", t.exposure_ms, 0, kMaxLatencyMs, "ms");
  read_optional_range(v, "line_time_us", t.line_time_us, 0, kMaxLineTimeUs, "us");
  read_optional_range(v, "latency_ms", t.latency_ms, 0, kMaxLatencyMs, "ms");
  if (const auto k = v.find("frame_rate_hz"))
    t.frame_rate_hz = k->number_in(0, kMaxFrameRateHz, true, false, "Hz");
  if (const auto k = v.find("subframes"))
    t.subframes = static_cast<int>(k->integer_in(1, kMaxSubframes));
  if (const auto k = v.find("band_rows"))
    t.band_rows = static_cast<int>(k->integer_in(1, sim::kMaxImageSidePx));
}

void read_sensor(const YamlValue& v, DatasetSpec& s) {
  read_range_key(v, "read_noise_dn", s.read_noise_dn, 0, 64, "DN");
  read_range_key(v, "shot_noise_gain_dn", s.shot_noise_gain_dn, 0, 10, "DN per electron");
  read_range_key(v, "blur_sigma_px", s.blur_sigma_px, 0, 20, "px");
  read_sensor_timing(v, s);
  v.expect_no_other_keys();
}

// Every camera's frame fits its period at the largest draws: the exposure, and a rolling shutter's
// readout with it, last no longer than 1000 / frame_rate_hz. A failure names the spec's key that
// makes it so: the timing key, else frame_rate_hz, else the resolution that made the rows.
void check_timing(const YamlValue& root, const DatasetSpec& s) {
  const TimingSpec& t = s.timing;
  const auto fail = [&](const char* key, const std::string& expected) {
    const auto sensor = root.find("sensor");
    if (sensor && sensor->find(key)) sensor->at(key).fail(expected);
    if (sensor && sensor->find("frame_rate_hz")) sensor->at("frame_rate_hz").fail(expected);
    if (const auto cameras = root.find("cameras"); cameras && cameras->find("resolution_px"))
      cameras->at("resolution_px").fail(expected);
    throw UserError(s.file + ": scene: " + s.scene_file + "'s camera timing: expected " + expected);
  };
  for (int c = 0; c < static_cast<int>(s.scene.cameras.size()); ++c) {
    const sim::CameraSpec& cam = s.scene.cameras[c];
    sim::SensorTiming longest = sensor_timing(s.scene, c);
    if (t.frame_rate_hz) longest.frame_rate_hz = *t.frame_rate_hz;
    if (t.exposure_ms) longest.exposure_ms = t.exposure_ms->hi;
    if (t.line_time_us) longest.line_time_us = t.line_time_us->hi;
    const double period_ms = longest.period_ms();
    if (longest.exposure_ms > period_ms) {
      std::ostringstream m;
      m << "an exposure no longer than the frame period of camera '" << cam.name
        << "', 1000 / frame_rate_hz = " << period_ms << " ms (the largest draw is "
        << longest.exposure_ms << " ms)";
      fail("exposure_ms", m.str());
    }
    const double span_ms = longest.frame_span_ms(cam.height_px);
    if (longest.line_time_us > 0.0 && span_ms > period_ms) {
      std::ostringstream m;
      m << "a line time whose readout fits the frame period of camera '" << cam.name << "': ("
        << cam.height_px << " - 1) rows x line_time_us + exposure_ms = " << span_ms
        << " ms at the largest draws, longer than 1000 / frame_rate_hz = " << period_ms << " ms";
      fail("line_time_us", m.str());
    }
    // A distorted camera's BOP files are its rectified view, rendered as an ideal camera: its rows
    // are not the sensor's, so a rolling shutter's rows could not be timed in it.
    if (longest.line_time_us > 0.0 && !cam.distortion.is_zero())
      fail("line_time_us",
           "0 (a global shutter): camera '" + cam.name +
               "' is distorted, and its rectified view's rows are not the sensor's rows");
  }
}

void read_motion(const YamlValue& v, DatasetSpec& s) {
  ArmVelocitySpec& m = s.motion;
  m.enabled = true;
  read_range_key(v, "theta1_deg_per_s", m.theta1_deg_per_s, -kMaxDatasetJointSpeedDegPerS,
                 kMaxDatasetJointSpeedDegPerS, "degrees per second");
  read_range_key(v, "theta2_deg_per_s", m.theta2_deg_per_s, -kMaxDatasetJointSpeedDegPerS,
                 kMaxDatasetJointSpeedDegPerS, "degrees per second");
  read_range_key(v, "d3_mm_per_s", m.d3_mm_per_s, -kMaxDatasetD3SpeedMmPerS,
                 kMaxDatasetD3SpeedMmPerS, "mm per second");
  read_range_key(v, "theta4_deg_per_s", m.theta4_deg_per_s, -kMaxDatasetJointSpeedDegPerS,
                 kMaxDatasetJointSpeedDegPerS, "degrees per second");
  v.expect_no_other_keys();
}

std::vector<sim::TextureKind> read_textures(const YamlValue& v) {
  const auto items = v.sequence();
  if (items.empty()) v.fail("a list of at least one of checker, stripes, gradient, noise");
  std::vector<sim::TextureKind> kinds;
  for (const auto& item : items) {
    sim::TextureKind kind;
    if (!sim::parse_texture_kind(item.string(), kind))
      item.fail("checker, stripes, gradient or noise");
    if (std::find(kinds.begin(), kinds.end(), kind) != kinds.end()) item.fail("each texture once");
    kinds.push_back(kind);
  }
  return kinds;
}

void read_appearance(const YamlValue& v, DatasetSpec& s) {
  AppearanceSpec& a = s.appearance;
  a.enabled = true;
  if (const auto t = v.find("floor_textures")) a.floor_textures = read_textures(*t);
  if (const auto t = v.find("background_textures")) a.background_textures = read_textures(*t);
  read_range_key(v, "texture_period_px", a.texture_period_px, 2, sim::kTextureSidePx,
                 "px (of the 256 px texture)");
  if (const auto t = v.find("tag_side_mm")) {
    a.tag_size = true;
    a.tag_side_mm = read_range(*t, 30, 150, "mm (the tag face's side, white border included)");
  }
  if (const auto k = v.find("key_light")) {
    a.key_light = true;
    read_range_key(*k, "azimuth_deg", a.key_light_azimuth_deg, -180, 180, "degrees");
    read_range_key(*k, "elevation_deg", a.key_light_elevation_deg, 5, 90,
                   "degrees above the horizon");
    read_range_key(*k, "diffuse", a.key_light_diffuse, 0, 1, "(the light's grey level)");
    k->expect_no_other_keys();
  }
  if (const auto c = v.find("color")) {
    const std::string color = c->string();
    if (color != "grey" && color != "rgb") c->fail("grey or rgb");
    a.rgb = color == "rgb";
  }
  v.expect_no_other_keys();
}

sim::ObstacleShape read_shape(const YamlValue& v) {
  const std::string name = v.string();
  if (name == "box") return sim::ObstacleShape::kBox;
  if (name == "sphere") return sim::ObstacleShape::kSphere;
  if (name == "cylinder") return sim::ObstacleShape::kCylinder;
  v.fail("box, sphere or cylinder");
}

void read_obstacles(const YamlValue& v, DatasetSpec& s) {
  const YamlValue count = v.at("count");
  if (count.is_sequence()) {
    const auto items = count.sequence();
    if (items.size() != 2) count.fail("a whole number or [min, max]");
    s.count_min = static_cast<int>(items[0].integer_in(0, 8));
    s.count_max = static_cast<int>(items[1].integer_in(0, 8));
    if (s.count_min > s.count_max) count.fail("[min, max] with min <= max");
  } else {
    s.count_min = s.count_max = static_cast<int>(count.integer_in(0, 8));
  }
  if (const auto shapes = v.find("shapes")) {
    s.shapes.clear();
    const auto items = shapes->sequence();
    if (items.empty()) shapes->fail("a list of at least one of box, sphere, cylinder");
    for (const auto& item : items) s.shapes.push_back(read_shape(item));
  }
  read_range_key(v, "size_mm", s.size_mm, 1, 2000, "mm");
  read_range_key(v, "distance_mm", s.distance_mm, 1, 5000, "mm");
  read_range_key(v, "lateral_offset", s.lateral_offset, 0, 3, "(1 = the silhouettes just touch)");
  read_range_key(v, "grey", s.grey, 0, 1, "(albedo)");
  s.occluded_share = v.number_or("occluded_share", 0.0);
  if (s.occluded_share < 0 || s.occluded_share > 1)
    v.at("occluded_share").number_in(0, 1, false, false, "");
  if (s.occluded_share > 0 && s.count_max == 0) {
    v.at("count").fail(
        "at least one obstacle when occluded_share > 0 (an occluded sample needs an occluder)");
  }
  // An obstacle in front of the tag must clear the tag plate: its bounding radius (half the space
  // diagonal of a box of the smallest size) plus the tag's half-diagonal must fit in the distance.
  const double min_radius = 0.5 * s.size_mm.lo;  // the smallest possible bounding radius (a sphere)
  const double tag_half_diagonal = sim::kTagFaceHalfMm * s.max_tag_scale() * std::sqrt(2.0);
  if (s.count_max > 0 && s.distance_mm.hi <= min_radius + tag_half_diagonal + 5.0) {
    std::ostringstream m;
    m << s.file
      << ": obstacles.distance_mm: an obstacle can never be placed: even the smallest (size_mm "
      << s.size_mm.lo << ", bounding radius " << min_radius
      << " mm) would cut into the tag (half-diagonal " << tag_half_diagonal
      << " mm) at the largest distance " << s.distance_mm.hi
      << " mm; raise distance_mm or lower size_mm";
    throw UserError(m.str());
  }
  v.expect_no_other_keys();
}

}  // namespace

std::string shape_name(sim::ObstacleShape shape) {
  switch (shape) {
    case sim::ObstacleShape::kBox:
      return "box";
    case sim::ObstacleShape::kSphere:
      return "sphere";
    case sim::ObstacleShape::kCylinder:
      return "cylinder";
  }
  return "box";
}

DatasetSpec load_dataset_spec(const std::string& path) {
  const YamlValue root = YamlValue::load_file(path);
  DatasetSpec s;
  s.file = path;
  s.name = root.string_or("name", fs::path(path).stem().string());
  if (const auto seed = root.find("seed"))
    s.seed = static_cast<std::uint64_t>(seed->integer_in(0, static_cast<long>(kMaxSeed)));
  const YamlValue samples = root.at("samples");
  const long sample_count = samples.integer();  // checked before it is narrowed to int
  if (sample_count < 1 || sample_count > kMaxDatasetSamples) {
    samples.fail("a number of samples in [1, " + std::to_string(kMaxDatasetSamples) +
                 "] (zero samples make no dataset)");
  }
  s.samples = static_cast<int>(sample_count);
  s.scene_file = relative_to(path, root.at("scene").string());
  if (const std::string problem = file_problem(s.scene_file); !problem.empty())
    root.at("scene").fail("a scenario file (relative to the spec's folder; " + s.scene_file + ": " +
                          problem + ")");
  s.scene = load_scenario(s.scene_file);
  read_poses(root.at("poses"), s);
  if (const auto v = root.find("cameras")) read_cameras(*v, s);
  if (const auto v = root.find("lighting")) {
    read_range_key(*v, "headlight_scale", s.headlight_scale, 0.0, 3.0,
                   "(times the model's headlight)");
    v->expect_no_other_keys();
  }
  const vision::SensorModelParams base = s.scene.sensor;
  s.read_noise_dn = {base.read_noise_sigma_dn, base.read_noise_sigma_dn};
  s.shot_noise_gain_dn = {base.shot_noise_gain_dn, base.shot_noise_gain_dn};
  s.blur_sigma_px = {base.defocus_blur_sigma_px, base.defocus_blur_sigma_px};
  if (const auto v = root.find("sensor")) read_sensor(*v, s);
  if (const auto v = root.find("motion")) read_motion(*v, s);
  check_timing(root, s);
  if (const auto v = root.find("appearance")) read_appearance(*v, s);  // before: the tag's size
  if (const auto v = root.find("obstacles")) read_obstacles(*v, s);
  root.expect_no_other_keys();
  return s;
}

bool DatasetSpec::timed() const {
  if (timing.any() || motion.enabled) return true;
  for (int c = 0; c < static_cast<int>(scene.cameras.size()); ++c) {
    const sim::SensorTiming t = sensor_timing(scene, c);
    if (!t.instantaneous() || t.latency_ms != 0.0 || t.encoder_latency_ms != 0.0) return true;
  }
  return false;
}

double DatasetSpec::max_tag_scale() const {
  return appearance.tag_size ? appearance.tag_side_mm.hi / (2.0 * sim::kTagFaceHalfMm) : 1.0;
}

std::string dataset_spec_identity_text(const DatasetSpec& spec) {
  // The spec as a YAML tree without `samples`, emitted again (so neither the count nor comments and
  // layout count), then the files it refers to as they are.
  YAML::Node root;
  try {
    root = YAML::LoadFile(spec.file);
  } catch (const YAML::Exception& e) {
    throw UserError(spec.file + ": cannot be read (" + e.what() + ")");
  }
  root.remove("samples");
  YAML::Emitter emitted;
  emitted << root;
  std::string all = emitted.c_str();
  all += '\0' + read_text(spec.scene_file);
  for (const auto& f : spec.trajectory_files) all += '\0' + read_text(f);
  return all;
}

}  // namespace sm7::app
