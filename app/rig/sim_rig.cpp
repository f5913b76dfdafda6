#include "app/rig/sim_rig.hpp"

#include <algorithm>
#include <cmath>

#include "app/rig/camera_poses.hpp"
#include "app/rig/seed_streams.hpp"
#include "app/rig/sim_setup.hpp"
#include "core/random.hpp"
#include "sim/camera_geometry.hpp"
#include "sim/obstacle_placement.hpp"
#include "sim/tag_geometry.hpp"
#include "sim/timed_render.hpp"
#include "sim/visibility.hpp"

namespace sm7::app {

controller::JointSet SimArm::move_to(const controller::JointSet& command) {
  const sim::MoveResult r = [&] {
    const ScopedTimer timer(field(times_, &StageTimes::physics_s));
    return robot_.move_to(to_sim(command));
  }();
  if (!r.settled) ++unsettled_;
  sim_time_s_ += r.sim_time_s;
  return from_sim(r.encoders);
}

void SimArm::follow(const std::vector<controller::JointSet>& path, double step_time_s) {
  if (path.empty()) throw std::invalid_argument("SimArm::follow: an empty path");
  move_to(path.front());  // the path starts from rest at its first step
  std::vector<sim::JointVector> steps;
  for (const controller::JointSet& q : path) steps.push_back(to_sim(q));
  const ScopedTimer timer(field(times_, &StageTimes::physics_s));
  path_ = robot_.follow(steps, step_time_s, tail_s_);
  sim_time_s_ += path_.duration_s();
}

std::optional<controller::JointSet> SimArm::reported_encoders_at(double t_s) const {
  if (path_.empty()) return std::nullopt;
  // The readings are the physics steps' joints quantised, each stamped with its step's time.
  const auto last = static_cast<double>(path_.joints.size() - 1);
  const double x = std::clamp(t_s / path_.dt_s, 0.0, last);
  const auto j = static_cast<std::size_t>(x);
  const sim::JointVector a = sim::quantise_encoders(path_.joints[j], robot_.options());
  if (static_cast<double>(j) >= last) return from_sim(a);
  const sim::JointVector b = sim::quantise_encoders(path_.joints[j + 1], robot_.options());
  const double f = x - static_cast<double>(j);
  return from_sim((1.0 - f) * a + f * b);
}

controller::JointSet SimArm::encoders_sampled_at(double t_s) const {
  return from_sim(sim::quantise_encoders(path_.joints_at(t_s), robot_.options()));
}

double follow_tail_s(const Scenario& s) {
  double tail_ms = 0.0;
  for (int c = 0; c < static_cast<int>(s.cameras.size()); ++c) {
    const sim::SensorTiming t = sensor_timing(s, c);
    tail_ms = std::max(tail_ms, t.period_ms() + t.frame_span_ms(s.cameras[c].height_px) +
                                    std::max(t.latency_ms, 0.0));
  }
  return tail_ms / 1000.0 + 0.001;
}

SimRig::SimRig(sim::World& world, sim::Renderer& renderer, const Scenario& scenario,
               std::uint64_t trial_seed, RunOptions options)
    : world_(world),
      renderer_(renderer),
      scenario_(scenario),
      trial_seed_(trial_seed),
      options_(options),
      sensor_(scenario.sensor) {}

int SimRig::image_width(int camera) const {
  return scenario_.cameras.at(camera).width_px;
}
int SimRig::image_height(int camera) const {
  return scenario_.cameras.at(camera).height_px;
}

int SimRig::camera_count() const {
  return world_.camera_count();
}
std::string SimRig::camera_name(int camera) const {
  return scenario_.cameras.at(camera).name;
}

std::optional<PixelRect> SimRig::exposed_region(int camera, const vision::Roi& roi) const {
  // A frame sink keeps every look's whole image; --full-frames asks for whole images.
  if (options_.full_frames || frames_) return std::nullopt;
  const int width = image_width(camera), height = image_height(camera);
  const PixelRect region =
      sensor_.region_for(vision::search_window(roi, width, height), width, height);
  if (region.empty() || region == PixelRect{0, 0, width, height}) return std::nullopt;
  return region;
}

sm7::GrayImage SimRig::expose(int camera, const controller::Look& look,
                              const std::optional<PixelRect>& region) {
  const std::uint64_t seed =
      image_seed(trial_seed_, look, static_cast<int>(scenario_.trajectory.size()), camera);
  sm7::GrayImage image = [&] {
    const ScopedTimer timer(field(times_, &StageTimes::render_s));
    return renderer_.render(camera);
  }();
  const ScopedTimer timer(field(times_, &StageTimes::sensor_s));
  if (region) {
    sensor_.apply_in_place(image, seed, *region);
  } else {
    sensor_.apply_in_place(image, seed);
  }
  return image;
}

// The one detection of tag `id` (vision::unique_detection).
std::optional<vision::Detection> SimRig::detect(const sm7::GrayImage& image, int id,
                                                const std::optional<vision::Roi>& roi) {
  if (times_) ++times_->detections, times_->full_frame_detections += roi ? 0 : 1;
  const std::vector<vision::Detection> detections = [&] {
    const ScopedTimer timer(field(times_, &StageTimes::detect_s));
    return detector_.detect(image, roi);
  }();
  return vision::unique_detection(detections, id);
}

std::optional<vision::Roi> SimRig::predicted_roi(int camera) const {
  if (static_cast<int>(track_.size()) <= camera || track_[camera].empty()) return std::nullopt;
  const auto& t = track_[camera];
  const Eigen::Vector2d velocity =
      t.size() >= 2 ? Eigen::Vector2d(t.back() - t[t.size() - 2]) : Eigen::Vector2d::Zero();
  const Eigen::Vector2d centre = t.back() + velocity;
  const int half = kRoiHalfPx + static_cast<int>(std::ceil(2.0 * velocity.norm()));
  return vision::Roi{static_cast<int>(std::floor(centre.x())) - half,
                     static_cast<int>(std::floor(centre.y())) - half, 2 * half + 1, 2 * half + 1};
}

void place_scenario_obstacles(sim::World& world, const Scenario& scenario,
                              const controller::Look& look, const Eigen::Vector3d& tag_mm) {
  for (int r = 0; r < static_cast<int>(scenario.obstacles.size()); ++r) {
    const ObstacleRule& rule = scenario.obstacles[r];
    bool active = false;
    switch (look.kind) {
      case controller::LookKind::kTrajectory:
        active = std::binary_search(rule.steps.begin(), rule.steps.end(), look.index);
        break;
      case controller::LookKind::kRefinement:
        active = rule.hides_refinement;
        break;
      case controller::LookKind::kCalibration:  // before the task: its obstacles are not there
      case controller::LookKind::kTarget:
        break;
    }
    for (int c = 0; c < world.camera_count(); ++c) {
      const std::string& name = scenario.cameras[c].name;
      if (!rule.hides_from(name)) continue;
      const std::string body = obstacle_body_name(r, name);
      if (active) {
        sim::place_across_line_of_sight(world, body, c, tag_mm, kScreenDistanceMm);
      } else {
        world.park_mocap(body);
      }
    }
  }
}

void SimRig::place_obstacles(const controller::Look& look, const Eigen::Vector3d& tag_mm) {
  place_scenario_obstacles(world_, scenario_, look, tag_mm);
}

void SimRig::park_obstacles() {
  for (const auto& o : world_.spec().obstacles) world_.park_mocap(o.name);
}

// Where camera sees the tag's centre, and whether a ray cast reaches it (nothing detected yet).
Exposure SimRig::ground_truth(int camera, const sim::TagPose& tag) const {
  const sim::CameraGeometry g = sim::camera_geometry(world_, camera);
  Exposure e;
  e.truth_px = g.project(tag.centre_mm);
  e.centre_visible = e.truth_px && g.in_image(*e.truth_px) &&
                     sim::point_visible(world_, camera, tag.centre_mm, tag.body);
  return e;
}

std::vector<controller::Observation> SimRig::look(const controller::Look& look) {
  const ScopedTimer timer(field(times_, &StageTimes::observe_s));
  frame_times_.clear();
  if (look.kind == controller::LookKind::kTarget) return look_at_target();
  if (look.kind == controller::LookKind::kTrajectory && scenario_.motion.continuous()) {
    return look_while_moving(look);
  }
  return look_at_tool(look);
}

std::vector<controller::Observation> SimRig::look_while_moving(const controller::Look& look) {
  if (!arm_ || arm_->path().empty())
    throw std::logic_error("SimRig: a look while moving without the path the arm followed");
  const sim::PathRecord& path = arm_->path();
  const double step_s = scenario_.motion.step_time_ms / 1000.0 * look.index;
  apply_camera_poses(world_, scenario_, trial_seed_, look);
  const sim::World::State before = world_.save_state();  // the path's end, the cameras posed
  path.set_state(world_, step_s);
  place_obstacles(look, sim::tag_pose(world_, sim::kToolTagGeom).centre_mm);
  world_.forward();
  const int id = world_.spec().tool_tag_id;
  const auto tag_centre = [](const sim::World& w) {
    return sim::tag_pose(w, sim::kToolTagGeom).centre_mm;
  };
  std::vector<controller::Observation> observations;
  std::vector<Exposure> record;
  for (int c = 0; c < camera_count(); ++c) {
    const sim::SensorTiming timing = sensor_timing(scenario_, c);
    // The camera's first trigger at or after the setpoint passes the step, on its own clock
    // (triggers at whole periods of the path's clock; 1e-9 forgives the division's rounding).
    const double period_s = timing.period_ms() / 1000.0;
    const double t0_s = std::ceil(step_s / period_s - 1e-9) * period_s;
    const sim::StateAt state_at = [&](double t_ms) {
      path.set_state(world_, t0_s + t_ms / 1000.0);
    };
    if (times_) ++times_->frames;
    sm7::GrayImage image = [&] {
      const ScopedTimer timer(field(times_, &StageTimes::render_s));
      return sim::render_timed(renderer_, c, timing, state_at);
    }();
    {
      const ScopedTimer timer(field(times_, &StageTimes::sensor_s));
      sensor_.apply_in_place(
          image, image_seed(trial_seed_, look, static_cast<int>(scenario_.trajectory.size()), c));
    }
    const std::optional<vision::Roi> roi = predicted_roi(c);
    std::optional<vision::Detection> found = roi ? detect(image, id, roi) : std::nullopt;
    if (!found) found = detect(image, id);
    if (frames_) frames_->frame(look, c, image, found);
    if (found) track_.resize(camera_count()), track_[c].push_back(found->centre);
    observations.push_back(found ? std::optional(found->centre) : std::nullopt);

    controller::FrameTime ft;
    ft.stamp_s = t0_s + timing.latency_ms / 1000.0;
    ft.encoders_s = ft.stamp_s - timing.encoder_latency_ms / 1000.0;
    ft.encoders = arm_->encoders_sampled_at(ft.encoders_s);
    frame_times_.push_back(ft);

    // The ground truth at the moment the frame shows the tag's centre (with the obstacles placed).
    const sim::TimedPointTruth truth =
        sim::timed_point_truth(world_, c, timing, state_at, tag_centre);
    Exposure e;
    e.truth_time_s = t0_s + truth.time_ms / 1000.0;
    e.blur_px = truth.blur_px;
    path.set_state(world_, *e.truth_time_s);
    const sim::TagPose tag = sim::tag_pose(world_, sim::kToolTagGeom);
    const sim::CameraGeometry g = sim::camera_geometry(world_, c);
    e.truth_px = truth.pixel_px;
    e.centre_visible = e.truth_px && g.in_image(*e.truth_px) &&
                       sim::point_visible(world_, c, tag.centre_mm, tag.body);
    e.detected_px = observations.back();
    record.push_back(e);
  }
  world_.restore_state(before);
  park_obstacles();
  world_.forward();
  const auto step = static_cast<size_t>(look.index);
  if (exposures_.size() <= step) exposures_.resize(step + 1);
  exposures_[step] = std::move(record);
  return observations;
}

std::optional<vision::Detection> SimRig::find_tool(int camera, const controller::Look& look) {
  // The tag where the track predicts it, else anywhere in the image: a prediction only saves time.
  // With a prediction only the pixels its search reads are exposed (the same pixels as in the
  // whole image); when it finds nothing, the whole image is. A method's look (calibration,
  // refinement) searches the whole image and leaves the track alone, so what it sees does not
  // depend on the looks before it.
  const bool tracked = look.kind == controller::LookKind::kTrajectory;
  const std::optional<vision::Roi> roi = tracked ? predicted_roi(camera) : std::nullopt;
  if (times_) ++times_->frames;  // one a look, however many renders it takes
  const std::optional<PixelRect> region = roi ? exposed_region(camera, *roi) : std::nullopt;
  sm7::GrayImage image = expose(camera, look, region);
  std::optional<vision::Detection> found =
      roi ? detect(image, world_.spec().tool_tag_id, roi) : std::nullopt;
  if (!found) {
    if (region) image = expose(camera, look);  // the region held no tag
    found = detect(image, world_.spec().tool_tag_id);
  }
  if (frames_) frames_->frame(look, camera, image, found);  // a whole image (exposed_region)
  if (found && tracked) track_.resize(camera_count()), track_[camera].push_back(found->centre);
  return found;
}

std::vector<controller::Observation> SimRig::look_at_tool(const controller::Look& look) {
  apply_camera_poses(world_, scenario_, trial_seed_, look);
  world_.forward();
  const sim::TagPose tag = sim::tag_pose(world_, sim::kToolTagGeom);
  place_obstacles(look, tag.centre_mm);
  world_.forward();
  // The ground truth of trajectory steps only: nothing else records it.
  const bool recorded = look.kind == controller::LookKind::kTrajectory;
  std::vector<controller::Observation> observations;
  std::vector<Exposure> record;
  for (int c = 0; c < camera_count(); ++c) {
    const std::optional<vision::Detection> found = find_tool(c, look);
    observations.push_back(found ? std::optional(found->centre) : std::nullopt);
    if (recorded) {
      Exposure e = ground_truth(c, tag);  // with the look's obstacles in place
      e.detected_px = observations.back();
      record.push_back(e);
    }
  }
  park_obstacles();
  world_.forward();
  if (recorded) {
    const auto step = static_cast<size_t>(look.index);
    if (exposures_.size() <= step) exposures_.resize(step + 1);
    exposures_[step] = std::move(record);
  }
  return observations;
}

std::vector<controller::Observation> SimRig::look_at_target() {
  const controller::Look look = controller::Look::target();
  apply_camera_poses(world_, scenario_, trial_seed_, look);
  world_.place_mocap("target_marker", scenario_.target_mm);
  world_.forward();
  std::vector<controller::Observation> observations;
  target_.clear();
  // Platform-independent noise (core/random.hpp): the same pixels with every standard library.
  CounterRng rng(
      derive_seed(trial_seed_, {static_cast<std::uint64_t>(SeedStream::kTargetProjection)}));
  const double sigma_px = scenario_.target_projection_noise_px;
  const sim::TagPose marker = sim::tag_pose(world_, sim::kTargetTagGeom);
  for (int c = 0; c < camera_count(); ++c) {
    Exposure e = ground_truth(c, marker);
    if (scenario_.target_pixels == TargetPixels::kObserved) {
      if (times_) ++times_->frames;
      const sm7::GrayImage image = expose(c, look);
      const std::optional<vision::Detection> found = detect(image, world_.spec().target_tag_id);
      if (found) e.detected_px = found->centre;
      if (frames_) frames_->frame(look, c, image, found);
    } else if (e.truth_px) {
      const double dx = sigma_px * rng.normal();
      const double dy = sigma_px * rng.normal();
      e.detected_px = *e.truth_px + Eigen::Vector2d(dx, dy);
    }
    observations.push_back(e.detected_px);
    target_.push_back(e);
  }
  world_.park_mocap("target_marker");
  world_.forward();
  return observations;
}

}  // namespace sm7::app
