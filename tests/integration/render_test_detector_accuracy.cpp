// Acceptance test of the tag detector on RENDERED MuJoCo images: over >= 60 robot poses spread
// through the workspace, in the three default cameras of scenes/paper/no_obstacle.yaml, the
// detected tag centre against the ground-truth projection of P (the tool tag's centre) and the
// detected corners against the projections of the black square's corners.
//
// Poses: one seeded random point per cell of a 5 x 4 x 4 grid over the paper's workspace
// (x 380..560, y -280..80, z 120..260 mm), tool yaw 0 (the tag faces +x, toward the cameras), the
// elbow of the scenario's trajectory, reached through physics (SimRobot::move_to). A pose is used
// when it is reachable, the move settles and the tag is fully visible in all three cameras
// (ray-cast ground truth: centre, black-square and outer corners unoccluded, the whole plate inside
// the image).
//
// Clean images: every fully visible tag is detected, centre rms <= 0.15 px and |mean| <= 0.05 px
// per axis (the project's stated bounds). With the scenario's default sensor noise the same figures are
// printed, and only the detection rate (>= 95 %) is asserted.
//
// The same measurement through real lenses (DetectorAccuracyThroughLenses): the three cameras with
// barrel and tangential distortion, calibrated non-square intrinsics with an off-centre principal
// point, or both (sim/render_plan.hpp), against the ground truth's cv::projectPoints; the same bounds.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "app/rig/sim_setup.hpp"
#include "app/scenario/scenario.hpp"
#include "controller/sm7_kinematics.hpp"
#include "core/random.hpp"
#include "sim/camera_geometry.hpp"
#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "sim/tag_geometry.hpp"
#include "sim/visibility.hpp"
#include "sim/world.hpp"
#include "vision/sensor_model.hpp"
#include "vision/tag_detector.hpp"

namespace sm7 {
namespace {

// The project's bounds on clean rendered images.
constexpr double kMaxCentreRmsPx = 0.15;
constexpr double kMaxCentreMeanPx = 0.05;  // per axis
constexpr int kMinPoses = 60;
// With sensor noise: a missed sample is tolerated by the vision loop, so only most must succeed.
constexpr double kMinNoisyDetectionRate = 0.95;
// The whole plate (white border included) at least this far inside the image: the detector drops
// tags whose corners come within 1 px of the edge and needs the white border to find the quad.
constexpr double kImageMarginPx = 2.0;

// Errors (detected - truth) in pixels, accumulated per camera.
struct ErrorStats {
  std::vector<Eigen::Vector2d> errors;
  std::vector<double> radial;  // corners only: the component along centre -> corner (+ = outward)

