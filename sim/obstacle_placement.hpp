#pragma once
// Puts an obstacle body across a camera's line of sight to a point: the way the testbed makes an
// occluded step. The obstacle is a real opaque body in the scene; whether the camera still sees the
// tag is decided by rendering and detection, never by a flag.
#include <Eigen/Core>
#include <string>

#include "sim/world.hpp"

namespace sm7::sim {

// Places mocap body `body` distance_mm from p_W_mm towards camera `camera`, its local z axis along
// that line of sight (so a thin box, thin along z, stands square to it).
void place_across_line_of_sight(World& world, const std::string& body, int camera,
                                const Eigen::Vector3d& p_W_mm, double distance_mm);

}  // namespace sm7::sim
