#pragma once
// Ground truth about a camera, read back from MuJoCo's compiled model and data (not from the
// scenario): the pinhole intrinsics the renderer uses and the camera's pose. For tests, labels and
// reports; never an input to the controller but for a scenario's `target.pixels: projection`, whose
// ideal target pixels every report marks (app/scenario/scenario.hpp, TargetPixels). A camera with calibrated intrinsics or lens distortion
// takes them from the scene's spec, as the renderer does (sim/render_plan.hpp), and projects through
// the distortion with cv::projectPoints (sim/lens_distortion.hpp).
//
// Camera frame C is OpenCV's: x right, y down, z forward (MuJoCo's camera looks along its own −z with
// +y up, so C = MuJoCo's camera frame turned by 180° about x). Pixels follow core/gray_image.hpp: the
// centre of pixel (0, 0) is at (0, 0), so the principal point of a W x H image is ((W−1)/2, (H−1)/2).
#include <Eigen/Core>
#include <optional>
#include <string>

#include "sim/camera_motion.hpp"
#include "sim/lens_spec.hpp"
#include "sim/scene_spec.hpp"
#include "sim/world.hpp"

namespace sm7::sim {

struct CameraGeometry {
  std::string name;
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
  Distortion distortion;  // the lens's (OpenCV's k1, k2, p1, p2, k3); zero: a pinhole
  Eigen::Matrix3d R_CW = Eigen::Matrix3d::Identity();  // takes world vectors into camera frame C
  Eigen::Vector3d p_WC_mm = Eigen::Vector3d::Zero();   // the camera's centre in world, mm

  Eigen::Matrix3d K() const;
  // p_CP = R_CW (p_WP − p_WC), mm.
  Eigen::Vector3d to_camera(const Eigen::Vector3d& p_WP_mm) const {
    return R_CW * (p_WP_mm - p_WC_mm);
  }
  // Projection (through the distortion when there is one); nullopt when the point is not in front
  // of the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_WP_mm) const;
  bool in_image(const Eigen::Vector2d& px) const;
  // Whether the point is in front of the camera and projects inside its image.
  bool sees(const Eigen::Vector3d& p_WP_mm) const;
};

// The camera's geometry in the world's current state (after mj_forward).
CameraGeometry camera_geometry(const World& world, int camera);

// The geometry a scene's camera spec gives at `pose`, before any world exists (the scenario's checks
// of a moved camera): the intrinsics the renderer takes from the spec (sim/render_plan.hpp,
// intrinsics_of: calibrated K, or fovy_deg's), its lens distortion, the pose.
CameraGeometry camera_geometry(const CameraSpec& spec, const CameraPose& pose);

// The pose a camera spec states: at position_mm, turned by camera_rotation_CW (sim/scene_spec.hpp).
CameraPose stated_pose(const CameraSpec& spec);

}  // namespace sm7::sim