  void add(const Eigen::Vector2d& e) { errors.push_back(e); }
  int n() const { return static_cast<int>(errors.size()); }
  Eigen::Vector2d mean() const {
    Eigen::Vector2d s = Eigen::Vector2d::Zero();
    for (const auto& e : errors) s += e;
    return errors.empty() ? s : Eigen::Vector2d(s / n());
  }
  // sqrt(mean(ex² + ey²)): the 2-D rms, as in the paper's fit error (8).
  double rms() const {
    double s = 0.0;
    for (const auto& e : errors) s += e.squaredNorm();
    return errors.empty() ? 0.0 : std::sqrt(s / n());
  }
  Eigen::Vector2d rms_per_axis() const {
    Eigen::Vector2d s = Eigen::Vector2d::Zero();
    for (const auto& e : errors) s += e.cwiseAbs2();
    return errors.empty() ? s : Eigen::Vector2d((s / n()).cwiseSqrt());
  }
  double max() const {
    double m = 0.0;
    for (const auto& e : errors) m = std::max(m, e.norm());
    return m;
  }
  double mean_radial() const {
    double s = 0.0;
    for (double r : radial) s += r;
    return radial.empty() ? 0.0 : s / static_cast<double>(radial.size());
  }
};

struct CameraResult {
  std::string name;
  int visible = 0;   // poses with the tag fully visible (all poses used are, in every camera)
  int detected = 0;  // of those, detected with the expected id exactly once
  ErrorStats centre;
  ErrorStats corners;
};

struct Measurement {
  std::vector<CameraResult> clean;
  std::vector<CameraResult> noisy;
  int candidates = 0;
  int unreachable = 0;
  int unsettled = 0;
  int not_visible = 0;
  int used = 0;
  double seconds = 0.0;
  vision::SensorModelParams sensor;
};

// One seeded random point per cell of a 5 x 4 x 4 grid over the paper's workspace, in serpentine
// order (neighbouring poses are close, so moves are short).
std::vector<Eigen::Vector3d> workspace_points(std::uint64_t seed) {
  const Eigen::Vector3d lo(380.0, -280.0, 120.0), hi(560.0, 80.0, 260.0);
  const int nx = 5, ny = 4, nz = 4;
  const Eigen::Vector3d cell = (hi - lo).cwiseQuotient(Eigen::Vector3d(nx, ny, nz));
  CounterRng rng(seed);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < nz; ++k)
    for (int jj = 0; jj < ny; ++jj)
      for (int ii = 0; ii < nx; ++ii) {
        const int j = (k % 2 == 0) ? jj : ny - 1 - jj;
        const int i = (jj % 2 == 0) ? ii : nx - 1 - ii;
        Eigen::Vector3d r;
        for (int a = 0; a < 3; ++a) r(a) = rng.uniform();  // x, y, z in order
        points.push_back(lo + cell.cwiseProduct(Eigen::Vector3d(i, j, k) + r));
      }
  return points;
}

// The tag fully visible from camera c: centre, black-square corners and plate corners unoccluded
// (the tag's own body excluded), the plate facing the camera and inside the image with a margin.
bool fully_visible(const sim::World& world, int c, const sim::CameraGeometry& g,
                   const sim::TagPose& tag) {
  if (tag.normal.dot(g.p_WC_mm - tag.centre_mm) <= 0.0) return false;
  std::vector<Eigen::Vector3d> points{tag.centre_mm};
  for (const auto& corner : tag.corners_mm) {
    points.push_back(corner);
    points.push_back(tag.centre_mm + (corner - tag.centre_mm) * (10.0 / 8.0));  // plate corner
  }
  for (const auto& p : points) {
    const auto px = g.project(p);
    if (!px || px->x() < kImageMarginPx - 0.5 || px->y() < kImageMarginPx - 0.5 ||
        px->x() > g.width_px - 0.5 - kImageMarginPx || px->y() > g.height_px - 0.5 - kImageMarginPx)
      return false;
    if (!sim::point_visible(world, c, p, tag.body)) return false;
  }
  return true;
}

void accumulate(CameraResult& r, const std::vector<vision::Detection>& detections,
                const Eigen::Vector2d& centre_px,
                const std::array<Eigen::Vector2d, 4>& corners_px) {
  ++r.visible;
  if (detections.size() != 1) return;
  ++r.detected;
  const vision::Detection& d = detections.front();
  r.centre.add(d.centre - centre_px);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d e = d.corners[k] - corners_px[k];
    r.corners.add(e);
    r.corners.radial.push_back(e.dot((corners_px[k] - centre_px).normalized()));
  }
}

// The paper's cameras through lenses: cam_left distorted, cam_centre calibrated (non-square pixels,
// off-centre), cam_right both.
void give_lenses(sim::SceneSpec& spec) {
  spec.cameras.at(0).distortion = sim::Distortion{-0.3, 0.1, 0.0005, -0.0005, 0.0};
  spec.cameras.at(1).intrinsics = sim::Intrinsics{1560.0, 1500.0, 331.2, 230.4};
  spec.cameras.at(2).intrinsics = sim::Intrinsics{1530.0, 1500.0, 310.0, 245.0};
  spec.cameras.at(2).distortion = sim::Distortion{-0.3, 0.2, -0.0005, 0.0005, 0.0};
}

