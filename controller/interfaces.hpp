#pragma once
// The two small interfaces through which the vision control loop sees the world. sim/ (through app/)
// implements them with MuJoCo, rendering and the tag detector; tests implement them with exact
// synthetic cameras. Nothing here knows about MuJoCo or OpenGL.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "controller/sm7_kinematics.hpp"

namespace sm7::controller {

class Robot {
 public:
  virtual ~Robot() = default;
  // Command a joint set and let the robot move there and settle. Returns the encoder readings after
  // settling (which differ from the command by the servo's residual error and the encoder resolution).
  virtual JointSet move_to(const JointSet& command) = 0;
};

// The step number of a method's first calibration look (controller/estimation_method.hpp).
inline constexpr int kCalibrationLookStep = 1 << 20;

// What one camera saw of a marker in one exposure; nullopt when nothing was detected.
using Observation = std::optional<Eigen::Vector2d>;

class CameraRig {
 public:
  virtual ~CameraRig() = default;
  virtual int camera_count() const = 0;
  virtual std::string camera_name(int camera) const = 0;
  // Look at the tool marker now (the robot has settled): one observation per camera, pixels.
  // step < the trajectory's size: a trajectory step; from the trajectory's size on: the method's
  // refinement looks in order; from kCalibrationLookStep on: its calibration looks.
  virtual std::vector<Observation> observe_tool(int step) = 0;
  // Look at the target marker before any motion: one observation per camera, pixels.
  virtual std::vector<Observation> observe_target() = 0;
};

}  // namespace sm7::controller
