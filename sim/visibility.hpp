#pragma once
// Ray-cast visibility (mj_ray): ground truth for labels and tests, never an input to the controller.
#include <Eigen/Core>

#include "sim/world.hpp"

namespace sm7::sim {

// True when the segment from camera's centre to p_W (mm) meets no visible geom before it reaches
// p_W. Geoms of exclude_body (the body the point lies on, such as the tag) are ignored, so a point on
// a surface is not hidden by that surface. Only geom groups the renderer draws (0-2) count.
bool point_visible(const World& world, int camera, const Eigen::Vector3d& p_W_mm, int exclude_body);

}  // namespace sm7::sim
