#include "app/dataset/draws.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include <Eigen/Geometry>

#include "app/infra/errors.hpp"
#include "controller/sm7_kinematics.hpp"
#include "core/units.hpp"
#include "sim/camera_geometry.hpp"
#include "sim/tag_geometry.hpp"

namespace sm7::app {
namespace {

using Json = nlohmann::ordered_json;
constexpr int kPoseTries = 1000;
constexpr int kPlacementTries = 200;
// Clearances (mm): an obstacle may not come nearer than this to the tag plate (beyond the plate's
// half-diagonal) or to a camera's centre (the near plane is 10 mm).
constexpr double kTagClearanceMm = 5.0;
constexpr double kCameraClearanceMm = 50.0;
const double kTagHalfDiagonalMm = sim::kTagFaceHalfMm * std::sqrt(2.0);  // times the tag's scale

double bounding_radius(const sim::ObstacleSpec& o) {
  const Eigen::Vector3d& h = o.half_size_mm;
  switch (o.shape) {
    case sim::ObstacleShape::kBox:
      return h.norm();
    case sim::ObstacleShape::kSphere:
      return h.x();
    case sim::ObstacleShape::kCylinder:
      return std::hypot(h.x(), h.z());
  }
  return h.norm();
}

// The smallest half-extent of the obstacle's silhouette as placed across a line of sight (box: its
// x-y face towards the camera; cylinder: its axis across the line of sight).
double silhouette_half(const sim::ObstacleSpec& o) {
  const Eigen::Vector3d& h = o.half_size_mm;
  switch (o.shape) {
    case sim::ObstacleShape::kBox:
      return std::min(h.x(), h.y());
    case sim::ObstacleShape::kSphere:
      return h.x();
    case sim::ObstacleShape::kCylinder:
      return std::min(h.x(), h.z());
  }
  return h.x();
}

std::string sample_key(const DatasetSpec& spec, int index, const std::string& key) {
  return spec.file + ": " + key + ": sample " + std::to_string(index) + ": ";
}

// A frame whose z is `axis`, x horizontal where possible.
Eigen::Matrix3d frame_with_z(const Eigen::Vector3d& axis) {
  Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(axis);
  if (side.norm() < 1e-9) side = Eigen::Vector3d::UnitX();
  Eigen::Matrix3d R;
  R.col(2) = axis.normalized();
  R.col(0) = side.normalized();
  R.col(1) = R.col(2).cross(R.col(0));
  return R;
}

double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

namespace {

// The dataset's draws of one purpose for one sample: a counter-based generator (core/random.hpp)
// seeded with derive_seed(spec seed, {index, stream}), so every platform draws the same numbers.
class Draws {
 public:
  Draws(const DatasetSpec& spec, int index, DrawStream stream)
      : rng_(derive_seed(
            spec.seed, {static_cast<std::uint64_t>(index), static_cast<std::uint64_t>(stream)})) {}
  double uniform() { return rng_.uniform(); }
  double in(const Range& r) { return r.lo == r.hi ? r.lo : r.lo + (r.hi - r.lo) * uniform(); }
  double symmetric(double half) { return half * (2.0 * uniform() - 1.0); }
  int integer(int lo, int hi) {  // inclusive
    return lo + std::min(hi - lo, static_cast<int>(uniform() * (hi - lo + 1)));
  }
  Eigen::Vector3d unit_vector() {
    for (;;) {
      const Eigen::Vector3d v(symmetric(1), symmetric(1), symmetric(1));
      if (v.norm() > 1e-3 && v.norm() <= 1.0) return v.normalized();
    }
  }