Measurement measure(bool lenses) {
  const auto t0 = std::chrono::steady_clock::now();
  const app::Scenario scenario =
      app::load_scenario(std::string(SM7_SOURCE_DIR) + "/scenes/paper/no_obstacle.yaml");
  sim::SceneSpec spec = app::scene_spec_for(scenario);
  if (lenses) give_lenses(spec);
  sim::World world(spec);
  sim::SimRobot robot(world);
  sim::Renderer renderer(world);
  vision::TagDetectorOptions options;
  options.expected_id = spec.tool_tag_id;
  vision::TagDetector detector(options);
  const vision::SensorModel sensor(scenario.sensor);
  const controller::Elbow elbow = controller::elbow_of(scenario.trajectory.back());

  Measurement m;
  m.sensor = sensor.params();
  const int ncam = world.camera_count();
  for (int c = 0; c < ncam; ++c) {
    m.clean.push_back(CameraResult{spec.cameras[c].name, 0, 0, {}, {}});
    m.noisy.push_back(CameraResult{spec.cameras[c].name, 0, 0, {}, {}});
  }
  const std::vector<Eigen::Vector3d> points = workspace_points(scenario.seed);
  m.candidates = static_cast<int>(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto q = controller::inverse_kinematics(points[i], 0.0, elbow);
    if (!q) {
      ++m.unreachable;
      continue;
    }
    if (!robot.move_to(app::to_sim(*q)).settled) {
      ++m.unsettled;
      continue;
    }
    world.forward();
    const sim::TagPose tag = sim::tag_pose(world, sim::kToolTagGeom);
    std::vector<sim::CameraGeometry> geometry;
    bool all_visible = true;
    for (int c = 0; c < ncam; ++c) {
      geometry.push_back(sim::camera_geometry(world, c));
      all_visible = all_visible && fully_visible(world, c, geometry[c], tag);
    }
    if (!all_visible) {
      ++m.not_visible;
      continue;
    }
    ++m.used;
    for (int c = 0; c < ncam; ++c) {
      const Eigen::Vector2d centre_px = *geometry[c].project(tag.centre_mm);
      std::array<Eigen::Vector2d, 4> corners_px;
      for (int k = 0; k < 4; ++k) corners_px[k] = *geometry[c].project(tag.corners_mm[k]);
      const sm7::GrayImage image = renderer.render(c);
      accumulate(m.clean[c], detector.detect(image), centre_px, corners_px);
      const std::uint64_t noise_seed = scenario.seed + 1000 * i + static_cast<std::uint64_t>(c);
      accumulate(m.noisy[c], detector.detect(sensor.apply(image, noise_seed)), centre_px,
                 corners_px);
    }
  }
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return m;
}

const Measurement& measurement() {
  static const Measurement m = measure(false);
  return m;
}

const Measurement& lens_measurement() {
  static const Measurement m = measure(true);
  return m;
}

void print_table(const std::string& title, const std::vector<CameraResult>& results) {
  std::printf("\n%s\n", title.c_str());
  std::printf("  %-11s %-7s %-5s | %-28s %-7s %-7s | %-28s %-7s %-7s %-8s\n", "camera", "det/vis",
              "n", "centre mean (x, y) px", "rms", "max", "corner mean (x, y) px", "rms", "max",
              "radial");
  for (const auto& r : results) {
    const Eigen::Vector2d cm = r.centre.mean(), km = r.corners.mean();
    std::printf(
        "  %-11s %3d/%-3d %-5d | (%+8.4f, %+8.4f)           %7.4f %7.4f | (%+8.4f, %+8.4f)        "
        "   %7.4f %7.4f %+8.4f\n",
        r.name.c_str(), r.detected, r.visible, r.centre.n(), cm.x(), cm.y(), r.centre.rms(),
        r.centre.max(), km.x(), km.y(), r.corners.rms(), r.corners.max(), r.corners.mean_radial());
    const Eigen::Vector2d ca = r.centre.rms_per_axis(), ka = r.corners.rms_per_axis();
    std::printf(
        "  %-11s %-7s %-5s   rms per axis (%7.4f, %7.4f)                  rms per axis "
        "(%7.4f, %7.4f)\n",
        "", "", "", ca.x(), ca.y(), ka.x(), ka.y());
  }
  std::fflush(stdout);
}

void print_measurement(const Measurement& m) {
  std::printf(
      "poses: %d candidates, %d unreachable, %d unsettled, %d not fully visible in all "
      "cameras, %d used; %.1f s (moves, 3 renders and 6 detections per pose)\n",
      m.candidates, m.unreachable, m.unsettled, m.not_visible, m.used, m.seconds);
  print_table(
      "clean renders: detected - ground-truth projection (radial = corner error along "
      "centre->corner, + outward)",
      m.clean);
  char title[160];
  std::snprintf(
      title, sizeof title,
      "with the scenario's sensor noise (read %.2f DN, shot gain %.4f DN/e-, blur %.2f px)",
      m.sensor.read_noise_sigma_dn, m.sensor.shot_noise_gain_dn, m.sensor.defocus_blur_sigma_px);
  print_table(title, m.noisy);
}

