#include "sim/obstacle_placement.hpp"

#include <Eigen/Geometry>

#include "sim/camera_geometry.hpp"

namespace sm7::sim {

void place_across_line_of_sight(World& world, const std::string& body, int camera,
                                const Eigen::Vector3d& p_W_mm, double distance_mm) {
  const Eigen::Vector3d towards = (camera_geometry(world, camera).p_WC_mm - p_W_mm).normalized();
  Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(towards);
  if (side.norm() < 1e-9) side = Eigen::Vector3d::UnitX();
  Eigen::Matrix3d R_WB;
  R_WB.col(2) = towards;
  R_WB.col(0) = side.normalized();
  R_WB.col(1) = R_WB.col(2).cross(R_WB.col(0));
  world.place_mocap(body, p_W_mm + distance_mm * towards, R_WB);
}

}  // namespace sm7::sim
