#pragma once
// Shared by the sim render tests: finding a bright marker's centre in a rendered image.
#include <Eigen/Core>

#include "core/gray_image.hpp"

namespace sm7::sim::testing {

// Centroid of the pixels brighter than the midpoint between the darkest and brightest of the
// (2 half + 1)² window around `around`; a test failure when fewer than 50 pixels are that bright.
Eigen::Vector2d bright_centroid(const sm7::GrayImage& img, const Eigen::Vector2d& around, int half);

}  // namespace sm7::sim::testing
