#include "support_markers.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace sm7::sim::testing {

Eigen::Vector2d bright_centroid(const sm7::GrayImage& img, const Eigen::Vector2d& around,
                                int half) {
  const int x0 = std::max(0, static_cast<int>(around.x()) - half);
  const int y0 = std::max(0, static_cast<int>(around.y()) - half);
  const int x1 = std::min(img.width - 1, static_cast<int>(around.x()) + half);
  const int y1 = std::min(img.height - 1, static_cast<int>(around.y()) + half);
  int lo = 255, hi = 0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      lo = std::min<int>(lo, img.at(x, y)), hi = std::max<int>(hi, img.at(x, y));
  const int threshold = (lo + hi) / 2;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (img.at(x, y) > threshold) sum += Eigen::Vector2d(x, y), ++n;
  EXPECT_GT(n, 50) << "marker near " << around.transpose() << " not found";
  return n > 0 ? Eigen::Vector2d(sum / n) : Eigen::Vector2d(-1, -1);
}

}  // namespace sm7::sim::testing
