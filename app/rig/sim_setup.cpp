#include "app/rig/sim_setup.hpp"

namespace sm7::app {

std::string obstacle_body_name(int rule, const std::string& camera) {
  return "obstacle_" + std::to_string(rule) + "_" + camera;
}

sim::SceneSpec scene_spec_for(const Scenario& s) {
  sim::SceneSpec spec;
  spec.cameras = s.cameras;
  for (int r = 0; r < static_cast<int>(s.obstacles.size()); ++r) {
    const ObstacleRule& rule = s.obstacles[r];
    for (const auto& camera : s.cameras) {
      if (!rule.hides_from(camera.name)) continue;
      sim::ObstacleSpec o;
      o.name = obstacle_body_name(r, camera.name);
      // A dark screen across the camera's line of sight (placed by sim/obstacle_placement).
      o.half_size_mm = rule.size_mm.isZero() ? Eigen::Vector3d(70.0, 70.0, 4.0)
                                             : Eigen::Vector3d(rule.size_mm / 2.0);
      spec.obstacles.push_back(o);
    }
  }
  return spec;
}

}  // namespace sm7::app