 private:
  CounterRng rng_;
};

}  // namespace

// Shapes, sizes and roles; positions come after the pose.
std::vector<ObstacleDraw> draw_obstacles(const DatasetSpec& spec, int index, int camera_count) {
  Draws d(spec, index, DrawStream::kObstacles);
  const bool occluded = d.uniform() < spec.occluded_share;
  int count = d.integer(spec.count_min, spec.count_max);
  if (occluded) count = std::max(count, 1);
  std::vector<ObstacleDraw> out;
  for (int k = 0; k < count; ++k) {
    ObstacleDraw o;
    o.spec.name = "dataset_obstacle_" + std::to_string(k);
    o.spec.shape = spec.shapes[d.integer(0, static_cast<int>(spec.shapes.size()) - 1)];
    const double a = d.in(spec.size_mm), b = d.in(spec.size_mm), c = d.in(spec.size_mm);
    switch (o.spec.shape) {
      case sim::ObstacleShape::kBox:
        o.spec.half_size_mm = 0.5 * Eigen::Vector3d(a, b, c);
        break;
      case sim::ObstacleShape::kSphere:
        o.spec.half_size_mm = 0.5 * Eigen::Vector3d(a, a, a);
        break;
      case sim::ObstacleShape::kCylinder:
        o.spec.half_size_mm = 0.5 * Eigen::Vector3d(a, a, b);
        break;
    }
    o.spec.grey = d.in(spec.grey);
    // The first obstacle of an occluded sample crosses a line of sight; the others do with odds
    // 1/2.
    o.occluder = occluded && (k == 0 || d.uniform() < 0.5);
    o.camera = o.occluder ? d.integer(0, camera_count - 1) : -1;
    out.push_back(o);
  }
  return out;
}

std::vector<sim::CameraSpec> draw_cameras(const DatasetSpec& spec, int index) {
  Draws d(spec, index, DrawStream::kCameras);
  std::vector<sim::CameraSpec> cameras = spec.scene.cameras;
  for (auto& c : cameras) {
    for (int i = 0; i < 3; ++i) c.position_mm[i] += d.symmetric(spec.position_jitter_mm);
    for (int i = 0; i < 3; ++i) c.look_at_mm[i] += d.symmetric(spec.look_at_jitter_mm);
    c.fovy_deg *= d.in(spec.fovy_scale);
  }
  return cameras;
}

vision::SensorModelParams draw_sensor(const DatasetSpec& spec, int index) {
  Draws d(spec, index, DrawStream::kSensorLevels);
  vision::SensorModelParams p;
  p.read_noise_sigma_dn = d.in(spec.read_noise_dn);
  p.shot_noise_gain_dn = d.in(spec.shot_noise_gain_dn);
  p.defocus_blur_sigma_px = d.in(spec.blur_sigma_px);
  return p;
}

// A pose within the spec's ranges that puts the whole tag inside every camera's image (P at least
// the tag's projected half-diagonal from the border), or a step of a scenario trajectory.
controller::JointSet draw_pose(const DatasetSpec& spec, int index, const sim::World& world,
                               double tag_scale, Json& source) {
  Draws d(spec, index, DrawStream::kPose);
  if (spec.pose_mode == PoseMode::kTrajectory) {
    const int s = d.integer(0, static_cast<int>(spec.trajectories.size()) - 1);
    const auto& steps = spec.trajectories[s].trajectory;
    const int step = d.integer(0, static_cast<int>(steps.size()) - 1);
    source = {{"mode", "trajectory"}, {"scenario", spec.trajectories[s].name}, {"step", step}};
    return steps[step];
  }
  std::vector<sim::CameraGeometry> cams;
  for (int c = 0; c < world.camera_count(); ++c) cams.push_back(sim::camera_geometry(world, c));
  const auto limits = controller::sm7_joint_limits();
  for (int attempt = 0; attempt < kPoseTries; ++attempt) {
    controller::JointSet q;
    q.theta1_rad = d.in(spec.theta1_deg) * kRadPerDeg;
    q.theta2_rad = d.in(spec.theta2_deg) * kRadPerDeg;
    q.d3_mm = d.in(spec.d3_mm);
    const double yaw = d.in(spec.tool_yaw_deg) * kRadPerDeg;
    q.theta4_rad = controller::wrap_angle_rad(yaw - q.theta1_rad - q.theta2_rad);
    if (!limits.contains(q)) continue;
    const Eigen::Vector3d p = controller::forward_kinematics(q);
    bool ok = true;
    for (const auto& g : cams) {
      const Eigen::Vector3d p_C = g.to_camera(p);
      const auto px = g.project(p);
      const double margin = g.fy_px * kTagHalfDiagonalMm * tag_scale / std::max(p_C.z(), 1.0);
      ok = ok && px && px->x() >= margin && px->y() >= margin &&
           px->x() <= g.width_px - 1 - margin && px->y() <= g.height_px - 1 - margin;
    }
    if (!ok) continue;
    source = {{"mode", "joint_limits"}, {"attempts", attempt + 1}};
    return q;
  }
  throw UserError(
      sample_key(spec, index, "poses") + "no pose in " + std::to_string(kPoseTries) +
      " draws puts the tag inside every camera's image; widen the joint ranges or tool_yaw_deg, or "
      "check the scene's cameras");
}

// Occluders stand distance_mm from the tag towards their camera, off the line of sight by
// lateral_offset × (the offset at which the silhouettes of obstacle and tag just touch), so the tag
// is hidden partly or fully. Distractors stand distance_mm from the tag in a random direction,
// clear of every camera's view of the tag.
void place_obstacles(const DatasetSpec& spec, int index,
                     const std::vector<sim::CameraGeometry>& cams, const Eigen::Vector3d& tag_mm,
                     double tag_scale, std::vector<ObstacleDraw>& obstacles) {
  Draws d(spec, index, DrawStream::kPlacement);
  const double tag_half_diagonal_mm = kTagHalfDiagonalMm * tag_scale;
  const double tag_black_half_mm = sim::kTagBlackHalfMm * tag_scale;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    ObstacleDraw& o = obstacles[k];
    const double r_bound = bounding_radius(o.spec);
    bool placed = false;
    for (int attempt = 0; attempt < kPlacementTries && !placed; ++attempt) {
      const double dist = d.in(spec.distance_mm);
      if (o.occluder) {
        const Eigen::Vector3d to_cam = cams[o.camera].p_WC_mm - tag_mm;
        const double D = to_cam.norm();
        const Eigen::Matrix3d F = frame_with_z(to_cam);  // z towards the camera
        const double u = d.in(spec.lateral_offset), phi = 2.0 * std::numbers::pi * d.uniform();
        if (dist - r_bound < tag_half_diagonal_mm + kTagClearanceMm ||
            D - dist < r_bound + kCameraClearanceMm)
          continue;
        const double touch = silhouette_half(o.spec) + tag_black_half_mm * (D - dist) / D;
        o.p_W_mm = tag_mm + dist * F.col(2) +
                   u * touch * (std::cos(phi) * F.col(0) + std::sin(phi) * F.col(1));
        o.R_WB = F;
        if (o.spec.shape == sim::ObstacleShape::kCylinder)
          o.R_WB << F.col(0), -F.col(2), F.col(1);  // axis across
        o.distance_mm = dist;
        o.lateral_offset = u;
        placed = true;
      } else {
        const Eigen::Vector3d p = tag_mm + dist * d.unit_vector();
        const double yaw = 2.0 * std::numbers::pi * d.uniform();
        bool clear = (p - tag_mm).norm() - r_bound >= tag_half_diagonal_mm + kTagClearanceMm;
        for (const auto& g : cams) {
          clear = clear && (p - g.p_WC_mm).norm() > r_bound + kCameraClearanceMm &&
                  distance_to_segment(p, tag_mm, g.p_WC_mm) >
                      r_bound + tag_half_diagonal_mm + kTagClearanceMm;
        }
        if (!clear) continue;
        o.p_W_mm = p;
        o.R_WB = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        o.distance_mm = dist;
        placed = true;
      }
    }
    if (!placed) {
      std::ostringstream m;
      m << sample_key(spec, index, "obstacles") << "obstacle " << k << " ("
        << shape_name(o.spec.shape) << ", bounding radius " << r_bound
        << " mm) could not be placed in " << kPlacementTries << " draws: at "
        << "distance_mm [" << spec.distance_mm.lo << ", " << spec.distance_mm.hi
        << "] it always cuts into the tag"
        << (o.occluder ? " or a camera" : ", a camera or a camera's view of the tag")
        << "; lower size_mm or change distance_mm";
      throw UserError(m.str());
    }
  }
}

double draw_headlight_scale(const DatasetSpec& spec, int index) {
  Draws light(spec, index, DrawStream::kLighting);
  return light.in(spec.headlight_scale);
}

std::uint64_t image_noise_seed(const DatasetSpec& spec, int index, int camera, int channel) {
  return derive_seed(spec.seed, {static_cast<std::uint64_t>(index),
                                 static_cast<std::uint64_t>(DrawStream::kImageNoise),
                                 static_cast<std::uint64_t>(camera),
                                 static_cast<std::uint64_t>(channel)});
}

namespace {

sim::TextureParams draw_texture(const DatasetSpec& spec, const std::vector<sim::TextureKind>& kinds,
                                Draws& d) {
  sim::TextureParams t;
  t.kind = kinds[d.integer(0, static_cast<int>(kinds.size()) - 1)];
  for (int c = 0; c < 3; ++c) t.colour_a[c] = d.uniform();
  for (int c = 0; c < 3; ++c) t.colour_b[c] = d.uniform();
  t.period_px = d.in(spec.appearance.texture_period_px);
  t.angle_deg = 180.0 * d.uniform();
  t.seed = static_cast<std::uint64_t>(d.uniform() * 0x1.0p53);
  return t;
}

}  // namespace

AppearanceDraw draw_appearance(const DatasetSpec& spec, int index) {
  AppearanceDraw out;
  const AppearanceSpec& a = spec.appearance;
  if (!a.enabled) return out;
  Draws d(spec, index, DrawStream::kAppearance);
  // Always the same number of draws in the same order, whatever is asked for, so that a key added
  // to `appearance` does not change what the others draw.
  const sim::TextureParams floor =
      draw_texture(spec, a.floor_textures.empty() ? std::vector{sim::TextureKind::kChecker}
                                                  : a.floor_textures,
                   d);
  const sim::TextureParams background =
      draw_texture(spec, a.background_textures.empty() ? std::vector{sim::TextureKind::kChecker}
                                                       : a.background_textures,
                   d);
  const double side_mm = d.in(a.tag_side_mm);
  const double azimuth = d.in(a.key_light_azimuth_deg), elevation = d.in(a.key_light_elevation_deg);
  const double diffuse = d.in(a.key_light_diffuse);
  if (!a.floor_textures.empty()) out.floor = floor;
  if (!a.background_textures.empty()) out.background = background;
  if (a.tag_size) out.tag_scale = side_mm / (2.0 * sim::kTagFaceHalfMm);
  if (a.key_light) {
    const double az = azimuth * kRadPerDeg, el = elevation * kRadPerDeg;
    // The light comes from (azimuth, elevation) and travels the other way.
    out.key_light = sim::KeyLight{
        -Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)),
        diffuse};
    out.key_light_azimuth_deg = azimuth;
    out.key_light_elevation_deg = elevation;
  }
  return out;
}

