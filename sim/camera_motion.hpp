#pragma once
// Cameras that move during a run: a bump (a knocked tripod: from one trajectory step on the camera
// stands elsewhere) and a jitter (mount vibration: a small random pose error in every frame). The
// pose arithmetic lives here once; app/rig/camera_poses.cpp decides which frame gets which pose and
// World::set_camera_pose puts it into MuJoCo.
//
// A pose offset (translate_mm t, rotate_deg r) is given in the camera's own frame C (OpenCV's: x
// right, y down, z forward; sim/camera_geometry.hpp), about the camera's optical centre:
//   R_WC' = R_WC · Rx(rx) · Ry(ry) · Rz(rz)   (intrinsic X-Y-Z Euler angles, degrees)
//   p_WC' = p_WC + R_WC · t
// i.e. the centre moves by t along the camera's axes before the move, and the camera turns about its
// moved centre, first about its x axis, then about the turned y, then about the twice-turned z.
// A jitter is the same offset applied after the bump, every component drawn per frame.
#include <Eigen/Core>
#include <cstdint>
#include <optional>

namespace sm7::sim {

// A camera's pose in the world: R_CW takes world vectors into C; p_WC_mm is its centre.
struct CameraPose {
  Eigen::Matrix3d R_CW = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WC_mm = Eigen::Vector3d::Zero();
};

// An offset in the camera's frame C, as above.
struct PoseOffset {
  Eigen::Vector3d translate_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotate_deg = Eigen::Vector3d::Zero();  // rx, ry, rz: intrinsic X-Y-Z Euler
};

struct CameraBump {
  int at_step = 0;  // the first trajectory step with the camera moved (controller::Look::from_step)
  PoseOffset offset;
};

// Every component of the offset is normal with mean 0 and these standard deviations, drawn per
// camera per frame.
struct CameraJitter {
  double translate_mm = 0.0;
  double rotate_deg = 0.0;
  bool any() const { return translate_mm > 0.0 || rotate_deg > 0.0; }
};

struct CameraMotion {
  std::optional<CameraBump> bump;
  CameraJitter jitter;
  bool moves() const { return bump.has_value() || jitter.any(); }
};

// Rx(rx) · Ry(ry) · Rz(rz), degrees.
Eigen::Matrix3d euler_xyz_deg(const Eigen::Vector3d& r_deg);

// The pose `offset` moves `pose` to (the formulas above).
CameraPose offset_pose(const CameraPose& pose, const PoseOffset& offset);

// One frame's jitter: six standard normals from `seed` (core/random.hpp) in the order tx, ty, tz,
// rx, ry, rz, times the standard deviations.
PoseOffset draw_jitter(const CameraJitter& jitter, std::uint64_t seed);

// The camera's pose in one frame: the nominal pose, moved by the bump when `bumped` (whether a
// frame comes after the knock is the trial's timeline's to say: app/rig/camera_poses.hpp), then
// jittered with `jitter_seed` when the motion has a jitter.
CameraPose camera_pose_at(const CameraPose& nominal, const CameraMotion& motion, bool bumped,
                          std::uint64_t jitter_seed);

}  // namespace sm7::sim
