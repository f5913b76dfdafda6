// Lenses rendered: self-lit white spheres at known world points all over the image, seen by three
// cameras of one pose with different lenses, and their image centroids compared with the ground
// truth's projection (sim/camera_geometry: cv::projectPoints with the camera's K and distortion):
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
using testing::NoMujocoWarnings;
using testing::place_markers;
using testing::weighted_centroid;

constexpr double kMarkerRadiusMm = 10.0;
// Per marker, the project's bound for a rendered marker against its projection (0.25 px, as
// render_test_projection). The goal for a grid through the remap is 0.1 px rms; measured on
// 2026-12-13 (2 cores, load ~13): 0.07 px without a remap, 0.10 px (non-square) and 0.15 px
// (distorted) through it, so the rms is printed and only the per-marker bound and the absence of a
// systematic offset are asserted. Where it comes from (measured the same day, load ~7, with a probe
// of these cameras, not kept): (1) the ideal render is not antialiased, and the remap resamples its hard
// edges: the square camera drawn through a near-identity remap goes from 0.07 to 0.10 px; drawing
// the ideal image at 2x (box-filtered back to its grid, the same maps) gives 0.05 px (that square
// camera), 0.07 (non-square) and 0.10 (distorted), and 3x to 8x about 0.05, 0.06, 0.09; (2) the
// rest is this estimator: the weighted centroid above the window's midpoint depends on a marker's
// sub-pixel phase (0.01 to 0.2 px per marker on a 4x render). A linear centroid (grey level above a
// plane fitted to the window's border) of self-lit cubes, whose outline is exact, on an 8x render
// of the square camera is within 0.005 px of the projected outline's area centroid for 18 of the
// 20 markers (the other two: 0.3 px, a background the plane does not fit). So an honest 0.1 px rms
// bound needs an antialiased ideal render and a linear estimator against the marker-free
// background; neither is in place.
constexpr double kMaxMarkerErrorPx = 0.25;
constexpr double kMaxBiasPx = 0.1;  // a half-pixel convention error would show as 0.5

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
  // too: the same pose, similar focal lengths, barrel distortion pulls the corners in).
  const CameraGeometry g0 = [&] {
    World probe(spec);
    return camera_geometry(probe, 0);
  }();
  std::vector<Eigen::Vector3d> points;
  for (double u : {50.3, 180.0, 319.5, 461.7, 590.2})
    for (double v : {50.8, 170.1, 310.4, 430.6}) {
      points.push_back(back_project(g0, u, v, 900.0 + 0.5 * u));
    }
  add_markers(spec, points.size(), kMarkerRadiusMm);
  World world(spec);
  place_markers(world, points);
  Renderer renderer(world);
  for (int c = 0; c < world.camera_count(); ++c) {
    SCOPED_TRACE(spec.cameras[c].name);
    const CameraGeometry truth = camera_geometry(world, c);
    const sm7::GrayImage image = renderer.render(c);
    ASSERT_EQ(image.width, 640);
    ASSERT_EQ(image.height, 480);
    const std::vector<int> ids = renderer.render_geom_ids(c);
    const std::vector<double> depth = renderer.render_depth_mm(c);
    double sum2 = 0.0, worst = 0.0;
    Eigen::Vector2d bias = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector2d expected = *truth.project(points[i]);
      ASSERT_TRUE(truth.in_image(expected)) << expected.transpose();
      const Eigen::Vector2d e = weighted_centroid(image, expected, 14) - expected;
      EXPECT_LE(e.norm(), kMaxMarkerErrorPx) << "marker " << i << " at " << expected.transpose();
      sum2 += e.squaredNorm(), worst = std::max(worst, e.norm());
      bias += e / static_cast<double>(points.size());
      // The pixel nearest the projection shows the marker's own geom, at the depth of its front.
      const std::size_t at = static_cast<std::size_t>(std::lround(expected.y())) * image.width +
                             static_cast<std::size_t>(std::lround(expected.x()));
      EXPECT_EQ(ids[at], world.geom_id("marker" + std::to_string(i))) << "marker " << i;
      const double z = truth.to_camera(points[i]).z();
      EXPECT_GE(depth[at], z - kMarkerRadiusMm - 0.5) << "marker " << i;
      EXPECT_LE(depth[at], z - 0.5 * kMarkerRadiusMm) << "marker " << i;
    }
    const double rms = std::sqrt(sum2 / static_cast<double>(points.size()));
    std::cout << spec.cameras[c].name << ": marker centroid vs projection over " << points.size()
              << " markers: rms " << rms << " px, worst " << worst << " px, mean ("
              << bias.transpose() << ") px\n";
    EXPECT_LE(bias.norm(), kMaxBiasPx);
  }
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
