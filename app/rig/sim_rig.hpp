#pragma once
// The controller's Robot and CameraRig, implemented with the simulator: the robot moves through
// MuJoCo physics; a camera "looks" by rendering the scene, applying the sensor model and running the
// tag detector. Obstacles are real bodies placed across lines of sight at the scenario's occluded
// steps; a step has no data for a camera exactly when the detector finds nothing in its image.
//
// Besides the observations it returns, the rig records the ground truth of every trajectory step's
// exposure and of the target look (for reports and tests; the controller never sees it).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/infra/stage_times.hpp"
#include "app/rig/frame_sink.hpp"
#include "app/rig/run_options.hpp"
#include "app/rig/seed_streams.hpp"
#include "app/scenario/scenario.hpp"
#include "controller/interfaces.hpp"
#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "sim/tag_geometry.hpp"
#include "sim/world.hpp"
#include "vision/sensor_model.hpp"
#include "vision/tag_detector.hpp"

namespace sm7::app {

// Obstacle screens stand this far in front of the tag, towards the camera they hide it from: far
// enough that a screen for one camera leaves the others' lines of sight free (the paper's cameras
// are ≥ 25° apart: 400 mm × tan 25° = 187 mm > 70 mm screen half-width + 53 mm tag half-diagonal).
inline constexpr double kScreenDistanceMm = 400.0;
// The region of interest around a predicted tag centre: this many pixels each side, plus twice the
// last step's image motion. The paper's tag is ~45 px wide in its cameras.
inline constexpr int kRoiHalfPx = 60;

// Puts the scenario's obstacles where a run has them at `look` with the tool tag's centre at tag_mm:
// each rule active at the look across the line of sight of every camera it hides the tag from,
// kScreenDistanceMm in front of the tag; every other obstacle body parked. A rule is active at the
// trajectory steps it lists, at the refinement looks when it has hides_refinement, and never at a
// calibration look (made before the task) or the target look.
void place_scenario_obstacles(sim::World& world, const Scenario& scenario,
                              const controller::Look& look, const Eigen::Vector3d& tag_mm);

class SimArm : public controller::Robot {
 public:
  explicit SimArm(sim::SimRobot& robot) : robot_(robot) {}
  controller::JointSet move_to(const controller::JointSet& command) override;
  // The move to path[0], then SimRobot::follow, held at the last step for follow_tail_s() more
  // (every camera's last frame inside the record); the record is kept (path()).
  void follow(const std::vector<controller::JointSet>& path, double step_time_s) override;
  // The encoders' readings at every physics step of the path (quantised), linear between them.
  std::optional<controller::JointSet> reported_encoders_at(double t_s) const override;
  // What an encoder sampled at t_s of the path reads (the true joints then, quantised).
  controller::JointSet encoders_sampled_at(double t_s) const;
  const sim::PathRecord& path() const { return path_; }
  void set_follow_tail_s(double tail_s) { tail_s_ = tail_s; }
  int unsettled_moves() const { return unsettled_; }
  double sim_time_s() const { return sim_time_s_; }
  void set_stage_times(StageTimes* times) { times_ = times; }  // null: no timing

 private:
  sim::SimRobot& robot_;
  StageTimes* times_ = nullptr;
  int unsettled_ = 0;
  double sim_time_s_ = 0.0;
  double tail_s_ = 0.0;
  sim::PathRecord path_;
};

// How long a path's record must go on after its last step for every camera's frame of that step
// to lie inside it: a frame period (the wait for the next trigger), the frame's exposure span and
// its latency, the largest of the scenario's cameras, plus a physics step.
double follow_tail_s(const Scenario& s);

// The ground truth of one camera's exposure of the tool tag.
struct Exposure {
  std::optional<Eigen::Vector2d> truth_px;     // projection of the tag centre (P)
  bool centre_visible = false;                 // ray cast, tag centre
  std::optional<Eigen::Vector2d> detected_px;  // what the detector found (also the observation)
  // A frame of a robot in motion (sim/timed_render.hpp, timed_point_truth): the moment truth_px
  // and centre_visible refer to (the middle of the exposure of the tag centre's row, on the path's
  // clock), and how far the centre's projection travels over that exposure; unset for a still look.
  std::optional<double> truth_time_s;
  std::optional<double> blur_px;
};

class SimRig : public controller::CameraRig {
 public:
  SimRig(sim::World& world, sim::Renderer& renderer, const Scenario& scenario,
         std::uint64_t trial_seed, RunOptions options = {});

