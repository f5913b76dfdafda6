#pragma once
// The two small interfaces through which the vision control loop sees the world. sim/ (through app/)
// implements them with MuJoCo, rendering and the tag detector; tests implement them with exact
// synthetic cameras. Nothing here knows about MuJoCo or OpenGL.
#include <Eigen/Core>
#include <optional>
#include <stdexcept>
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

  // A loop that looks while moving: move to path[0] and settle there, then follow the path without
  // stopping, the setpoint passing step k at k · step_time_s of the path's clock (0: the moment the
  // robot leaves path[0]). Returns once the motion is over (a simulated robot) or under way.
  virtual void follow(const std::vector<JointSet>& path, double step_time_s) {
    (void)path, (void)step_time_s;
    throw std::logic_error("this robot cannot follow a path without stopping");
  }
  // The encoder readings the robot's controller reported during the path, each with its time,
  // interpolated linearly to t_s of the path's clock (the readings themselves, quantised; the first
  // before the path and the last after it); nullopt when the robot followed no path.
  virtual std::optional<JointSet> reported_encoders_at(double t_s) const {
    (void)t_s;
    return std::nullopt;
  }
};

// What one camera saw of a marker in one exposure; nullopt when nothing was detected.
using Observation = std::optional<Eigen::Vector2d>;

// When the host received a camera's frame of a robot in motion, on the path's clock
// (Robot::follow), and the encoder readings it paired with the frame.
struct FrameTime {
  double stamp_s = 0.0;     // the host's timestamp of the frame
  double encoders_s = 0.0;  // when the paired encoders were sampled
  JointSet encoders;        // what they read
};

class CameraRig {
 public:
  virtual ~CameraRig() = default;
  virtual int camera_count() const = 0;
  virtual std::string camera_name(int camera) const = 0;
  // Every camera takes its frame of `look` (controller/look.hpp) now, the robot settled (or, in a
  // loop that looks while moving, following its path: frame_times says when): one
  // observation per camera, pixels. The target look sees the target marker, every other look the
  // tool marker. The cameras stand as they are at the look's moment of the timeline.
  virtual std::vector<Observation> look(const Look& look) = 0;
  // The host's times of every camera's frame of the last look when the robot moved during it (a
  // loop that looks while moving), one per camera; empty for a look of a settled robot, whose
  // frames pair with the encoders read after its move.
  virtual std::vector<FrameTime> frame_times() const { return {}; }
};

}  // namespace sm7::controller
