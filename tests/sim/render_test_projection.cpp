// Ground-truth projection agrees with what the renderer draws: small self-lit white spheres at known
// world points all over the image, rendered, and their image centroids compared with the pinhole
// projection read back from MuJoCo (sim/camera_geometry). Also: the projection's camera agrees with
// the scenario-side construction, and rendering is deterministic.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "sim/camera_geometry.hpp"
#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "support_markers.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

using testing::add_markers;
using testing::back_project;
using testing::bright_centroid;
using testing::place_markers;
using testing::NoMujocoWarnings;

constexpr double kMarkerRadiusMm = 8.0;

// A camera looking away from the robot at bare floor, so every marker stands on a uniform background.
CameraSpec floor_camera() {
  return {"probe", {-1000.0, 0.0, 1000.0}, {-2500.0, 300.0, 0.0}, 30.0, 640, 480, {}, {}};
}

class Projection : public NoMujocoWarnings {};

TEST_F(Projection, RenderedMarkerCentroidsMatchGroundTruthProjection) {
  // First a world with no markers, only to read the camera's geometry for placing them.
  SceneSpec spec;
  spec.cameras = {floor_camera(), floor_camera()};
  spec.cameras[1].name = "unused";
  const CameraGeometry g = [&] {
    World probe(spec);
    return camera_geometry(probe, 0);
  }();
  std::vector<Eigen::Vector3d> points;
  for (double u : {40.3, 180.0, 319.5, 461.7, 600.2})
    for (double v : {40.8, 170.1, 310.4, 440.6})
      points.push_back(back_project(g, u, v, 700.0 + 0.6 * u));
  add_markers(spec, points.size(), kMarkerRadiusMm);
  World world(spec);
  place_markers(world, points);
  const CameraGeometry truth = camera_geometry(world, 0);
  Renderer renderer(world);
  const sm7::GrayImage image = renderer.render(0);

  double worst = 0.0;
  Eigen::Vector2d bias = Eigen::Vector2d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector2d expected = *truth.project(p);
    const Eigen::Vector2d rendered = bright_centroid(image, expected, 20);
    // 0.25 px: the project's bound. Expected error: a disk of ~7 px radius sampled at pixel centres
    // has a centroid error of a few hundredths of a pixel; the perspective shift of a sphere's
    // outline centroid is ~1e-5 px here.
    EXPECT_LE((rendered - expected).norm(), 0.25)
        << "marker at " << p.transpose() << " px " << expected.transpose();
    worst = std::max(worst, (rendered - expected).norm());
    bias += (rendered - expected) / static_cast<double>(points.size());
  }
  std::cout << "marker centroid vs projection over " << points.size() << " markers: worst " << worst
            << " px, mean (" << bias.transpose() << ") px\n";
  // No systematic offset: a half-pixel convention error would show here as 0.5 px.
  EXPECT_LE(bias.norm(), 0.05);
}

TEST_F(Projection, MujocoCameraMatchesTheSpecConstruction) {
  World world(testing::two_camera_scene());
  for (int c = 0; c < world.camera_count(); ++c) {
    const CameraSpec& spec = world.spec().cameras[c];
    const CameraGeometry g = camera_geometry(world, c);
    // Tolerances: MuJoCo stores the camera frame as a quaternion from the 17-digit xyaxes we wrote.
    EXPECT_LE((g.R_CW - camera_rotation_CW(spec)).norm(), 1e-9);
    EXPECT_LE((g.p_WC_mm - spec.position_mm).norm(), 1e-9);
    EXPECT_LE((g.R_CW * g.R_CW.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    // The look-at point projects onto the principal point.
    EXPECT_LE((*g.project(spec.look_at_mm) - Eigen::Vector2d(g.cx_px, g.cy_px)).norm(), 1e-6);
    EXPECT_DOUBLE_EQ(g.cx_px, 319.5);
    EXPECT_DOUBLE_EQ(g.cy_px, 239.5);
  }
}

TEST_F(Projection, RenderingIsDeterministic) {
  World world(testing::two_camera_scene());
  SimRobot robot(world);
  robot.move_to({0.2, -0.9, 80.0, 0.7});
  world.forward();
  Renderer a(world);
  const sm7::GrayImage first = a.render(0);
  const sm7::GrayImage again = a.render(0);
  a.render(1);  // another camera in between changes nothing
  const sm7::GrayImage third = a.render(0);
  Renderer b(world);  // a second context in the same process
  const sm7::GrayImage fourth = b.render(0);
  EXPECT_EQ(first.pixels, again.pixels);
  EXPECT_EQ(first.pixels, third.pixels);
  EXPECT_EQ(first.pixels, fourth.pixels);
  // The robot is in view: the image is not blank.
  const auto [lo, hi] = std::minmax_element(first.pixels.begin(), first.pixels.end());
  EXPECT_GT(*hi - *lo, 100);
}

}  // namespace
}  // namespace sm7::sim
