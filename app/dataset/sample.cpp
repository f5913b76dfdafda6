#include "app/dataset/sample.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <optional>

#include "app/dataset/bop.hpp"
#include "app/dataset/draws.hpp"
#include "app/dataset/labels.hpp"
#include "app/dataset/masks.hpp"
#include "app/dataset/tag_model.hpp"
#include "app/infra/json_util.hpp"
#include "app/infra/png.hpp"
#include "app/report/ground_truth_json.hpp"
#include "app/rig/sim_setup.hpp"
#include "app/scenario/joint_fields.hpp"
#include "controller/sm7_kinematics.hpp"
#include "core/gray_image.hpp"
#include "core/seeds.hpp"
#include "sim/camera_geometry.hpp"
#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "sim/scene_spec.hpp"
#include "sim/tag_geometry.hpp"
#include "sim/timed_render.hpp"
#include "sim/world.hpp"
#include "vision/sensor_model.hpp"

namespace sm7::app {

vision::TagDetector make_dataset_detector() {
  vision::TagDetectorOptions options;
  options.expected_id = sim::kToolTagId;
  return vision::TagDetector(options);
}

namespace {

struct RgbShot {
  GrayImage grey;                 // what the detector sees: the luma of the noisy colour image
  std::vector<std::uint8_t> png;  // the colour image, an RGB PNG
};

// A colour camera: the sensor model (read and shot noise, blur) applied to each channel on its own,
// each with its own seed (three sensors behind a prism; no Bayer mosaic); the detector gets the
// luma of the result, as a monochrome camera would see the same scene.
RgbShot colour_exposure(const sim::RgbImage& rgb, const vision::SensorModel& sensor,
                        const DatasetSpec& spec, int index, int camera) {
  std::vector<GrayImage> channels(3, GrayImage(rgb.width, rgb.height));
  for (std::size_t i = 0, n = channels[0].pixels.size(); i < n; ++i)
    for (int ch = 0; ch < 3; ++ch) channels[ch].pixels[i] = rgb.rgb[3 * i + ch];
  for (int ch = 0; ch < 3; ++ch)
    sensor.apply_in_place(channels[ch], image_noise_seed(spec, index, camera, ch));
  RgbShot shot;
  shot.grey = GrayImage(rgb.width, rgb.height);
  cv::Mat bgr(rgb.height, rgb.width, CV_8UC3);
  for (int y = 0; y < rgb.height; ++y) {
    for (int x = 0; x < rgb.width; ++x) {
      const std::uint8_t r = channels[0].at(x, y), gr = channels[1].at(x, y),
                         b = channels[2].at(x, y);
      shot.grey.at(x, y) = sim::luma(r, gr, b);
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(b, gr, r);  // OpenCV's order
    }
  }
  shot.png = encode_png(bgr);
  return shot;
}

}  // namespace

SampleFiles make_sample(const DatasetSpec& spec, int index, vision::TagDetector& detector) {
  SceneCache scenes;
  return make_sample(spec, index, detector, scenes);
}

SampleFiles make_sample(const DatasetSpec& spec, int index, vision::TagDetector& detector,
                        SceneCache& scenes) {
  // Draws that shape the scene come first: the scene is made for the sample (scene_cache.hpp).
  sim::SceneSpec scene = scene_spec_for(spec.scene);
  scene.obstacles.clear();
  scene.target_marker = false;
  scene.cameras = draw_cameras(spec, index);
  scene.headlight_scale = draw_headlight_scale(spec, index);
  const AppearanceDraw look = draw_appearance(spec, index);
  scene.appearance = scene_appearance(look);
  const vision::SensorModelParams sensor_params = draw_sensor(spec, index);
  std::vector<ObstacleDraw> obstacles =
      draw_obstacles(spec, index, static_cast<int>(scene.cameras.size()));
  for (const auto& o : obstacles) scene.obstacles.push_back(o.spec);

  const SceneCache::Scene made = scenes.get(scene);
  sim::World& world = made.world;
  world.forward();
  Json pose_source;
  const controller::JointSet command = draw_pose(spec, index, world, look.tag_scale, pose_source);

  // The robot reaches the pose through physics, obstacles parked.
  sim::SimRobot robot(world);
  const sim::MoveResult move = robot.move_to(to_sim(command));
  world.forward();
  const controller::JointSet encoders = from_sim(move.encoders);
  const sim::TagPose tag = sim::tag_pose(world, sim::kToolTagGeom);
  const int tag_geom = world.geom_id(sim::kToolTagGeom);
  const int tool_tag_id = world.spec().tool_tag_id;
  std::vector<sim::CameraGeometry> cams;
  for (int c = 0; c < world.camera_count(); ++c) cams.push_back(sim::camera_geometry(world, c));

  // The tag drawn alone: its full (amodal) mask in each camera (and in a distorted camera's
  // rectified view), whatever covers it, obstacles or the robot's own links and tool.
  sim::Renderer& renderer = made.renderer;
  // (A timed sample draws them at each camera's reference instant, in shoot below.)
  const bool timed = spec.timed();
  std::vector<std::vector<int>> unoccluded(world.camera_count()),
      unoccluded_rectified(world.camera_count());
  for (int c = 0; c < world.camera_count() && !timed; ++c) {
    unoccluded[c] = renderer.render_geom_alone(c, tag_geom);
    if (has_rectified_view(scene.cameras[c]))
      unoccluded_rectified[c] = renderer.render_geom_alone(c, tag_geom, sim::LensImage::kRectified);
  }

  place_obstacles(spec, index, cams, tag.centre_mm, look.tag_scale, obstacles);
  std::map<int, int> obstacle_of_geom;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    world.place_mocap(obstacles[k].spec.name, obstacles[k].p_W_mm, obstacles[k].R_WB);
    obstacle_of_geom[world.geom_id(obstacles[k].spec.name)] = static_cast<int>(k);
  }
  world.forward();

