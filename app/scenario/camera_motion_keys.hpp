#pragma once
// The scenario keys of a camera that moves (docs/scenarios.md, "Cameras that move"):
//   cameras[i].bump: {at_step: K, translate_mm: [x, y, z], rotate_deg: [rx, ry, rz]}
//   cameras[i].jitter: {translate_mm: s, rotate_deg: r}
// read strictly, and checked once the trajectory is known: the bump's step lies on the trajectory and
// the moved camera still sees the target and the tool at every step from the bump on.
#include <Eigen/Core>
#include <vector>

#include "app/scenario/yaml_reader.hpp"
#include "controller/sm7_kinematics.hpp"
#include "sim/camera_motion.hpp"
#include "sim/scene_spec.hpp"

namespace sm7::app {

// The largest jitter a scenario may ask for: a mount's vibration, not a move.
inline constexpr double kMaxJitterTranslateMm = 50.0;
inline constexpr double kMaxJitterRotateDeg = 5.0;
// A bump turns the camera by at most this much about each axis (the Euler angles stay unique).
inline constexpr double kMaxBumpRotateDeg = 90.0;

// The bump and jitter keys of the camera map `camera` (absent: a camera that stays put). Leaves the
// map open for its other keys.
sim::CameraMotion read_camera_motion(const YamlValue& camera);

// Fails naming `camera`'s bump key when its step is past the trajectory's last, or when the moved
// camera loses the target or the tool point of a trajectory step from the bump on.
void check_camera_motion(const sim::CameraSpec& spec, const sim::CameraMotion& motion,
                         const Eigen::Vector3d& target_mm,
                         const std::vector<controller::JointSet>& trajectory,
                         const YamlValue& camera);

}  // namespace sm7::app
