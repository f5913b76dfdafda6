#include "app/dataset/sample.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include <Eigen/Geometry>

#include "app/infra/errors.hpp"
#include "core/units.hpp"
#include "app/infra/json_util.hpp"
#include "core/gray_image.hpp"
#include "app/scenario/joint_fields.hpp"
#include "app/infra/png.hpp"
#include "app/rig/seed_streams.hpp"
#include "app/rig/sim_setup.hpp"
#include "controller/sm7_kinematics.hpp"
#include "sim/camera_geometry.hpp"
#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "sim/scene_builder.hpp"
#include "sim/tag_geometry.hpp"
#include "sim/visibility.hpp"
#include "sim/world.hpp"
#include "vision/sensor_model.hpp"

namespace sm7::app {
namespace {

using Json = nlohmann::ordered_json;
constexpr int kToolTag = 0;
constexpr int kPoseTries = 1000;
constexpr int kPlacementTries = 200;
// Clearances (mm): an obstacle may not come nearer than this to the tag plate (beyond the plate's
// half-diagonal) or to a camera's centre (the near plane is 10 mm).
constexpr double kTagClearanceMm = 5.0;
constexpr double kCameraClearanceMm = 50.0;
const double kTagHalfDiagonalMm = sim::kTagFaceHalfMm * std::sqrt(2.0);

// Streams of derived seeds for the dataset's draws, one per purpose (see app/seeds.hpp): adding a
// draw of one kind never shifts another. Values far from SeedStream's.
enum class DrawStream : std::uint64_t {
  kCameras = 1001,
  kLighting,
  kSensorLevels,
  kObstacles,
  kPose,
  kPlacement,
  kImageNoise
};

// A counter-based generator on mix64: the same numbers on every platform (no std:: distribution).
class Draws {
 public:
  Draws(const DatasetSpec& spec, int index, DrawStream stream)
      : state_(derive_seed(
            spec.seed, {static_cast<std::uint64_t>(index), static_cast<std::uint64_t>(stream)})) {}
  double uniform() {
    return static_cast<double>(mix64(state_ += 0x9E3779B97F4A7C15ULL) >> 11) * 0x1.0p-53;
  }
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
  std::uint64_t state_;
};

struct ObstacleDraw {
  sim::ObstacleSpec spec;
  bool occluder = false;  // put across a line of sight
  int camera = -1;        // occluder: the camera whose line of sight it crosses
  Eigen::Vector3d p_W_mm = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();
  double distance_mm = 0, lateral_offset = 0;
};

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
                               Json& source) {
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
      const double margin = g.fy_px * kTagHalfDiagonalMm / std::max(p_C.z(), 1.0);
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

// Occluders stand distance_mm from the tag towards their camera, off the line of sight by
// lateral_offset × (the offset at which the silhouettes of obstacle and tag just touch), so the tag
// is hidden partly or fully. Distractors stand distance_mm from the tag in a random direction,
// clear of every camera's view of the tag.
void place_obstacles(const DatasetSpec& spec, int index,
                     const std::vector<sim::CameraGeometry>& cams, const Eigen::Vector3d& tag_mm,
                     std::vector<ObstacleDraw>& obstacles) {
  Draws d(spec, index, DrawStream::kPlacement);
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
        const double u = d.in(spec.lateral_offset), phi = 2.0 * M_PI * d.uniform();
        if (dist - r_bound < kTagHalfDiagonalMm + kTagClearanceMm ||
            D - dist < r_bound + kCameraClearanceMm)
          continue;
        const double touch = silhouette_half(o.spec) + sim::kTagBlackHalfMm * (D - dist) / D;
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
        const double yaw = 2.0 * M_PI * d.uniform();
        bool clear = (p - tag_mm).norm() - r_bound >= kTagHalfDiagonalMm + kTagClearanceMm;
        for (const auto& g : cams) {
          clear = clear && (p - g.p_WC_mm).norm() > r_bound + kCameraClearanceMm &&
                  distance_to_segment(p, tag_mm, g.p_WC_mm) >
                      r_bound + kTagHalfDiagonalMm + kTagClearanceMm;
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

Json pixel_or_null(const std::optional<Eigen::Vector2d>& px) {
  return px ? to_json_vec(*px) : Json(nullptr);
}

Json point_json(const sim::World& world, const sim::CameraGeometry& g, int camera,
                const Eigen::Vector3d& p_mm, int tag_body) {
  const auto px = g.project(p_mm);
  const bool in_image = px && g.in_image(*px);
  Json j;
  j["position_mm"] = to_json_vec(p_mm);
  j["pixel_px"] = pixel_or_null(px);
  j["in_image"] = in_image;
  j["visible"] = in_image && sim::point_visible(world, camera, p_mm, tag_body);
  return j;
}


}  // namespace

vision::TagDetector make_dataset_detector() {
  vision::TagDetectorOptions options;
  options.expected_id = kToolTag;
  return vision::TagDetector(options);
}

SampleFiles make_sample(const DatasetSpec& spec, int index, vision::TagDetector& detector) {
  // Draws that shape the scene come first: the scene is built once per sample.
  sim::SceneSpec scene = scene_spec_for(spec.scene);
  scene.obstacles.clear();
  scene.target_marker = false;
  scene.cameras = draw_cameras(spec, index);
  {
    Draws light(spec, index, DrawStream::kLighting);
    scene.headlight_scale = light.in(spec.headlight_scale);
  }
  const vision::SensorModelParams sensor_params = draw_sensor(spec, index);
  std::vector<ObstacleDraw> obstacles =
      draw_obstacles(spec, index, static_cast<int>(scene.cameras.size()));
  for (const auto& o : obstacles) scene.obstacles.push_back(o.spec);

  sim::World world(scene);
  world.forward();
  Json pose_source;
  const controller::JointSet command = draw_pose(spec, index, world, pose_source);

  // The robot reaches the pose through physics, obstacles parked.
  sim::SimRobot robot(world);
  const sim::MoveResult move = robot.move_to(to_sim(command));
  world.forward();
  const controller::JointSet encoders = from_sim(move.encoders);
  const sim::TagPose tag = sim::tag_pose(world, sim::kToolTagGeom);
  const int tag_geom = world.geom_id(sim::kToolTagGeom);
  std::vector<sim::CameraGeometry> cams;
  for (int c = 0; c < world.camera_count(); ++c) cams.push_back(sim::camera_geometry(world, c));

  // Segmentation without occluders: the tag's full (amodal) mask in each camera.
  sim::Renderer renderer(world);
  std::vector<std::vector<int>> unoccluded;
  for (int c = 0; c < world.camera_count(); ++c) unoccluded.push_back(renderer.render_geom_ids(c));

  place_obstacles(spec, index, cams, tag.centre_mm, obstacles);
  std::map<int, int> obstacle_of_geom;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    world.place_mocap(obstacles[k].spec.name, obstacles[k].p_W_mm, obstacles[k].R_WB);
    obstacle_of_geom[world.geom_id(obstacles[k].spec.name)] = static_cast<int>(k);
  }
  world.forward();

  const vision::SensorModel sensor(sensor_params);
  const std::uint64_t sample_seed = derive_seed(spec.seed, {static_cast<std::uint64_t>(index)});
  SampleFiles out;
  Json& L = out.labels;
  L["index"] = index;
  L["seed"] = sample_seed;
  L["pose_source"] = pose_source;
  L["commanded_joints"] = joints_json(command);
  L["joints"] = joints_json(encoders);
  L["settled"] = move.settled;
  L["P_mm"] = to_json_vec(controller::forward_kinematics(encoders));
  L["P_simulated_mm"] = to_json_vec(world.tool_point_mm());
  L["lighting"] = {{"headlight_scale", scene.headlight_scale}};
  L["sensor"] = {{"read_noise_dn", sensor_params.read_noise_sigma_dn},
                 {"shot_noise_gain_dn", sensor_params.shot_noise_gain_dn},
                 {"blur_sigma_px", sensor_params.defocus_blur_sigma_px}};
  bool any_occluder = false;
  L["obstacles"] = Json::array();
  for (const auto& o : obstacles) {
    Json j;
    j["name"] = o.spec.name;
    j["shape"] = shape_name(o.spec.shape);
    j["half_size_mm"] = to_json_vec(o.spec.half_size_mm);
    j["grey"] = o.spec.grey;
    j["role"] = o.occluder ? "occluder" : "distractor";
    j["camera"] = o.occluder ? Json(cams[o.camera].name) : Json(nullptr);
    j["distance_mm"] = o.distance_mm;
    j["lateral_offset"] = o.occluder ? Json(o.lateral_offset) : Json(nullptr);
    j["position_mm"] = to_json_vec(o.p_W_mm);
    j["R_WB"] = matrix_json(o.R_WB);
    L["obstacles"].push_back(j);
    any_occluder = any_occluder || o.occluder;
  }
  L["occluded_by_design"] = any_occluder;
  L["pixel_convention"] = kPixelConvention;
  L["cameras"] = Json::array();

  for (int c = 0; c < world.camera_count(); ++c) {
    const sim::CameraGeometry& g = cams[c];
    sm7::GrayImage image = renderer.render(c);
    sensor.apply_in_place(
        image, derive_seed(spec.seed, {static_cast<std::uint64_t>(index),
                                       static_cast<std::uint64_t>(DrawStream::kImageNoise),
                                       static_cast<std::uint64_t>(c)}));
    const std::vector<int> seg = renderer.render_geom_ids(c);
    const std::vector<int>& full = unoccluded[c];
    long tag_full = 0, tag_visible = 0;
    int x0 = g.width_px, y0 = g.height_px, x1 = -1, y1 = -1;  // visible tag pixels' extent
    std::map<int, long> covering;  // obstacle index -> tag pixels it covers
    for (std::size_t i = 0; i < seg.size(); ++i) {
      if (full[i] != tag_geom) continue;
      ++tag_full;
      if (seg[i] == tag_geom) {
        ++tag_visible;
        const int x = static_cast<int>(i % g.width_px), y = static_cast<int>(i / g.width_px);
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
      } else if (const auto it = obstacle_of_geom.find(seg[i]); it != obstacle_of_geom.end()) {
        ++covering[it->second];
      }
    }
    const std::string image_name = g.name + ".png";
    out.images.emplace_back(image_name, encode_png(image));

    Json cam;
    cam["name"] = g.name;
    cam["image"] = image_name;
    cam["width_px"] = g.width_px;
    cam["height_px"] = g.height_px;
    cam["K"] = matrix_json(g.K());
    cam["R_CW"] = matrix_json(g.R_CW);
    cam["position_mm"] = to_json_vec(g.p_WC_mm);
    cam["fovy_deg"] = world.model()->cam_fovy[c];  // as compiled (scene.xml rounds to 6 digits)
    cam["P"] = point_json(world, g, c, tag.centre_mm, tag.body);
    cam["tag_corners"] = Json::array();
    for (const auto& corner : tag.corners_mm)
      cam["tag_corners"].push_back(point_json(world, g, c, corner, tag.body));
    cam["tag_pixels_unoccluded"] = tag_full;
    cam["tag_pixels_visible"] = tag_visible;
    cam["visib_fract"] =
        tag_full > 0 ? Json(static_cast<double>(tag_visible) / static_cast<double>(tag_full))
                     : Json(nullptr);
    // [x, y, width, height] of the visible tag pixels, pixel edges (pixel i spans i - 0.5 .. i +
    // 0.5).
    cam["tag_bbox_visible_px"] =
        tag_visible > 0 ? Json::array({x0 - 0.5, y0 - 0.5, x1 - x0 + 1.0, y1 - y0 + 1.0})
                        : Json(nullptr);
    cam["occluders"] = Json::array();
    for (const auto& [k, pixels] : covering) {
      cam["occluders"].push_back(
          {{"name", obstacles[k].spec.name}, {"tag_pixels_covered", pixels}});
    }

    std::optional<vision::Detection> found;
    bool ambiguous = false;
    for (const auto& det : detector.detect(image)) {
      if (det.id != kToolTag) continue;
      ambiguous = ambiguous || found.has_value();
      found = det;
    }
    if (found && !ambiguous) {
      Json det;
      det["centre_px"] = to_json_vec(found->centre);
      det["corners_px"] = Json::array();
      double worst = 0.0;
      for (int i = 0; i < 4; ++i) {
        det["corners_px"].push_back(to_json_vec(found->corners[i]));
        if (const auto truth = g.project(tag.corners_mm[i]))
          worst = std::max(worst, (found->corners[i] - *truth).norm());
      }
      det["decision_margin"] = found->decision_margin;
      const auto truth = g.project(tag.centre_mm);
      det["centre_error_px"] = truth ? Json((found->centre - *truth).norm()) : Json(nullptr);
      det["corner_error_max_px"] = worst;
      cam["detection"] = det;
    } else {
      cam["detection"] = nullptr;
    }
    L["cameras"].push_back(cam);
  }
  return out;
}

}  // namespace sm7::app
