// Segmentation and depth of cameras with non-square pixels (fx ≠ fy) against geometry, as exact as a
// pinhole camera's: the tool tag's plate seen by a square-pixel pinhole (the reference), by an
// undistorted camera with fx ≠ fy, and by a distorted one with fx ≠ fy in its rectified view
// (LensImage::kRectified: the same K, no distortion), at several poses. The truth is computed here
// from MuJoCo's geom pose and size and the camera's K alone:
// - depth: on the plate's face every inner pixel's depth is the camera-frame z where the pixel's
//   ray K⁻¹ (u, v, 1) meets the face's plane;
// - mask: the plate's silhouette is the convex hull of its eight corners projected with K; sampled
//   at the pixels' centres (as MuJoCo's point-sampled raster draws it) it is the mask, but for
//   pixels whose centre lies within kEdgeBandPx of its outline, and the mask's centroid is the
//   sampled silhouette's. (Not the polygon's own centroid: a plate some 50 px across whose edges
//   run along the pixel rows samples to a centroid up to 0.3 px from it, here the pinhole's as any
//   camera's; that distance is printed too.)
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>

#include "sim/camera_geometry.hpp"
#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "sim/tag_geometry.hpp"
#include "sim/units.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

using testing::NoMujocoWarnings;

// The bounds, the same for every camera. Depth: 0.1 mm (a 24-bit depth buffer at about 2.2 m steps
// by hundredths of a millimetre; the pinhole's face pixels lie within 0.05 mm). Edge band: 0.1 px,
// how far from its own centre a non-square camera's pixel may take its label (sim/render_plan.hpp,
// label_plan: 0.5 / 5 px at most). Centroid: 0.1 px. Measured on 2026-12-21: the pinhole 0.046 mm
// and 0.011 px, the non-square cameras 0.042 / 0.041 mm and 0.049 / 0.051 px. Before non-square
// pixels' labels were drawn finer (a nearest resample of the square-pixel ideal image of focal length
// max(fx, fy)) they measured 3.0 / 2.7 mm and 0.53 / 0.54 px, and some 50 pixels a view more than
// 0.1 px inside or outside the outline took the wrong label.
constexpr double kMaxDepthErrorMm = 0.1;
constexpr double kEdgeBandPx = 0.1;
constexpr double kMaxCentroidErrorPx = 0.1;

// The cameras (one pose, 2.2 m in front of the robot, looking at the tag).
std::vector<CameraSpec> cameras() {
  CameraSpec base{"pinhole", {2650.0, -50.0, 800.0}, {450.0, -50.0, 200.0}, 18.0, 640, 480, {}, {}};
  std::vector<CameraSpec> cams(3, base);
  cams[1].name = "nonsquare";
  cams[1].intrinsics = Intrinsics{1530.0, 1510.0, 326.4, 233.1};
  cams[2].name = "distorted_nonsquare";
  cams[2].intrinsics = Intrinsics{1490.0, 1525.0, 311.7, 246.2};  // fy the larger here
  cams[2].distortion = Distortion{-0.25, 0.1, 0.0005, -0.0004, 0.0};
  for (auto& c : cams)
    if (c.intrinsics)
      c.fovy_deg = 2.0 * std::atan(0.5 * c.height_px / c.intrinsics->fy_px) * 180.0 / M_PI;
  return cams;
}

// The plate's eight corners in world (mm), from MuJoCo's geom pose and half sizes.
std::array<Eigen::Vector3d, 8> plate_corners(const World& world, int geom) {
  const mjModel* m = world.model();
  const mjData* d = world.data();
  const Eigen::Vector3d p(d->geom_xpos[3 * geom], d->geom_xpos[3 * geom + 1],
                          d->geom_xpos[3 * geom + 2]);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->geom_xmat + 9 * geom);
  std::array<Eigen::Vector3d, 8> out;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d s((k & 1 ? 1 : -1) * m->geom_size[3 * geom],
                            (k & 2 ? 1 : -1) * m->geom_size[3 * geom + 1],
                            (k & 4 ? 1 : -1) * m->geom_size[3 * geom + 2]);
    out[k] = m_to_mm(1.0) * (p + R * s);
  }
  return out;
}

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// The convex hull of the points, counter-clockwise in the image's (x right, y down) axes as
// Andrew's monotone chain gives it.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

// How far p lies inside the convex polygon (negative: outside), px.
double inside_by(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p) {
  double d = HUGE_VAL;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    d = std::min(d, cross(a, b, p) / (b - a).norm());
  }
  return d;
}

// The polygon's area-weighted centroid.
Eigen::Vector2d polygon_centroid(const std::vector<Eigen::Vector2d>& hull) {
  double area = 0.0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    const double w = a.x() * b.y() - b.x() * a.y();
    area += w, c += w * (a + b);
  }
  return c / (3.0 * area);
}

class RectifiedLabels : public NoMujocoWarnings {};