  // Over time (draws.hpp, TimingDraw): the arm at instant t of the frames, set kinematically (its
  // joints written, not driven: a dataset image is no control experiment, and the pose is exactly
  // pose + velocity · (t − pose_time_ms)); the state at pose_time_ms is the settled one itself.
  TimingDraw timing;
  std::optional<sim::World::State> posed;
  sim::JointVector posed_joints = sim::JointVector::Zero();
  if (timed) {
    std::vector<int> heights;
    for (const auto& g : cams) heights.push_back(g.height_px);
    timing = draw_timing(spec, index, heights);
    posed = world.save_state();
    posed_joints = robot.joint_positions();
  }
  const sim::StateAt state_at = [&](double t_ms) {
    world.restore_state(*posed);
    const double dt_s = (t_ms - timing.pose_time_ms) / 1000.0;
    if (dt_s != 0.0 && !timing.joint_velocity.isZero())
      robot.set_joint_positions(posed_joints + timing.joint_velocity * dt_s);
    world.forward();
  };

  const vision::SensorModel sensor(sensor_params);
  const std::uint64_t sample_seed = derive_seed(spec.seed, {static_cast<std::uint64_t>(index)});
  SampleFiles out;
  Json& L = out.labels;
  L["index"] = index;
  L["seed"] = seed_json(sample_seed);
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
  if (spec.appearance.enabled) L["appearance"] = appearance_labels(look, spec.appearance.rgb);
  L["obstacles"] = obstacle_labels(obstacles, cams);
  L["occluded_by_design"] =
      std::any_of(obstacles.begin(), obstacles.end(), [](const auto& o) { return o.occluder; });
  L["pixel_convention"] = kPixelConvention;
  L["tag_model"] = tag_model_json(world, sim::kToolTagGeom);
  if (timed) {
    const Eigen::Vector4d& v = timing.drawn_velocity;
    L["motion"] = {{"theta1_deg_per_s", v[0]},
                   {"theta2_deg_per_s", v[1]},
                   {"d3_mm_per_s", v[2]},
                   {"theta4_deg_per_s", v[3]},
                   {"pose_time_ms", timing.pose_time_ms},
                   {"pose_joints", joints_json(from_sim(posed_joints))}};
  }
  L["cameras"] = Json::array();

