#pragma once
// The estimation method the vision control loop drives (docs/methods.md): given every sample so far
// (per camera: F, pixel, the look it came from) and the target's pixels, a method decides the
// samples' weights (the diagonal of W in (4)-(5)), fits the cameras, estimates the target joints
// (6)-(7), and says whether it wants another look (a refinement move) before the final placement;
// a calibrated method also names its calibration moves, made before the target look. The loop
// (controller/vision_control_loop.hpp) drives every method the same way; methods are chosen by name
// through controller/method_registry.hpp. No MuJoCo, no OpenGL.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "controller/interfaces.hpp"
#include "controller/joint_estimator.hpp"
#include "controller/sm7_kinematics.hpp"
#include "vision/parameter_estimator.hpp"

namespace sm7::controller {

// One observation of the tool marker by one camera, as the loop collected it.
struct MethodSample {
  Look look;                                       // the look it was taken at (controller/look.hpp)
  Eigen::Vector3d F_mm = Eigen::Vector3d::Zero();  // (1) of the encoders
  Eigen::Vector2d pixel_px = Eigen::Vector2d::Zero();
  // A look while moving (a scenario's motion: continuous), on the path's clock, s: the host's
  // timestamp of the frame, and the moment of the encoders F_mm is (1) of (those read with the
  // frame, or the reported stream interpolated to the sample's mid-exposure: motion.compensate).
  // nullopt for a look of a settled robot: the frame and the encoders of one still instant.
  std::optional<double> frame_time_s;
  std::optional<double> encoders_time_s;
};

// What the user states of a camera's timing (a scenario's cameras[i].known.timing): when the rows of
// its frame were exposed, from the frame's timestamp (sim/sensor_timing.hpp's model: row r from
// stamp − latency + r · line_time, for exposure).
struct StatedTiming {
  double exposure_ms = 0.0;
  double line_time_us = 0.0;  // 0: a global shutter
  double latency_ms = 0.0;    // trigger -> the host's timestamp
};

// What the user states of a camera without calibrating it (a scenario's cameras[i].known,
// docs/scenarios.md): each value only when stated, none derived from the simulated camera. A
// method that needs one nobody stated is refused (controller/method_registry.hpp, `missing`).
struct CameraKnowledge {
  std::string name;                             // the camera's, for messages
  std::optional<double> focal_px;               // the lens's focal length in pixels (a datasheet's)
  std::optional<Eigen::Vector2d> principal_px;  // where the optical axis meets the image
  std::optional<double> distance_mm;            // from the camera to the target, as measured
  std::optional<StatedTiming> timing;           // its exposure, line time and latency
};

// The loop's fixed settings a method works with.
struct EstimationContext {
  SM7Geometry geometry;
  JointLimits limits = sm7_joint_limits();
  vision::FitOptions fit;
  JointEstimatorOptions estimator;
  int min_cameras = 2;  // cameras with a valid model and a target observation needed for (6), (7)
};

struct MethodInput {
  const std::vector<std::vector<MethodSample>>& samples;  // per camera, in the order taken
  const std::vector<Observation>& target_px;              // per camera; nullopt: not seen
  JointSet initial;  // where (6)-(7) start: the last encoders with the commanded θ4
};

struct MethodEstimate {
  // Per camera: its fitted model (3) and (8); status kTooFewSamples until it has 3 samples.
  std::vector<vision::FitResult> fits;
  int usable_cameras = 0;  // cameras with a converged model and a target observation
  // (6)-(7); nullopt when usable_cameras < min_cameras.
  std::optional<JointEstimate> target;
};

class EstimationMethod {
 public:
  virtual ~EstimationMethod() = default;
  // Before anything else of the trial (before the target look): the joint sets of the method's
  // calibration looks, in order, or none. `plan` is the trajectory the user commands (legitimately
  // known: it is the user's plan), for the workspace they are to span. Asked once per trial; no
  // obstacle of the task hides these looks, and they see the cameras as they stand before the task.
  virtual std::vector<JointSet> calibration_moves(const std::vector<JointSet>& plan,
                                                  const EstimationContext& context) {
    (void)plan, (void)context;
    return {};
  }
  // The estimate from the samples so far (the calibration looks' first, when there are any); called
  // after every trajectory step and every refinement look.
  virtual MethodEstimate estimate(const MethodInput& input, const EstimationContext& context) = 0;
  // After the trajectory (round 0, 1, ...): the joint set of another look, or nullopt to place.
  // `estimate` is the latest; `last_command` the last commanded joint set (its θ4 is held).
  virtual std::optional<JointSet> refinement_move(const MethodEstimate& estimate,
                                                  const JointSet& last_command, int round,
                                                  const EstimationContext& context) {
    (void)estimate, (void)last_command, (void)round, (void)context;
    return std::nullopt;
  }
};

}  // namespace sm7::controller
