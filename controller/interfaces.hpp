#pragma once
// The two small interfaces through which the vision control loop sees the world. sim/ (through app/)
// implements them with MuJoCo, rendering and the tag detector; tests implement them with exact
// synthetic cameras. Nothing here knows about MuJoCo or OpenGL.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "controller/look.hpp"
#include "controller/sm7_kinematics.hpp"

namespace sm7::controller {

class Robot {
 public:
  virtual ~Robot() = default;
  // Command a joint set and let the robot move there and settle. Returns the encoder readings after
  // settling (which differ from the command by the servo's residual error and the encoder resolution).
  virtual JointSet move_to(const JointSet& command) = 0;
};

// What one camera saw of a marker in one exposure; nullopt when nothing was detected.
using Observation = std::optional<Eigen::Vector2d>;

class CameraRig {
 public:
  virtual ~CameraRig() = default;
  virtual int camera_count() const = 0;
  virtual std::string camera_name(int camera) const = 0;
  // Every camera takes its frame of `look` (controller/look.hpp) now, the robot settled: one
  // observation per camera, pixels. The target look sees the target marker, every other look the
  // tool marker. The cameras stand as they are at the look's moment of the timeline.
  virtual std::vector<Observation> look(const Look& look) = 0;
};

}  // namespace sm7::controller
