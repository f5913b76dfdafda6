// Lenses rendered: self-lit white spheres at known world points all over the image, seen by three
// cameras of one pose with different lenses, and their image centroids compared with those of the
// ground truth's projection of each sphere (sim/camera_geometry: cv::projectPoints with the camera's
// K and distortion):
// - square pixels with an off-centre principal point (MuJoCo's frustum of K, no remap);
// - non-square pixels, off-centre (an ideal render remapped to the aspect);
// - non-square, off-centre and distorted (barrel and tangential terms, through the remap).
// Segmentation and depth go through the same remap: the marker's own geom and its depth are where
// the ground truth projects it.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iostream>

#include "sim/camera_geometry.hpp"
#include "sim/renderer.hpp"
#include "support_markers.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

using testing::add_markers;
using testing::back_project;
using testing::coverage_centroid;
using testing::NoMujocoWarnings;
using testing::place_markers;
using testing::sphere_image_centroid;

constexpr double kMarkerRadiusMm = 10.0;
// The bound for the grid through each lens: 0.1 px rms of the markers' image centroids against the
// centroids cv::projectPoints gives their images (sphere_image_centroid; a sphere's image centroid
// lies up to 0.04 px outward of its centre's projection here). Measured on 2026-12-13 (2 cores,
// idle), 80 markers per camera: square 0.074 px rms (worst 0.175), non-square 0.069 (0.146),
// distorted 0.084 (0.176). All three are the same point-sampled (not antialiased) MuJoCo render:
// the remap adds little to its aliasing. A probe on the unshifted 20 markers that drew the ideal
// image 2x (3x) finer and box-filtered it before the remap, not kept, gave 0.018 (0.012) px
// non-square and 0.028 (0.018) px distorted, against 0.078 and 0.056 px. It is not the renderer's
// way: a camera without a remap would then be drawn less accurately than one with, and a study
// of k1 from 0 would compare two renderers. An earlier estimator, a centroid weighted by the
// grey level above the window's midpoint, measured 0.07 / 0.10 / 0.15 px on the same renders: its
// threshold follows a marker's sub-pixel phase and a background edge behind it.
constexpr double kMaxRmsPx = 0.1;
constexpr double kMaxMarkerErrorPx = 0.25;  // the project's bound for one rendered marker
constexpr int kWindowHalfPx = 14;           // markers are 7-9 px in radius; 130 px apart

// Three cameras at one pose looking at bare floor (away from the robot), each with its own lens.
std::vector<CameraSpec> lens_cameras() {
  CameraSpec base{"square", {-1000.0, 0.0, 1000.0}, {-2500.0, 300.0, 0.0}, 30.0, 640, 480, {}, {}};
  std::vector<CameraSpec> cams(3, base);
  cams[0].intrinsics = Intrinsics{800.0, 800.0, 300.2, 251.7};
  cams[1].name = "nonsquare";
  cams[1].intrinsics = Intrinsics{820.0, 780.0, 331.4, 228.9};
  cams[2].name = "distorted";
  cams[2].intrinsics = Intrinsics{810.0, 790.0, 322.0, 236.0};
  cams[2].distortion = Distortion{-0.3, 0.12, 0.002, -0.0015, 0.0};
  for (auto& c : cams)
    c.fovy_deg = 2.0 * std::atan(0.5 * c.height_px / c.intrinsics->fy_px) * 180.0 / M_PI;
  return cams;
}

class LensRender : public NoMujocoWarnings {};

