#pragma once
// A scenario: one experiment's cell, robot motion, target, obstacles and sensor, loaded strictly from
// a YAML file (schema: docs/scenarios.md). Lengths are mm and angles degrees in the file, with the
// unit in the key; in memory joint sets use the controller's units (rad, mm).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/scenario/motion_keys.hpp"
#include "controller/joint_estimator.hpp"
#include "controller/method_registry.hpp"
#include "controller/sm7_kinematics.hpp"
#include "sim/camera_motion.hpp"
#include "sim/scene_spec.hpp"
#include "sim/sensor_timing.hpp"
#include "vision/parameter_estimator.hpp"
#include "vision/sensor_model.hpp"

namespace sm7::app {

// Where the controller's target pixels come from (target.pixels): kObserved, the target tag
// detected in the rendered images; kProjection, the simulator's projection of the target plus
// noise: ideal pixels, the one place ground truth is an input of the controller (every file that
// reports a run says so: app/report/report.hpp, target_pixels_json).
enum class TargetPixels { kObserved, kProjection };
// "observed" or "projection", as the file spells it.
const char* to_string(TargetPixels p);

// Which steps an obstacle hides, as the scenario wrote it. Region A: `type` consecutive steps centred
// on the middle of the trajectory; region B: `type` consecutive steps ending at the last step; or an
// explicit list of steps. Steps are numbered 0 .. steps − 1.
struct ObstacleRule {
  std::string key;                   // "obstacles[2]", for messages
  std::optional<char> region;        // 'A' or 'B'
  int type = 0;                      // region types: the number of steps hidden
  std::vector<int> steps;            // resolved steps (also for regions), ascending
  std::vector<std::string> cameras;  // the cameras it hides the tag from; empty = every camera
  Eigen::Vector3d size_mm{0, 0, 0};  // 0 = the default screen size
  bool hides_refinement = false;  // also hides the method's refinement looks (past the trajectory)

  // The rule: the obstacle hides the tag from `camera` (at its steps) when it names no cameras or
  // names this one.
  bool hides_from(const std::string& camera) const;
};

struct Scenario {
  std::string file;
  std::string name;
  std::uint64_t seed = 1;
  std::vector<sim::CameraSpec> cameras;
  // cameras[i].bump / .jitter (app/scenario/camera_motion_keys.hpp); one per camera as loaded, may
  // be empty (or shorter) in a scenario built in code: camera_motion() reads it.
  std::vector<sim::CameraMotion> camera_motions;
  // cameras[i].known (app/scenario/camera_knowledge.hpp): what the user states of each camera, apart
  // from the simulated camera in `cameras`; one per camera as loaded, may be empty (or shorter) in
  // a scenario built in code: camera_knowledge() reads it.
  std::vector<controller::CameraKnowledge> known;
  // cameras[i].timing (sim/sensor_timing.hpp): when each camera's pixels see the scene; one per
  // camera as loaded, may be empty (or shorter) in a scenario built in code: sensor_timing() reads it.
  std::vector<sim::SensorTiming> timing;
  Eigen::Vector3d target_mm = Eigen::Vector3d::Zero();
  TargetPixels target_pixels = TargetPixels::kObserved;
  double target_projection_noise_px = vision::kDetectorCentreNoisePx;  // σ per axis, kProjection
  std::vector<controller::JointSet> trajectory;  // validated: every step inside the joint limits
  std::vector<ObstacleRule> obstacles;
  // motion (app/scenario/motion_keys.hpp): whether the robot settles at every step (the default)
  // or the loop looks while it moves.
  MotionSpec motion;
  vision::SensorModelParams sensor;  // applied to every rendered image
  // controller.max_residual_px: the residual (6)-(7) may leave per camera (JointEstimatorOptions).
  double max_residual_px = controller::kDefaultMaxResidualPx;
  controller::MethodChoice method;  // the estimation method (default: paper)
  // plugins: the method plug-ins the file names, canonical paths, loaded before `method` is read.
  std::vector<std::string> plugins;
};

// Camera `camera`'s motion: none when the scenario has none for it.
inline sim::CameraMotion camera_motion(const Scenario& s, int camera) {
  return camera < static_cast<int>(s.camera_motions.size()) ? s.camera_motions[camera]
                                                            : sim::CameraMotion{};
}

// Camera `camera`'s sensor timing: an instantaneous global shutter when the scenario states none.
inline sim::SensorTiming sensor_timing(const Scenario& s, int camera) {
  return camera < static_cast<int>(s.timing.size()) ? s.timing[camera] : sim::SensorTiming{};
}

// What the user states of each of the scenario's cameras (cameras[i].known), named; a camera
// without a `known` block (or beyond `known` in a scenario built in code) states nothing. The only
// knowledge of the cameras a method gets: nothing is derived from the simulated camera.
std::vector<controller::CameraKnowledge> camera_knowledge(const Scenario& s);

// `--method NAME[:key=value,...]`: the choice, checked against the registry and the scenario's
// cameras, else UserError naming the option, the method or the parameter and what is known.
controller::MethodChoice parse_method_option(const std::string& option, const std::string& text,
                                             const Scenario& s);

// Seeds: every seed a user gives (a scenario's or a spec's `seed`, `--seed`) lies in [0, kMaxSeed].
inline constexpr std::uint64_t kMaxSeed = std::uint64_t{1} << 62;
// `--seed TEXT`: a whole number in [0, kMaxSeed] in decimal digits, else UserError naming the
// option.
std::uint64_t parse_seed(const std::string& option, const std::string& text);

// A `plugins:` key (a scenario's, a sweep spec's): a list of paths to method plug-ins, each relative
// to the file's folder; each is loaded (app/plugin/plugin_loader.hpp) at once, so their methods are
// known to the keys read after it. Returns their canonical paths; fails naming the file and the
// entry.
class YamlValue;
std::vector<std::string> load_plugins_key(const YamlValue& plugins);

// Loads and validates; any problem is a UserError naming the file, the key and what was expected.
Scenario load_scenario(const std::string& path);
class YamlValue;
// The same for a tree already read (YamlValue::from_tree: a sweep's edited point), as file `path`.
Scenario load_scenario(const YamlValue& root, const std::string& path);

// The pixel budget (sim::kMaxImagePixels) of a camera's image read at `key`; fails naming it.
void check_pixel_budget(int width_px, int height_px, const YamlValue& key);

// Steps hidden by obstacles from camera `camera` (ascending, unique).
std::vector<int> hidden_steps(const Scenario& s, const std::string& camera);

// Region A / B steps for a trajectory of n steps (see ObstacleRule), or empty if type is out of range.
std::vector<int> region_steps(char region, int type, int n);

}  // namespace sm7::app
