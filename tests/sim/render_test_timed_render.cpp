// Rendering over time (sim/timed_render.hpp) against analytic cases, with emissive white bodies
// moved at known constant speeds parallel to the image plane (so their projections move at a
// constant speed in pixels, exactly: u = cx + fx X / Z at a constant Z):
//  - an instantaneous timing draws Renderer::render's pixels bit for bit, and a still scene under
//    any timing too (the mean of equal renders is that render);
//  - a global shutter of exposure E: a marker's streak is its still width longer by the travel
//    v E fx / Z px (less one sub-frame spacing: the sub-frames span the exposure's middle), and its
//    coverage centroid is the projection at mid-exposure;
//  - a rolling shutter of line time L: a vertical edge moving at u px/s shifts by u L px per row,
//    in steps of one band;
//  - the default sub-frame count against 64: the difference measured and bounded.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "sim/camera_geometry.hpp"
#include "sim/renderer.hpp"
#include "sim/timed_render.hpp"
#include "support_markers.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

using testing::NoMujocoWarnings;

constexpr double kMarkerRadiusMm = 12.0;
constexpr double kDepthMm = 1200.0;  // of the moving bodies along the optical axis

// A camera looking down at bare floor, away from the robot: every body 1.2 m in front of it stands
// on floor, above it (the bottom row's ray meets depth 1200 mm ~1.2 m below the camera, 2.5 m up).
CameraSpec floor_camera() {
  return {"probe", {-1000.0, 0.0, 2500.0}, {-2000.0, 0.0, 0.0}, 30.0, 640, 480, {}, {}};
}

SceneSpec scene_with(const ObstacleSpec& body) {
  SceneSpec spec;
  spec.cameras = {floor_camera(), floor_camera()};
  spec.cameras[1].name = "unused";
  spec.obstacles.push_back(body);
  return spec;
}

// The point at camera coordinates (x, y, z) mm.
Eigen::Vector3d at_camera(const CameraGeometry& g, double x, double y, double z) {
  return g.p_WC_mm + g.R_CW.transpose() * Eigen::Vector3d(x, y, z);
}

// Coverage of pixel (x, y) by a full-white body: (with − b) / (255 − b), b the same pixel without it.
double coverage(const sm7::GrayImage& with, const sm7::GrayImage& without, int x, int y) {
  const int b = without.at(x, y);
  return b == 255 ? 0.0 : static_cast<double>(with.at(x, y) - b) / (255 - b);
}

// The extent along row y of the pixels whose coverage exceeds `level`, with each end interpolated
// linearly between the last pixel above the level and the first below (px).
double extent_above(const sm7::GrayImage& with, const sm7::GrayImage& without, int y, int x0,
                    int x1, double level) {
  int first = -1, last = -1;
  for (int x = x0; x <= x1; ++x)
    if (coverage(with, without, x, y) > level) {
      if (first < 0) first = x;
      last = x;
    }
  EXPECT_GT(first, x0) << "the body reaches the window's left end";
  EXPECT_LT(last, x1) << "the body reaches the window's right end";
  if (first <= x0 || last >= x1) return -1.0;
  const auto cross = [&](int inside, int outside) {
    const double ci = coverage(with, without, inside, y), co = coverage(with, without, outside, y);
    return inside + (outside - inside) * (ci - level) / (ci - co);
  };
  return cross(last, last + 1) - cross(first, first - 1);
}

// The coverage-weighted centroid over the (2 half + 1)² window around `around` (a streak has no
// full-white pixel to check, unlike testing::coverage_centroid's markers).
Eigen::Vector2d streak_centroid(const sm7::GrayImage& with, const sm7::GrayImage& without,
                                const Eigen::Vector2d& around, int half) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double total = 0.0;
  const int cx = static_cast<int>(around.x()), cy = static_cast<int>(around.y());
  for (int y = std::max(0, cy - half); y <= std::min(with.height - 1, cy + half); ++y)
    for (int x = std::max(0, cx - half); x <= std::min(with.width - 1, cx + half); ++x) {
      const double c = coverage(with, without, x, y);
      sum += c * Eigen::Vector2d(x, y), total += c;
    }
  EXPECT_GT(total, 100.0) << "no streak near " << around.transpose();
  return total > 0.0 ? Eigen::Vector2d(sum / total) : Eigen::Vector2d(-1, -1);
}

