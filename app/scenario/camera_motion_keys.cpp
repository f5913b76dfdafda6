#include "app/scenario/camera_motion_keys.hpp"

#include <cmath>
#include <sstream>

#include "sim/camera_geometry.hpp"

namespace sm7::app {

sim::CameraMotion read_camera_motion(const YamlValue& camera) {
  sim::CameraMotion m;
  if (const auto b = camera.find("bump")) {
    sim::CameraBump bump;
    bump.at_step = static_cast<int>(b->at("at_step").integer_in(0, 1000000));
    if (const auto t = b->find("translate_mm")) bump.offset.translate_mm = t->vector3();
    if (const auto r = b->find("rotate_deg")) {
      bump.offset.rotate_deg = r->vector3();
      if ((bump.offset.rotate_deg.array().abs() > kMaxBumpRotateDeg).any()) {
        std::ostringstream s;
        s << "three angles [rx, ry, rz] in [-" << kMaxBumpRotateDeg << ", " << kMaxBumpRotateDeg
          << "] degrees (X-Y-Z Euler angles in the camera's frame)";
        r->fail(s.str());
      }
    }
    b->expect_no_other_keys();
    m.bump = bump;
  }
  if (const auto j = camera.find("jitter")) {
    if (!j->is_map()) j->fail("a map {translate_mm: s, rotate_deg: r} of standard deviations");
    if (const auto t = j->find("translate_mm"))
      m.jitter.translate_mm = t->number_in(0.0, kMaxJitterTranslateMm, false, false, "mm");
    if (const auto r = j->find("rotate_deg"))
      m.jitter.rotate_deg = r->number_in(0.0, kMaxJitterRotateDeg, false, false, "degrees");
    if (!j->has("translate_mm") && !j->has("rotate_deg")) {
      j->fail("at least one of translate_mm and rotate_deg (standard deviations)");
    }
    j->expect_no_other_keys();
  }
  return m;
}

void check_camera_motion(const sim::CameraSpec& spec, const sim::CameraMotion& motion,
                         const Eigen::Vector3d& target_mm,
                         const std::vector<controller::JointSet>& trajectory,
                         const YamlValue& camera) {
  if (!motion.bump) return;
  const YamlValue bump = camera.at("bump");
  const int n = static_cast<int>(trajectory.size());
  if (motion.bump->at_step >= n) {
    bump.at("at_step").fail("a step of the trajectory, 0.." + std::to_string(n - 1));
  }
  // Through the camera's own projection (its intrinsics and lens), as the ground truth projects.
  const sim::CameraGeometry moved =
      sim::camera_geometry(spec, sim::offset_pose(sim::stated_pose(spec), motion.bump->offset));
  std::ostringstream s;
  if (!moved.sees(target_mm)) {
    s << "a bump that leaves the target at (" << target_mm.transpose()
      << ") mm in the camera's image (moved, the camera has it outside its image or behind it)";
    bump.fail(s.str());
  }
  for (int k = motion.bump->at_step; k < n; ++k) {
    const Eigen::Vector3d p_mm = controller::forward_kinematics(trajectory[k]);
    if (!moved.sees(p_mm)) {
      s << "a bump that leaves the tool in the camera's image at every step from at_step on "
           "(moved, the camera has the tool point of step "
        << k << " at (" << p_mm.transpose() << ") mm outside its image or behind it)";
      bump.fail(s.str());
    }
  }
}

}  // namespace sm7::app
