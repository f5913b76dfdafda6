#include "support_markers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

Eigen::Vector2d weighted_centroid(const sm7::GrayImage& img, const Eigen::Vector2d& around,
                                  int half) {
  const Window w = window_around(img, around, half);
  EXPECT_GT(w.hi - w.lo, 100) << "no marker near " << around.transpose();
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double total = 0.0;
  for (int y = w.y0; y <= w.y1; ++y)
    for (int x = w.x0; x <= w.x1; ++x) {
      const double weight = std::max(0, img.at(x, y) - w.midpoint());
      sum += weight * Eigen::Vector2d(x, y), total += weight;
    }
  return total > 0.0 ? Eigen::Vector2d(sum / total) : Eigen::Vector2d(-1, -1);
}

}  // namespace sm7::sim::testing