  // One view of camera c: the image (the sensor model applied, with the camera's noise seeds), the
  // depth and the masks appended to out.images as <stem>.png, <stem>_depth.png, …; its pixel
  // counts and mask labels added to `block`. Returns the grey image the detector sees.
  // Timed: the image over the frame (sim/timed_render.hpp), the masks and depth of the state at
  // reference_ms (put there before the segmentation renders).
  const auto shoot = [&](int c, sim::LensImage lens_image, std::vector<int> unoccluded_ids,
                         const std::string& stem, Json& block, double reference_ms) {
    const sim::CameraGeometry& g = cams[c];
    GrayImage image;
    if (spec.appearance.rgb) {
      const RgbShot shot = colour_exposure(
          timed ? sim::render_timed_rgb(renderer, c, timing.cameras[c], state_at, lens_image)
                : renderer.render_rgb(c, lens_image),
          sensor, spec, index, c);
      image = shot.grey;
      out.images.emplace_back(stem + ".png", shot.png);
    } else {
      image = timed ? sim::render_timed(renderer, c, timing.cameras[c], state_at, lens_image)
                    : renderer.render(c, sim::RenderPath::kDirect, lens_image);
      sensor.apply_in_place(image, image_noise_seed(spec, index, c));
      out.images.emplace_back(stem + ".png", encode_png(image));
    }
    if (timed) {
      state_at(reference_ms);
      unoccluded_ids = renderer.render_geom_alone(c, tag_geom, lens_image);
    }
    const std::vector<int> occluded = renderer.render_geom_ids(c, lens_image);
    const TagPixels pixels =
        count_tag_pixels(unoccluded_ids, occluded, tag_geom, g.width_px, obstacle_of_geom);
    const TagMasks masks = tag_masks(unoccluded_ids, occluded,
                                     renderer.render_depth_mm(c, lens_image), tag_geom, g.width_px,
                                     g.height_px);
    out.images.emplace_back(stem + kDepthSuffix, encode_png(masks.depth));
    out.images.emplace_back(stem + kMaskSuffix, encode_png(masks.mask));
    out.images.emplace_back(stem + kMaskVisibSuffix, encode_png(masks.mask_visib));
    add_visibility_labels(block, pixels, obstacles);
    add_mask_labels(block, stem, masks);
    return image;
  };

  for (int c = 0; c < world.camera_count(); ++c) {
    const sim::CameraGeometry& g = cams[c];
    Json cam = camera_json(world, g, c, g.name + ".png");
    // The tag's points: still, or each at the mid-exposure of the row it is seen on (its own
    // instant: a rolling shutter sees each corner on its own row), with its blur extent. `truth`
    // holds each point where it is then, for the detection's errors.
    sim::TagPose truth = tag;
    double reference_ms = 0.0;
    if (timed) {
      const sim::SensorTiming& t = timing.cameras[c];
      const auto timed_point = [&](const std::function<Eigen::Vector3d(const sim::World&)>& at) {
        const sim::TimedPointTruth p = sim::timed_point_truth(world, c, t, state_at, at);
        state_at(p.time_ms);
        const Eigen::Vector3d p_mm = at(world);
        Json j = point_json(world, g, c, p_mm, tag.body);
        j["time_ms"] = p.time_ms;
        j["blur_px"] = p.blur_px;
        return std::pair{j, p_mm};
      };
      auto [centre, centre_mm] = timed_point(
          [](const sim::World& w) { return sim::tag_pose(w, sim::kToolTagGeom).centre_mm; });
      reference_ms = centre["time_ms"].get<double>();
      truth.centre_mm = centre_mm;
      cam["P"] = centre;
      cam["tag_corners"] = Json::array();
      for (int k = 0; k < 4; ++k) {
        auto [corner, corner_mm] = timed_point(
            [k](const sim::World& w) { return sim::tag_pose(w, sim::kToolTagGeom).corners_mm[k]; });
        truth.corners_mm[k] = corner_mm;
        cam["tag_corners"].push_back(corner);
      }
      state_at(reference_ms);
      cam["timing"] = {{"exposure_ms", t.exposure_ms},
                       {"line_time_us", t.line_time_us},
                       {"latency_ms", t.latency_ms},
                       {"encoder_latency_ms", t.encoder_latency_ms},
                       {"frame_rate_hz", t.frame_rate_hz},
                       {"subframes", t.subframes},
                       {"band_rows", t.band_rows},
                       {"reference_time_ms", reference_ms},
                       {"blur_px", cam["P"]["blur_px"]},
                       {"timestamp_ms", t.latency_ms},
                       {"encoders_sampled_ms", t.latency_ms - t.encoder_latency_ms}};
      cam["tag_model"] = tag_model_json(world, sim::kToolTagGeom);
    } else {
      cam["P"] = point_json(world, g, c, tag.centre_mm, tag.body);
      cam["tag_corners"] = Json::array();
      for (const auto& corner : tag.corners_mm)
        cam["tag_corners"].push_back(point_json(world, g, c, corner, tag.body));
    }
    const GrayImage image =
        shoot(c, sim::LensImage::kSensor, unoccluded[c], g.name, cam, reference_ms);
    cam["detection"] =
        detection_label(vision::unique_detection(detector.detect(image), tool_tag_id), g, truth);
    if (has_rectified_view(scene.cameras[c])) {
      const std::string stem = g.name + kRectifiedSuffix;
      Json rectified = {{"image", stem + ".png"}};
      shoot(c, sim::LensImage::kRectified, unoccluded_rectified[c], stem, rectified, reference_ms);
      cam["rectified"] = rectified;
    }
    L["cameras"].push_back(cam);
  }
  return out;
}

}  // namespace sm7::app