TEST_F(RectifiedLabels, DepthAndMaskOfNonSquarePixelsAreAsExactAsAPinholes) {
  SceneSpec spec = testing::two_camera_scene();
  spec.cameras = cameras();
  World world(spec);
  SimRobot robot(world);
  Renderer renderer(world);
  const int tool_tag = world.geom_id(kToolTagGeom);
  std::vector<double> worst_depth(spec.cameras.size()), worst_centroid(spec.cameras.size());
  std::vector<double> sum_depth(spec.cameras.size()), worst_polygon(spec.cameras.size());
  std::vector<long> count(spec.cameras.size());
  // The tag facing the cameras at four poses (sub-pixel phases and tilts of the plate differ).
  for (const std::array<double, 4>& q : {std::array<double, 4>{-0.05, -1.05, 140.0, 1.1},
                                         {0.10, -1.20, 90.0, 1.0},
                                         {-0.20, -0.90, 120.0, 1.2},
                                         {0.05, -1.10, 60.0, 0.9}}) {
    robot.move_to({q[0], q[1], q[2], q[3]});
    world.forward();
    const TagPose tag = tag_pose(world, kToolTagGeom);
    const std::array<Eigen::Vector3d, 8> corners = plate_corners(world, tool_tag);
    for (int c = 0; c < world.camera_count(); ++c) {
      SCOPED_TRACE(spec.cameras[c].name + " at theta1 " + std::to_string(q[0]));
      const LensImage image = LensImage::kRectified;  // the sensor's own for undistorted cameras
      const CameraGeometry g = camera_geometry(world, c);
      const std::vector<int> ids = renderer.render_geom_ids(c, image);
      const std::vector<double> depth = renderer.render_depth_mm(c, image);
      ASSERT_EQ(ids.size(), static_cast<std::size_t>(g.width_px) * g.height_px);
      ASSERT_EQ(depth.size(), ids.size());
      const Eigen::Matrix3d K = g.K();  // fx, fy, cx, cy: no distortion in the rectified view
      const auto at = [&](int u, int v) {
        return ids[static_cast<std::size_t>(v) * g.width_px + u];
      };
      // The face's plane in the camera frame: n . p = n . centre.
      const Eigen::Vector3d n = g.R_CW * tag.normal, p0 = g.to_camera(tag.centre_mm);
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      long pixels = 0, inner = 0;
      for (int v = 0; v < g.height_px; ++v) {
        for (int u = 0; u < g.width_px; ++u) {
          if (at(u, v) != tool_tag) continue;
          sum += Eigen::Vector2d(u, v), ++pixels;
          // Inner face pixels only: the plate's 3 mm sides can be drawn at the silhouette's edge.
          if (u == 0 || v == 0 || u + 1 == g.width_px || v + 1 == g.height_px ||
              at(u - 1, v) != tool_tag || at(u + 1, v) != tool_tag || at(u, v - 1) != tool_tag ||
              at(u, v + 1) != tool_tag)
            continue;
          const Eigen::Vector3d ray = K.inverse() * Eigen::Vector3d(u, v, 1.0);  // z = 1
          const double e = std::abs(depth[static_cast<std::size_t>(v) * g.width_px + u] -
                                    n.dot(p0) / n.dot(ray));
          worst_depth[c] = std::max(worst_depth[c], e);
          sum_depth[c] += e, ++count[c], ++inner;
        }
      }
      ASSERT_GT(inner, 1000);
      std::vector<Eigen::Vector2d> projected;
      for (const Eigen::Vector3d& p : corners) {
        const Eigen::Vector3d h = K * g.to_camera(p);
        projected.emplace_back(h.x() / h.z(), h.y() / h.z());
      }
      const std::vector<Eigen::Vector2d> hull = convex_hull(projected);
      // The silhouette sampled at the pixels' centres, as a point-sampling renderer draws it: every
      // pixel whose centre lies more than kEdgeBandPx inside (outside) it is the plate's (not).
      Eigen::Vector2d truth_sum = Eigen::Vector2d::Zero();
      long truth_pixels = 0, wrong = 0;
      for (int v = 0; v < g.height_px; ++v) {
        for (int u = 0; u < g.width_px; ++u) {
          const double d = inside_by(hull, Eigen::Vector2d(u, v));
          if (d > 0.0) truth_sum += Eigen::Vector2d(u, v), ++truth_pixels;
          if ((d > kEdgeBandPx && at(u, v) != tool_tag) ||
              (d < -kEdgeBandPx && at(u, v) == tool_tag))
            ++wrong;
        }
      }
      EXPECT_EQ(wrong, 0) << "pixels more than " << kEdgeBandPx << " px from the outline";
      const Eigen::Vector2d mask_centroid = sum / static_cast<double>(pixels);
      const double e = (mask_centroid - truth_sum / static_cast<double>(truth_pixels)).norm();
      worst_centroid[c] = std::max(worst_centroid[c], e);
      EXPECT_LE(e, kMaxCentroidErrorPx) << "mask centroid against the sampled silhouette's (px)";
      worst_polygon[c] =
          std::max(worst_polygon[c], (mask_centroid - polygon_centroid(hull)).norm());
    }
  }
  for (std::size_t c = 0; c < spec.cameras.size(); ++c) {
    std::cout << spec.cameras[c].name << ": face depth against the plane over " << count[c]
              << " pixels: worst " << worst_depth[c] << " mm, mean "
              << sum_depth[c] / static_cast<double>(count[c]) << " mm; mask centroid worst "
              << worst_centroid[c] << " px from the sampled silhouette's, " << worst_polygon[c]
              << " px from the polygon's\n";
    EXPECT_LE(worst_depth[c], kMaxDepthErrorMm) << spec.cameras[c].name;
  }
}

}  // namespace
}  // namespace sm7::sim