sim::Appearance scene_appearance(const AppearanceDraw& draw) {
  sim::Appearance a;
  if (draw.floor) a.floor_texture_png = sim::procedural_texture_png(*draw.floor);
  if (draw.background) a.background_texture_png = sim::procedural_texture_png(*draw.background);
  a.key_light = draw.key_light;
  a.tag_scale = draw.tag_scale;
  return a;
}

TimingDraw draw_timing(const DatasetSpec& spec, int index, const std::vector<int>& heights_px) {
  TimingDraw out;
  // Always the same number of draws in the same order, whatever is asked for, so that a key added
  // does not change what the others draw (a range of one value takes lo, whatever the draw).
  Draws t(spec, index, DrawStream::kTiming);
  const auto draw = [&](const std::optional<Range>& r, double& value) {
    const double u = t.uniform();
    if (r) value = r->lo + (r->hi - r->lo) * u;
  };
  double exposure = 0, line_time = 0, latency = 0;
  draw(spec.timing.exposure_ms, exposure);
  draw(spec.timing.line_time_us, line_time);
  draw(spec.timing.latency_ms, latency);
  for (int c = 0; c < static_cast<int>(heights_px.size()); ++c) {
    sim::SensorTiming timing = sensor_timing(spec.scene, c);
    if (spec.timing.exposure_ms) timing.exposure_ms = exposure;
    if (spec.timing.line_time_us) timing.line_time_us = line_time;
    if (spec.timing.latency_ms) timing.latency_ms = latency;
    if (spec.timing.frame_rate_hz) timing.frame_rate_hz = *spec.timing.frame_rate_hz;
    if (spec.timing.subframes) timing.subframes = *spec.timing.subframes;
    if (spec.timing.band_rows) timing.band_rows = *spec.timing.band_rows;
    out.pose_time_ms = std::max(out.pose_time_ms, 0.5 * timing.frame_span_ms(heights_px[c]));
    out.cameras.push_back(timing);
  }
  Draws m(spec, index, DrawStream::kMotion);
  const ArmVelocitySpec& v = spec.motion;
  const Range* ranges[4] = {&v.theta1_deg_per_s, &v.theta2_deg_per_s, &v.d3_mm_per_s,
                            &v.theta4_deg_per_s};
  for (int i = 0; i < 4; ++i) {
    const double u = m.uniform();
    const double per_s = ranges[i]->lo + (ranges[i]->hi - ranges[i]->lo) * u;
    out.drawn_velocity[i] = per_s;
    out.joint_velocity[i] = i == 2 ? per_s : per_s * kRadPerDeg;  // d3 in mm/s
  }
  return out;
}

std::uint64_t image_noise_seed(const DatasetSpec& spec, int index, int camera) {
  return derive_seed(spec.seed, {static_cast<std::uint64_t>(index),
                                 static_cast<std::uint64_t>(DrawStream::kImageNoise),
                                 static_cast<std::uint64_t>(camera)});
}

}  // namespace sm7::app