class TimedRender : public NoMujocoWarnings {};

// A marker at `centre_C` mm (camera coordinates) moving along the camera's x at v mm/s, through
// the trigger at t_mid: the streak test's scene.
struct MovingMarker {
  SceneSpec spec = scene_with(
      {"marker0", ObstacleShape::kSphere, Eigen::Vector3d::Constant(kMarkerRadiusMm), 1.0, true});
  World world{spec};
  CameraGeometry g = camera_geometry(world, 0);
  Renderer renderer{world};
  double v_mm_per_s = 0.0, t_mid_ms = 0.0;
  Eigen::Vector3d placed_mm = Eigen::Vector3d::Zero();  // the centre state_at put it at last
  Eigen::Vector3d centre_at(double t_ms) const {
    return at_camera(g, -10.0 + v_mm_per_s * (t_ms - t_mid_ms) / 1000.0, 8.0, kDepthMm);
  }
  StateAt state_at() {
    return [this](double t_ms) {
      placed_mm = centre_at(t_ms);
      world.place_mocap("marker0", placed_mm);
      world.forward();
    };
  }
  sm7::GrayImage without() {
    world.park_mocap("marker0");
    world.forward();
    return renderer.render(0);
  }
};

TEST_F(TimedRender, InstantaneousTimingIsTheStillRenderBitForBit) {
  MovingMarker m;
  m.v_mm_per_s = 5000.0;
  StateAt state_at = m.state_at();
  state_at(0.0);
  const sm7::GrayImage still = m.renderer.render(0);
  SensorTiming instant;  // the defaults
  EXPECT_EQ(render_timed(m.renderer, 0, instant, state_at).pixels, still.pixels);
  // The counts matter only when the frame spans time; latencies never change the pixels.
  instant.subframes = 3, instant.band_rows = 1, instant.latency_ms = 20.0;
  instant.encoder_latency_ms = 4.0;
  EXPECT_EQ(render_timed(m.renderer, 0, instant, state_at).pixels, still.pixels);
}

TEST_F(TimedRender, AStillSceneIsTheStillRenderUnderAnyTiming) {
  MovingMarker m;  // v = 0: the scene at every instant is the one at t = 0
  StateAt state_at = m.state_at();
  state_at(0.0);
  const sm7::GrayImage still = m.renderer.render(0);
  SensorTiming t;
  t.exposure_ms = 8.0, t.line_time_us = 30.0, t.subframes = 5, t.band_rows = 7;
  // n equal values: (n p + n / 2) / n = p in integer arithmetic.
  EXPECT_EQ(render_timed(m.renderer, 0, t, state_at).pixels, still.pixels);
}

