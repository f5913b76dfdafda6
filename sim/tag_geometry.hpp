#pragma once
// Ground-truth geometry of a tag plate (the tool tag or the target marker) in the world.
//
// A plate is a box geom whose local +z is the face normal, local +x the tag's right and local +y its
// top (see models/sm7.xml). The textured face is the box's +z face; its centre is the tag's centre
// (for the tool tag, exactly the point P). Corners are the black square's, in libapriltag's order
// for an upright tag: bottom-left, bottom-right, top-right, top-left as seen from the front.
#include <Eigen/Core>
#include <array>
#include <string>

#include "sim/world.hpp"

namespace sm7::sim {

struct TagPose {
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 4> corners_mm{};
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  // unit, out of the face
  int body = -1;                                      // the plate's body (excluded from ray casts)
};

inline constexpr const char* kToolTagGeom = "tool_tag";
inline constexpr const char* kTargetTagGeom = "target_tag";

TagPose tag_pose(const World& world, const std::string& geom_name);

}  // namespace sm7::sim
