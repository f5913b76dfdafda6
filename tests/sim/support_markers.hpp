#pragma once
// Shared by the sim render tests: small self-lit white spheres ("markers") placed at known world
// points, and finding a marker's centre in a rendered image.
#include <Eigen/Core>

#include <cstddef>
#include <vector>

#include "core/gray_image.hpp"
#include "sim/camera_geometry.hpp"
#include "sim/scene_spec.hpp"
#include "sim/world.hpp"

namespace sm7::sim::testing {

// World point seen at pixel (u, v) at depth z_mm along the optical axis (the pinhole of g).
Eigen::Vector3d back_project(const CameraGeometry& g, double u, double v, double z_mm);

// Adds n markers to spec's obstacles: emissive white spheres of radius_mm named marker0 … marker{n-1}.
void add_markers(SceneSpec& spec, std::size_t n, double radius_mm);
// Puts marker i at points[i] (mm) and updates positions.
void place_markers(World& world, const std::vector<Eigen::Vector3d>& points);

// Centroid of the pixels brighter than the midpoint between the darkest and brightest of the
// (2 half + 1)² window around `around`; a test failure when fewer than 50 pixels are that bright.
Eigen::Vector2d bright_centroid(const sm7::GrayImage& img, const Eigen::Vector2d& around, int half);

// Intensity-weighted centroid of the same window: each pixel weighs its grey level above that
// midpoint (the background's shading weighs nothing); a test failure when the window's contrast is
// 100 grey levels or less. An interpolated (remapped) image softens a marker's edge, and a
// thresholded centroid then jitters by ~0.2 px from pixel to pixel; the weighted centroid of the
// softened, symmetric spot stays on its centre.
Eigen::Vector2d weighted_centroid(const sm7::GrayImage& img, const Eigen::Vector2d& around,
                                  int half);

}  // namespace sm7::sim::testing
