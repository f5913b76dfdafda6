#include "support_markers.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>

namespace sm7::sim::testing {
namespace {

// The (2 half + 1)² window around a point, clipped to the image, and its darkest and brightest
// grey levels.
struct Window {
  int x0, y0, x1, y1;
  int lo = 255, hi = 0;
  int midpoint() const { return (lo + hi) / 2; }
};

Window window_around(const sm7::GrayImage& img, const Eigen::Vector2d& around, int half) {
  Window w{std::max(0, static_cast<int>(around.x()) - half),
           std::max(0, static_cast<int>(around.y()) - half),
           std::min(img.width - 1, static_cast<int>(around.x()) + half),
           std::min(img.height - 1, static_cast<int>(around.y()) + half)};
  for (int y = w.y0; y <= w.y1; ++y)
    for (int x = w.x0; x <= w.x1; ++x)
      w.lo = std::min<int>(w.lo, img.at(x, y)), w.hi = std::max<int>(w.hi, img.at(x, y));
  return w;
}

std::string marker_name(std::size_t i) {
  return "marker" + std::to_string(i);
}

}  // namespace

Eigen::Vector3d back_project(const CameraGeometry& g, double u, double v, double z_mm) {
  const Eigen::Vector3d ray_C((u - g.cx_px) / g.fx_px, (v - g.cy_px) / g.fy_px, 1.0);
  return g.p_WC_mm + g.R_CW.transpose() * (z_mm * ray_C);
}

void add_markers(SceneSpec& spec, std::size_t n, double radius_mm) {
  for (std::size_t i = 0; i < n; ++i) {
    ObstacleSpec m;
    m.name = marker_name(i);
    m.shape = ObstacleShape::kSphere;
    m.half_size_mm = Eigen::Vector3d::Constant(radius_mm);
    m.grey = 1.0;
    m.emissive = true;
    spec.obstacles.push_back(m);
  }
}

void place_markers(World& world, const std::vector<Eigen::Vector3d>& points) {
  for (std::size_t i = 0; i < points.size(); ++i) world.place_mocap(marker_name(i), points[i]);
  world.forward();
}

Eigen::Vector2d bright_centroid(const sm7::GrayImage& img, const Eigen::Vector2d& around,
                                int half) {
  const Window w = window_around(img, around, half);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (int y = w.y0; y <= w.y1; ++y)
    for (int x = w.x0; x <= w.x1; ++x)
      if (img.at(x, y) > w.midpoint()) sum += Eigen::Vector2d(x, y), ++n;
  EXPECT_GT(n, 50) << "marker near " << around.transpose() << " not found";
  return n > 0 ? Eigen::Vector2d(sum / n) : Eigen::Vector2d(-1, -1);
}

Eigen::Vector2d coverage_centroid(const sm7::GrayImage& with, const sm7::GrayImage& without,
                                  const Eigen::Vector2d& around, int half) {
  const Window w = window_around(with, around, half);
  EXPECT_EQ(w.hi, 255) << "no full-white marker near " << around.transpose();
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double total = 0.0;
  for (int y = w.y0; y <= w.y1; ++y)
    for (int x = w.x0; x <= w.x1; ++x) {
      const int b = without.at(x, y);
      if (b == 255) continue;  // full white behind: no contrast, no coverage to measure
      const double coverage = static_cast<double>(with.at(x, y) - b) / (255 - b);
      sum += coverage * Eigen::Vector2d(x, y), total += coverage;
    }
  return total > 0.0 ? Eigen::Vector2d(sum / total) : Eigen::Vector2d(-1, -1);
}

Eigen::Vector2d sphere_image_centroid(const CameraGeometry& g, const Eigen::Vector3d& centre_W_mm,
                                      double radius_mm) {
  const Eigen::Vector3d c = g.to_camera(centre_W_mm);
  const double d2 = c.squaredNorm(), shrink = 1.0 - radius_mm * radius_mm / d2;
  EXPECT_GT(shrink, 0.0) << "the camera is inside the sphere";
  // The circle of tangency: centre c (1 − R²/d²), radius R √(1 − R²/d²), in the plane normal to c.
  const Eigen::Vector3d centre = shrink * c, axis = c.normalized();
  const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  const double rho = radius_mm * std::sqrt(shrink);
  constexpr int kPoints = 720;
  std::vector<Eigen::Vector2d> outline;
  for (int k = 0; k < kPoints; ++k) {
    const double t = 2.0 * M_PI * k / kPoints;
    const Eigen::Vector3d p_C = centre + rho * (std::cos(t) * e1 + std::sin(t) * e2);
    outline.push_back(*g.project(g.p_WC_mm + g.R_CW.transpose() * p_C));
  }
  double area2 = 0.0;  // twice the signed area
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  for (int k = 0; k < kPoints; ++k) {
    const Eigen::Vector2d& a = outline[k];
    const Eigen::Vector2d& b = outline[(k + 1) % kPoints];
    const double cross = a.x() * b.y() - b.x() * a.y();
    area2 += cross, moment += cross * (a + b);
  }
  return moment / (3.0 * area2);
}

}  // namespace sm7::sim::testing
