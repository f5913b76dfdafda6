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

// Where a marker is in `with` against `without`, the same view rendered without it: the centroid of
// the marker's coverage of each pixel over the (2 half + 1)² window around `around`. A marker is
// full white (an emissive white sphere saturates), and a lens camera's bilinear remap is linear in
// the ideal image's grey levels, so a pixel of background level b is covered by the fraction
// (with − b) / (255 − b) — whatever the background behind the marker (the floor's far edge crosses
// some). No threshold, so no dependence on a marker's sub-pixel phase. A test failure when the
// window's brightest pixel is not full white.
Eigen::Vector2d coverage_centroid(const sm7::GrayImage& with, const sm7::GrayImage& without,
                                  const Eigen::Vector2d& around, int half);

// The area centroid (pixels) of a sphere's image: its silhouette is the circle where the cone of
// rays from the camera's centre touches the sphere, projected (through the distortion) by g; the
// centroid is the shoelace formula's over 720 points of it. Off the optical axis it lies outward of
// the centre's projection (a sphere's image is an ellipse, stretched away from the axis).
Eigen::Vector2d sphere_image_centroid(const CameraGeometry& g, const Eigen::Vector3d& centre_W_mm,
                                      double radius_mm);

}  // namespace sm7::sim::testing