// Global shutter, exposure E = 8 ms, 8 sub-frames: the marker's projection travels s = 40 px over
// the exposure. The streak is the mean of 8 discs spaced s / 8 = 5 px, so along the row through its
// middle the coverage above half of one sub-frame's share (0.5 / 8) spans the still disc's width at
// coverage 0.5 plus the first-to-last sub-frame travel s (8 − 1) / 8 = 35 px; the continuous
// exposure's streak is s / 8 longer (the sub-frame spacing). Tolerance 2 px: the renderer samples
// coverage at pixel centres (no antialiasing), so each of the four ends (the streak's two, the still
// disc's two) is located to half a pixel; the grey rounding of a mean moves a level crossing by
// < 1 / 20 px (one sub-frame's share is >= 20 grey levels here). The coverage centroid is the mean of the sub-frames' centroids,
// placed symmetrically about mid-exposure on a straight line at constant speed: the projection at
// mid-exposure, within the project's 0.25 px bound of a marker centroid against its projection
// (tests/sim/render_test_projection.cpp).
TEST_F(TimedRender, ExposureStreakHasTheAnalyticLengthAndCentroid) {
  MovingMarker m;
  SensorTiming t;
  t.exposure_ms = 8.0;
  const double travel_px = 40.0;
  m.t_mid_ms = 0.5 * t.exposure_ms;
  m.v_mm_per_s = travel_px * kDepthMm / (m.g.fx_px * t.exposure_ms / 1000.0);
  StateAt state_at = m.state_at();
  const sm7::GrayImage streak = render_timed(m.renderer, 0, t, state_at);
  state_at(m.t_mid_ms);
  const sm7::GrayImage still = m.renderer.render(0);
  const sm7::GrayImage without = m.without();

  const Eigen::Vector2d mid_px = *m.g.project(m.centre_at(m.t_mid_ms));
  const int row = static_cast<int>(std::lround(mid_px.y()));
  const int x0 = static_cast<int>(mid_px.x()) - 50, x1 = static_cast<int>(mid_px.x()) + 50;
  const double still_width = extent_above(still, without, row, x0, x1, 0.5);
  const double streak_length = extent_above(streak, without, row, x0, x1, 0.5 / t.subframes);
  const double subframe_spacing = travel_px / t.subframes;
  std::cout << "still width " << still_width << " px, streak " << streak_length << " px\n";
  EXPECT_GT(still_width, 2.0 * kMarkerRadiusMm * m.g.fx_px / kDepthMm - 2.0);  // the disc found
  EXPECT_NEAR(streak_length, still_width + travel_px - subframe_spacing, 2.0);
  EXPECT_NEAR(streak_length, still_width + travel_px, subframe_spacing + 2.0);
  // The centroid at mid-exposure.
  const Eigen::Vector2d centroid = streak_centroid(streak, without, mid_px, 45);
  EXPECT_LE((centroid - mid_px).norm(), 0.25)
      << centroid.transpose() << " vs " << mid_px.transpose();
  // The ground truth says the same: the middle of the exposure, and the travel as the blur.
  const TimedPointTruth truth =
      timed_point_truth(m.world, 0, t, state_at, [&](const World&) { return m.placed_mm; });
  EXPECT_DOUBLE_EQ(truth.time_ms, m.t_mid_ms);
  ASSERT_TRUE(truth.pixel_px);
  EXPECT_LE((*truth.pixel_px - mid_px).norm(), 1e-6);
  EXPECT_NEAR(truth.blur_px, travel_px, 1e-6 * travel_px);
}

// The default sub-frame count against 64 for the streak above: every pixel of the 8-sub-frame mean
// is within (1/8 + 1/64)(255 − b) + 1 grey levels of the 64-sub-frame one (the midpoint rule misses
// at most one sub-interval's share at each of a pixel's two crossings by the disc's edge, 1 / (2 n)
// each, and each mean rounds by half a level), and the centroids agree within the 0.25 px bound.
TEST_F(TimedRender, SubframeErrorAgainstSixtyFourIsBounded) {
  MovingMarker m;
  SensorTiming t;
  t.exposure_ms = 8.0;
  m.t_mid_ms = 0.5 * t.exposure_ms;
  m.v_mm_per_s = 40.0 * kDepthMm / (m.g.fx_px * t.exposure_ms / 1000.0);
  StateAt state_at = m.state_at();
  const sm7::GrayImage coarse = render_timed(m.renderer, 0, t, state_at);
  SensorTiming fine = t;
  fine.subframes = 64;
  const sm7::GrayImage dense = render_timed(m.renderer, 0, fine, state_at);
  const sm7::GrayImage without = m.without();
  double worst = 0.0, sum = 0.0, worst_share = 0.0;
  int changed = 0;
  for (int y = 0; y < coarse.height; ++y)
    for (int x = 0; x < coarse.width; ++x) {
      const int d = std::abs(coarse.at(x, y) - dense.at(x, y));
      const int b = without.at(x, y);
      const double bound = (1.0 / t.subframes + 1.0 / fine.subframes) * (255 - b) + 1.0;
      EXPECT_LE(d, bound) << "pixel " << x << ", " << y;
      worst = std::max<double>(worst, d), sum += d, changed += d > 0;
      if (b < 255) worst_share = std::max(worst_share, d / (255.0 - b));
    }
  const Eigen::Vector2d mid_px = *m.g.project(m.centre_at(m.t_mid_ms));
  const Eigen::Vector2d c8 = streak_centroid(coarse, without, mid_px, 45);
  const Eigen::Vector2d c64 = streak_centroid(dense, without, mid_px, 45);
  std::cout << "subframes " << t.subframes << " vs " << fine.subframes << " (streak 40 px): worst "
            << worst << " grey levels (" << worst_share << " of the contrast), " << changed
            << " pixels differ, mean over them " << (changed ? sum / changed : 0.0)
            << "; centroid moves " << (c8 - c64).norm() << " px\n";
  EXPECT_LE((c8 - c64).norm(), 0.25);
}

