#include "sim/camera_motion.hpp"

#include <Eigen/Geometry>

#include "core/random.hpp"
#include "core/units.hpp"

namespace sm7::sim {

Eigen::Matrix3d euler_xyz_deg(const Eigen::Vector3d& r_deg) {
  const Eigen::Vector3d r = r_deg / kDegPerRad;
  return (Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

CameraPose offset_pose(const CameraPose& pose, const PoseOffset& offset) {
  const Eigen::Matrix3d R_WC = pose.R_CW.transpose();
  CameraPose out;
  out.p_WC_mm = pose.p_WC_mm + R_WC * offset.translate_mm;
  out.R_CW = (R_WC * euler_xyz_deg(offset.rotate_deg)).transpose();
  return out;
}

PoseOffset draw_jitter(const CameraJitter& jitter, std::uint64_t seed) {
  CounterRng rng(seed);
  PoseOffset o;
  for (int i = 0; i < 3; ++i) o.translate_mm[i] = jitter.translate_mm * rng.normal();
  for (int i = 0; i < 3; ++i) o.rotate_deg[i] = jitter.rotate_deg * rng.normal();
  return o;
}

CameraPose camera_pose_at(const CameraPose& nominal, const CameraMotion& motion, bool bumped,
                          std::uint64_t jitter_seed) {
  CameraPose pose = nominal;
  if (motion.bump && bumped) pose = offset_pose(pose, motion.bump->offset);
  if (motion.jitter.any()) pose = offset_pose(pose, draw_jitter(motion.jitter, jitter_seed));
  return pose;
}

}  // namespace sm7::sim