class DetectorAccuracyOnRenders : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim::take_mujoco_warnings();
    print_measurement(measurement());
  }
  void TearDown() override {
    for (const auto& w : sim::take_mujoco_warnings()) ADD_FAILURE() << "MuJoCo warning: " << w;
  }
};

TEST_F(DetectorAccuracyOnRenders, EnoughPosesSpreadThroughTheWorkspace) {
  const Measurement& m = measurement();
  EXPECT_GE(m.used, kMinPoses) << "of " << m.candidates << " candidates: " << m.unreachable
                               << " unreachable, " << m.unsettled << " unsettled, " << m.not_visible
                               << " not fully visible";
  EXPECT_EQ(m.unsettled, 0) << "the servo failed to settle at reachable poses";
}

TEST_F(DetectorAccuracyOnRenders, EveryFullyVisibleTagIsDetectedOnCleanImages) {
  for (const auto& r : measurement().clean) {
    EXPECT_EQ(r.detected, r.visible) << r.name;
  }
}

TEST_F(DetectorAccuracyOnRenders, CentreAccuracyOnCleanImages) {
  for (const auto& r : measurement().clean) {
    ASSERT_GE(r.centre.n(), kMinPoses) << r.name;
    const Eigen::Vector2d mean = r.centre.mean();
    EXPECT_LE(r.centre.rms(), kMaxCentreRmsPx) << r.name;
    EXPECT_LE(std::abs(mean.x()), kMaxCentreMeanPx) << r.name << " mean x";
    EXPECT_LE(std::abs(mean.y()), kMaxCentreMeanPx) << r.name << " mean y";
  }
}

TEST_F(DetectorAccuracyOnRenders, MostTagsAreDetectedWithSensorNoise) {
  for (const auto& r : measurement().noisy) {
    ASSERT_GT(r.visible, 0) << r.name;
    EXPECT_GE(static_cast<double>(r.detected) / r.visible, kMinNoisyDetectionRate)
        << r.name << ": " << r.detected << " of " << r.visible;
  }
}

class DetectorAccuracyThroughLenses : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim::take_mujoco_warnings();
    std::printf(
        "\nthrough lenses (cam_left distorted, cam_centre non-square off-centre, cam_right "
        "both)\n");
    print_measurement(lens_measurement());
  }
  void TearDown() override {
    for (const auto& w : sim::take_mujoco_warnings()) ADD_FAILURE() << "MuJoCo warning: " << w;
  }
};

TEST_F(DetectorAccuracyThroughLenses, EveryFullyVisibleTagIsDetectedOnCleanImages) {
  const Measurement& m = lens_measurement();
  EXPECT_GE(m.used, kMinPoses);
  for (const auto& r : m.clean) EXPECT_EQ(r.detected, r.visible) << r.name;
}

TEST_F(DetectorAccuracyThroughLenses, CentreAccuracyOnCleanImages) {
  for (const auto& r : lens_measurement().clean) {
    ASSERT_GE(r.centre.n(), kMinPoses) << r.name;
    const Eigen::Vector2d mean = r.centre.mean();
    EXPECT_LE(r.centre.rms(), kMaxCentreRmsPx) << r.name;
    EXPECT_LE(std::abs(mean.x()), kMaxCentreMeanPx) << r.name << " mean x";
    EXPECT_LE(std::abs(mean.y()), kMaxCentreMeanPx) << r.name << " mean y";
  }
}

TEST_F(DetectorAccuracyThroughLenses, MostTagsAreDetectedWithSensorNoise) {
  for (const auto& r : lens_measurement().noisy) {
    ASSERT_GT(r.visible, 0) << r.name;
    EXPECT_GE(static_cast<double>(r.detected) / r.visible, kMinNoisyDetectionRate)
        << r.name << ": " << r.detected << " of " << r.visible;
  }
}

}  // namespace
}  // namespace sm7