// Rolling shutter, exposure 0, line time L = 30 us, bands of 8 rows: a fronto-parallel white slab's
// left edge (vertical in the image) moving right at u = 4000 px/s. Row r shows the instant of its
// band's middle row, (8 floor(r / 8) + 3.5) L, so its edge is at x_mid + u (that instant − the
// frame's middle): skewed by u L = 0.12 px per row, in steps of 8 u L = 0.96 px. The edge of a row
// is read from the coverage sum over a window the slab fills to its right end (x1 + 0.5 − sum):
// pixels sampled at their centres put it within 0.5 px (the edge's phase avoids exact ties). The skew fitted over all rows is u L within the band's
// staircase (the least-squares slope of the staircase is u L exactly for whole bands: 480 = 60 x 8)
// plus the edge error spread over the frame (0.5 px over 480 rows).
TEST_F(TimedRender, RollingShutterSkewsAMovingEdgeByItsLineTime) {
  const double half_mm = 700.0;  // the slab's half width and height: it fills every row
  SceneSpec spec = scene_with({"slab", ObstacleShape::kBox, {half_mm, half_mm, 1.0}, 1.0, true});
  World world(spec);
  const CameraGeometry g = camera_geometry(world, 0);
  Renderer renderer(world);
  SensorTiming t;
  t.line_time_us = 30.0;
  const int h = g.height_px;
  const double u_px_per_s = 4000.0;
  const double face_mm = kDepthMm - 1.0;  // the face toward the camera
  const double t_mid_ms = t.row_start_ms(0.5 * (h - 1));
  const double x_mid_px = 200.3;  // the edge at the frame's middle instant
  const double edge_mm_mid = (x_mid_px - g.cx_px) * face_mm / g.fx_px;
  const double v_mm_per_s = u_px_per_s * face_mm / g.fx_px;
  const Eigen::Matrix3d R_WB = g.R_CW.transpose();  // the slab's axes along the camera's
  StateAt state_at = [&](double t_ms) {
    const double edge_mm = edge_mm_mid + v_mm_per_s * (t_ms - t_mid_ms) / 1000.0;
    world.place_mocap("slab", at_camera(g, edge_mm + half_mm, 0.0, kDepthMm), R_WB);
    world.forward();
  };
  const sm7::GrayImage image = render_timed(renderer, 0, t, state_at);
  world.park_mocap("slab");
  world.forward();
  const sm7::GrayImage without = renderer.render(0);

  const double per_row_px = u_px_per_s * t.line_time_us * 1e-6;
  const int x0 = 150, x1 = 300;  // the edge stays within 200 ± 30 px
  double sr = 0, se = 0, srr = 0, sre = 0, worst = 0.0, mean_error = 0.0;
  for (int r = 0; r < h; ++r) {
    double sum = 0.0;
    for (int x = x0; x <= x1; ++x) sum += coverage(image, without, x, r);
    const double edge = x1 + 0.5 - sum;
    const double band_mid = t.band_rows * (r / t.band_rows) + 0.5 * (t.band_rows - 1);
    const double expected = x_mid_px + per_row_px * (band_mid - 0.5 * (h - 1));
    EXPECT_NEAR(edge, expected, 0.5) << "row " << r;
    worst = std::max(worst, std::abs(edge - expected));
    mean_error += (edge - expected) / h;
    sr += r, se += edge, srr += double(r) * r, sre += r * edge;
  }
  const double slope = (h * sre - sr * se) / (h * srr - sr * sr);
  std::cout << "rolling skew " << slope << " px/row (analytic " << per_row_px
            << "), worst edge error " << worst << " px, mean " << mean_error << " px\n";
  // Each band's edge is quantised alike (its rows share an instant), but the bands' edges step by
  // 0.96 px, 2.4 periods of the pixel grid over the frame: the mean of the quantisation's sawtooth
  // over them is within 0.1 px of 0 (the full periods' means ~0, the 0.4 left over weighs 1/6 and
  // averages within 0.3 px). A band read at its first row's instant instead of its middle's would
  // be off by 3.5 u L = 0.42 px.
  EXPECT_LE(std::abs(mean_error), 0.1);
  // 0.5 px at both ends of the frame: a slope error of at most 1 / (h − 1) px per row.
  EXPECT_NEAR(slope, per_row_px, 1.0 / (h - 1));
}

}  // namespace
}  // namespace sm7::sim