  int camera_count() const override;
  std::string camera_name(int camera) const override;
  // The target look sees the target marker, every other the tool's (look_at_target, look_at_tool).
  std::vector<controller::Observation> look(const controller::Look& look) override;

  // exposures()[step][camera], for every trajectory step observed so far (the only tool looks whose
  // ground truth is recorded).
  const std::vector<std::vector<Exposure>>& exposures() const { return exposures_; }
  const std::vector<Exposure>& target_exposure() const { return target_; }
  void set_stage_times(StageTimes* times) { times_ = times; }  // null: no timing
  void set_frame_sink(FrameSink* sink) { frames_ = sink; }     // null: images are not kept
  // A scenario with motion: continuous draws its trajectory looks from the path `arm` follows (not
  // owned): each camera's first frame triggered at or after the setpoint passes the step.
  void set_moving_arm(const SimArm* arm) { arm_ = arm; }
  std::vector<controller::FrameTime> frame_times() const override { return frame_times_; }

 private:
  // The pixels to expose for a search of `roi` in camera's image, exactly the whole exposure's
  // there (vision::search_window, SensorModel::region_for), or nullopt: the whole image. Whole
  // images with --full-frames, with a frame sink (it keeps every look's whole image), and where the
  // region is the whole image anyway.
  std::optional<PixelRect> exposed_region(int camera, const vision::Roi& roi) const;
  // The camera's exposure in `look` (its noise seeded by the look, image_seed) of the whole frame
  // (kept or drawn): the whole image, or only `region`'s pixels exposed (exposed_region; nothing
  // may read the rest).
  sm7::GrayImage expose(int camera, const controller::Look& look,
                        const std::optional<PixelRect>& region = {});
  int image_width(int camera) const;
  int image_height(int camera) const;
  Exposure ground_truth(int camera, const sim::TagPose& tag) const;
  // The named steps of a look. The tool's: the cameras posed for the look's moment, the obstacles
  // active at it placed, every camera's search for the tool tag, the obstacles parked; the ground
  // truth is computed (while the obstacles stand) and recorded for trajectory steps only.
  std::vector<controller::Observation> look_at_tool(const controller::Look& look);
  // The same for a trajectory step while the robot follows its path: every camera's frame drawn
  // over its exposure from the path's states (render_timed) with the obstacles of the step placed
  // at the tag's place when the setpoint passes it, the frame's times and encoders recorded
  // (frame_times), the timed ground truth; the world put back as it was.
  std::vector<controller::Observation> look_while_moving(const controller::Look& look);
  // The target's: the cameras posed for the target look, the target marker placed, every camera's
  // pixel of it (detected, or its projection with noise: Scenario::target_pixels), recorded with
  // its ground truth, the marker parked.
  std::vector<controller::Observation> look_at_target();
  // One camera's search for the tool tag in the look: around the track's prediction at a trajectory
  // step (only the pixels the search reads exposed, the whole image when that finds nothing), the
  // whole image at any other look; the image goes to the frame sink.
  std::optional<vision::Detection> find_tool(int camera, const controller::Look& look);
  std::optional<vision::Detection> detect(const sm7::GrayImage& image, int id,
                                          const std::optional<vision::Roi>& roi = {});
  // Where to look for the tool tag in camera's next image: around the constant-velocity prediction
  // from its last two detections (nullopt: the whole image).
  std::optional<vision::Roi> predicted_roi(int camera) const;
  void place_obstacles(const controller::Look& look, const Eigen::Vector3d& tag_mm);
  void park_obstacles();

  sim::World& world_;
  sim::Renderer& renderer_;
  const Scenario& scenario_;
  std::uint64_t trial_seed_;
  RunOptions options_;
  vision::SensorModel sensor_;
  vision::TagDetector detector_;
  std::vector<std::vector<Exposure>> exposures_;
  std::vector<std::vector<Eigen::Vector2d>> track_;  // per camera, its tool-tag detections so far
  std::vector<Exposure> target_;
  StageTimes* times_ = nullptr;
  FrameSink* frames_ = nullptr;
  const SimArm* arm_ = nullptr;
  std::vector<controller::FrameTime> frame_times_;  // of the last look
};

}  // namespace sm7::app