TEST_F(LensRender, MarkerGridMatchesTheProjectionThroughEachLens) {
  SceneSpec spec;
  spec.cameras = lens_cameras();
  // Markers placed through the first camera's pinhole, 5 x 4 over its image (the others see them
  // too: the same pose, similar focal lengths, barrel distortion pulls the corners in), the grid
  // shifted by a quarter pixel at a time so that each marker is seen at four sub-pixel phases.
  const CameraGeometry g0 = [&] {
    World probe(spec);
    return camera_geometry(probe, 0);
  }();
  const auto grid = [&](double shift_px) {
    std::vector<Eigen::Vector3d> points;
    for (double u : {50.3, 180.0, 319.5, 461.7, 590.2})
      for (double v : {50.8, 170.1, 310.4, 430.6})
        points.push_back(back_project(g0, u + shift_px, v + shift_px, 900.0 + 0.5 * u));
    return points;
  };
  const std::size_t n = grid(0.0).size();
  add_markers(spec, n, kMarkerRadiusMm);
  World world(spec);
  Renderer renderer(world);
  // The views without the markers (behind the cameras, which share one pose).
  const Eigen::Vector3d behind = g0.p_WC_mm - 3000.0 * g0.R_CW.row(2).transpose();
  place_markers(world, std::vector<Eigen::Vector3d>(n, behind));
  std::vector<sm7::GrayImage> backgrounds;
  for (int c = 0; c < world.camera_count(); ++c) backgrounds.push_back(renderer.render(c));
  std::vector<double> sum2(world.camera_count()), worst(world.camera_count());
  double outward = 0.0;  // how far a sphere's image centroid lies from its centre's projection
  for (const double shift_px : {0.0, 0.25, 0.5, 0.75}) {
    const std::vector<Eigen::Vector3d> points = grid(shift_px);
    place_markers(world, points);
    for (int c = 0; c < world.camera_count(); ++c) {
      SCOPED_TRACE(spec.cameras[c].name + " shifted by " + std::to_string(shift_px) + " px");
      const CameraGeometry truth = camera_geometry(world, c);
      const sm7::GrayImage image = renderer.render(c);
      ASSERT_EQ(image.width, 640);
      ASSERT_EQ(image.height, 480);
      const std::vector<int> ids = renderer.render_geom_ids(c);
      const std::vector<double> depth = renderer.render_depth_mm(c);
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d centre = *truth.project(points[i]);
        ASSERT_TRUE(truth.in_image(centre)) << centre.transpose();
        const Eigen::Vector2d expected = sphere_image_centroid(truth, points[i], kMarkerRadiusMm);
        outward = std::max(outward, (expected - centre).norm());
        const Eigen::Vector2d e =
            coverage_centroid(image, backgrounds[c], centre, kWindowHalfPx) - expected;
        EXPECT_LE(e.norm(), kMaxMarkerErrorPx) << "marker " << i << " at " << expected.transpose();
        sum2[c] += e.squaredNorm(), worst[c] = std::max(worst[c], e.norm());
        // The pixel nearest the projection shows the marker's own geom, at the depth of its front.
        const std::size_t at = static_cast<std::size_t>(std::lround(centre.y())) * image.width +
                               static_cast<std::size_t>(std::lround(centre.x()));
        EXPECT_EQ(ids[at], world.geom_id("marker" + std::to_string(i))) << "marker " << i;
        const double z = truth.to_camera(points[i]).z();
        EXPECT_GE(depth[at], z - kMarkerRadiusMm - 0.5) << "marker " << i;
        EXPECT_LE(depth[at], z - 0.5 * kMarkerRadiusMm) << "marker " << i;
      }
    }
  }
  for (int c = 0; c < world.camera_count(); ++c) {
    const double rms = std::sqrt(sum2[c] / (4.0 * static_cast<double>(n)));
    std::cout << spec.cameras[c].name << ": marker centroid vs the projected sphere's over "
              << 4 * n << " markers: rms " << rms << " px, worst " << worst[c] << " px\n";
    EXPECT_LE(rms, kMaxRmsPx) << spec.cameras[c].name;
  }
  std::cout << "a sphere's image centroid lies up to " << outward
            << " px from its centre's projection\n";
}

TEST_F(LensRender, TheDistortionIsVisible) {
  // The same scene through the distorted lens and through its undistorted twin differ: the remap
  // is not the identity (a corner marker moves by several pixels).
  const std::vector<CameraSpec> cams = lens_cameras();
  CameraSpec twin = cams[2];
  twin.distortion = Distortion{};
  const Eigen::Vector3d p_C(0.38 * 1000.0, 0.28 * 1000.0, 1000.0);
  CameraGeometry a, b;
  a.fx_px = b.fx_px = twin.intrinsics->fx_px, a.fy_px = b.fy_px = twin.intrinsics->fy_px;
  a.cx_px = b.cx_px = twin.intrinsics->cx_px, a.cy_px = b.cy_px = twin.intrinsics->cy_px;
  a.distortion = cams[2].distortion;
  EXPECT_GT((*a.project(p_C) - *b.project(p_C)).norm(), 5.0);
}

}  // namespace
}  // namespace sm7::sim
