#pragma once
// Everything random about one dataset sample, a pure function of (spec, index): the cameras'
// jitter, the lighting, the sensor's noise levels, the obstacles (shape, size, role, placement),
// the robot pose, and the sensor's timing and the arm's motion. Each purpose draws from its own
// stream of derived seeds (DrawStream), so adding a draw of one kind never shifts another, and
// nothing depends on the shard or the worker.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "app/infra/json_util.hpp"
#include "app/scenario/dataset_spec.hpp"
#include "controller/sm7_kinematics.hpp"
#include "core/random.hpp"
#include "sim/camera_geometry.hpp"
#include "sim/procedural_texture.hpp"
#include "sim/robot.hpp"
#include "sim/scene_spec.hpp"
#include "sim/sensor_timing.hpp"
#include "sim/world.hpp"
#include "vision/sensor_model.hpp"

namespace sm7::app {

// Streams of derived seeds for the dataset's draws, one per purpose (see core/seeds.hpp): adding a
// draw of one kind never shifts another. Values far from SeedStream's.
enum class DrawStream : std::uint64_t {
  kCameras = 1001,
  kLighting,
  kSensorLevels,
  kObstacles,
  kPose,
  kPlacement,
  kImageNoise,
  kAppearance,  // a spec without `appearance` draws nothing from it
  kTiming,      // the same for the timing keys and `motion`
  kMotion
};

// The sample's timing (the spec's timing keys and `motion`; drawn only when DatasetSpec::timed()).
// Every camera's frame is triggered at t = 0 ms; the arm moves kinematically through
//     q(t) = pose + joint_velocity · (t − pose_time_ms),
// the drawn pose (the state the robot settled in) at pose_time_ms, the middle of the longest frame
// (half its frame span: the middle row's mid-exposure), obstacles still.
struct TimingDraw {
  std::vector<sim::SensorTiming> cameras;  // one per camera, the drawn values shared
  sim::JointVector joint_velocity = sim::JointVector::Zero();  // rad/s, rad/s, mm/s, rad/s
  Eigen::Vector4d drawn_velocity = Eigen::Vector4d::Zero();    // as drawn: °/s, °/s, mm/s, °/s
  double pose_time_ms = 0.0;
};

// The sample's look (the spec's `appearance`): what is drawn, for the scene and for the labels.
struct AppearanceDraw {
  std::optional<sim::TextureParams> floor, background;
  std::optional<sim::KeyLight> key_light;
  double key_light_azimuth_deg = 0, key_light_elevation_deg = 0;
  double tag_scale = 1.0;  // the tool tag's side over the model's
};

struct ObstacleDraw {
  sim::ObstacleSpec spec;
  bool occluder = false;  // put across a line of sight
  int camera = -1;        // occluder: the camera whose line of sight it crosses
  Eigen::Vector3d p_W_mm = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();
  double distance_mm = 0, lateral_offset = 0;
};

// Shapes, sizes and roles of the sample's obstacles; positions come after the pose
// (place_obstacles).
std::vector<ObstacleDraw> draw_obstacles(const DatasetSpec& spec, int index, int camera_count);
// The scene's cameras, each moved and zoomed by the spec's jitter.
std::vector<sim::CameraSpec> draw_cameras(const DatasetSpec& spec, int index);
// The headlight's scale (sim::SceneSpec::headlight_scale).
double draw_headlight_scale(const DatasetSpec& spec, int index);
// The floor and background textures, the key light and the tag's size (defaults without
// `appearance`).
AppearanceDraw draw_appearance(const DatasetSpec& spec, int index);
// The scene's appearance for a draw (the textures made as PNG files).
sim::Appearance scene_appearance(const AppearanceDraw& draw);
// The sensor's noise levels and blur.
vision::SensorModelParams draw_sensor(const DatasetSpec& spec, int index);
// A pose within the spec's ranges that puts the whole tag inside every camera's image, or a step of
// one of the spec's trajectories; `source` says which ({"mode", ...}). UserError when no draw fits.
// tag_scale: the tool tag's side over the model's (AppearanceDraw).
controller::JointSet draw_pose(const DatasetSpec& spec, int index, const sim::World& world,
                               double tag_scale, Json& source);
// Puts each obstacle where it goes for the tag at tag_mm: occluders across their camera's line of
// sight, distractors clear of every camera's view of the tag. UserError when one cannot be placed.
void place_obstacles(const DatasetSpec& spec, int index,
                     const std::vector<sim::CameraGeometry>& cams, const Eigen::Vector3d& tag_mm,
                     double tag_scale, std::vector<ObstacleDraw>& obstacles);
// The sensor's timing of each camera and the arm's joint velocity; `heights_px`: the cameras'
// image heights (the frame span that puts the pose in the middle).
TimingDraw draw_timing(const DatasetSpec& spec, int index, const std::vector<int>& heights_px);
// The seed of the sensor noise of camera `camera`'s image of sample `index`.
std::uint64_t image_noise_seed(const DatasetSpec& spec, int index, int camera);
// The same for one channel of a colour image (each channel's noise its own).
std::uint64_t image_noise_seed(const DatasetSpec& spec, int index, int camera, int channel);

}  // namespace sm7::app
