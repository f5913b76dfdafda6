#include "app/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>

#include "app/infra/errors.hpp"
#include "app/plugin/plugin_loader.hpp"
#include "app/scenario/camera_knowledge.hpp"
#include "app/scenario/camera_lens.hpp"
#include "app/scenario/camera_motion_keys.hpp"
#include "app/scenario/joint_fields.hpp"
#include "app/scenario/sensor_timing_keys.hpp"
#include "app/scenario/yaml_reader.hpp"
#include "controller/trajectory.hpp"
#include "core/units.hpp"
#include "sim/camera_geometry.hpp"

namespace sm7::app {
namespace {

constexpr int kMinCameras = 2;
// The longest name of a camera or a scenario, in characters: a camera's name is its image file's, a
// scenario's is repeated in every row of a run's tracks (a name of any length made files of any size).
constexpr int kMaxNameChars = 64;

sim::CameraSpec read_camera(const YamlValue& v, sim::CameraMotion& motion,
                            sim::SensorTiming& timing, controller::CameraKnowledge& known) {
  sim::CameraSpec c;
  c.name = v.at("name").string();
  static const std::regex kName("[A-Za-z0-9_-]{1," + std::to_string(kMaxNameChars) + "}");
  if (!std::regex_match(c.name, kName)) {
    v.at("name").fail("a name of 1-" + std::to_string(kMaxNameChars) +
                      " letters, digits, '_' or '-' (it names the camera's image file)");
  }
  c.position_mm = v.at("position_mm").vector3();
  c.look_at_mm = v.at("look_at_mm").vector3();
  if ((c.look_at_mm - c.position_mm).norm() < 1.0) {
    v.at("look_at_mm").fail("a point at least 1 mm away from position_mm");
  }
  const YamlValue res = v.at("resolution_px");
  const auto wh = res.sequence();
  if (wh.size() != 2) res.fail("[width, height] in pixels");
  c.width_px = static_cast<int>(wh[0].integer_in(1, sim::kMaxImageSidePx));
  c.height_px = static_cast<int>(wh[1].integer_in(1, sim::kMaxImageSidePx));
  check_pixel_budget(c.width_px, c.height_px, res);
  motion = read_camera_motion(v);
  timing = read_sensor_timing(v, c.height_px);
  read_camera_lens(v, c);  // fovy_deg or intrinsics, distortion
  known = read_camera_knowledge(v, c);
  v.expect_no_other_keys();
  return c;
}

// The target must be in front of the camera and inside its image (the ground truth's projection,
// its intrinsics and lens: sim/camera_geometry.hpp): otherwise the camera is not looking at the
// workspace.
void check_camera_sees(const sim::CameraSpec& c, const Eigen::Vector3d& p_mm, const YamlValue& v) {
  if (!sim::camera_geometry(c, sim::stated_pose(c)).sees(p_mm)) {
    std::ostringstream s;
    s << "a camera that sees the target at (" << p_mm.transpose()
      << ") mm (it falls outside its image or behind it; point look_at_mm at the workspace or "
         "widen fovy_deg or the intrinsics)";
    v.at("look_at_mm").fail(s.str());
  }
}

controller::JointSet read_joint_set(const YamlValue& v) {
  controller::JointSet q;
  q.theta1_rad = v.at("theta1_deg").number() / kDegPerRad;
  q.theta2_rad = v.at("theta2_deg").number() / kDegPerRad;
  q.d3_mm = v.at("d3_mm").number();
  q.theta4_rad = v.at("theta4_deg").number() / kDegPerRad;
  v.expect_no_other_keys();
  return q;
}

// Names the first joint of q outside the limits, with the limits, or passes.
void check_joint_limits(const controller::JointSet& q, const YamlValue& v) {
  if (const auto outside = joint_limit_violation(q)) v.at(outside->key).fail(outside->expected);
}

std::vector<controller::JointSet> read_trajectory(const YamlValue& v) {
  controller::Trajectory t;
  if (v.has("joints")) {
    const auto items = v.at("joints").sequence();
    if (items.size() < 3) v.at("joints").fail("a list of at least 3 joint sets");
    std::vector<controller::JointSet> steps;
    for (const auto& item : items) {
      steps.push_back(read_joint_set(item));
      check_joint_limits(steps.back(), item);
    }
    v.expect_no_other_keys();
    t = controller::from_joint_sets(std::move(steps));
  } else {
    const YamlValue start_v = v.at("start");
    const controller::JointSet start = read_joint_set(start_v);
    check_joint_limits(start, start_v);
    controller::TrajectoryOptions options;
    options.steps = static_cast<int>(v.find("steps") ? v.at("steps").integer_in(3, 1000) : 21);
    if (const auto e = v.find("elbow")) {
      const std::string elbow = e->string();
      if (elbow == "positive_theta2") {
        options.elbow = controller::Elbow::kPositiveTheta2;
      } else if (elbow == "negative_theta2") {
        options.elbow = controller::Elbow::kNegativeTheta2;
      } else {
        e->fail("positive_theta2 or negative_theta2");
      }
    }
    const YamlValue approach = v.at("approach_mm");
    const Eigen::Vector3d approach_mm = approach.vector3();
    v.expect_no_other_keys();
    t = controller::make_trajectory(start, approach_mm, options);
    if (t.status == controller::TrajectoryStatus::kApproachUnreachable) {
      approach.fail(
          "a point the SM7 reaches within its joint limits with the start's tool yaw and "
          "the chosen elbow (" +
          t.message + ")");
    }
  }
  if (!t.ok()) {
    v.fail("a trajectory inside the SM7's joint limits (" + std::string(to_string(t.status)) +
           (t.bad_step >= 0 ? ", step " + std::to_string(t.bad_step) : "") + ": " + t.message +
           ")");
  }
  return t.steps;
}

ObstacleRule read_obstacle(const YamlValue& v, int n_steps,
                           const std::vector<sim::CameraSpec>& cams) {
  ObstacleRule o;
  o.key = v.key();
  const bool has_region = v.has("region");
  const bool has_steps = v.has("steps");
  if (has_region == has_steps) v.fail("either region (with type) or steps, not both or neither");
  if (has_region) {
    const YamlValue r = v.at("region");
    const std::string region = r.string();
    if (region != "A" && region != "B")
      r.fail("A (the middle of the trajectory) or B (near the target)");
    o.region = region[0];
    o.type = static_cast<int>(v.at("type").integer_in(1, n_steps - 1));
    o.steps = region_steps(*o.region, o.type, n_steps);
  } else {
    const YamlValue list = v.at("steps");
    for (const auto& item : list.sequence())
      o.steps.push_back(static_cast<int>(item.integer_in(0, n_steps - 1)));
    if (o.steps.empty())
      list.fail("a list of at least one step (an obstacle on no step hides nothing)");
    std::sort(o.steps.begin(), o.steps.end());
    o.steps.erase(std::unique(o.steps.begin(), o.steps.end()), o.steps.end());
  }
  if (const auto c = v.find("cameras")) {
    for (const auto& item : c->sequence()) {
      const std::string name = item.string();
      if (std::none_of(cams.begin(), cams.end(), [&](const auto& k) { return k.name == name; })) {
        item.fail("the name of one of the scenario's cameras");
      }
      o.cameras.push_back(name);
    }
    if (o.cameras.empty())
      c->fail("a list of at least one camera name (omit the key for every camera)");
  }
  if (const auto s = v.find("size_mm")) {
    o.size_mm = s->vector3();
    if ((o.size_mm.array() <= 0.0).any()) s->fail("three positive lengths [x, y, z] in mm");
  }
  if (const auto h = v.find("hides_refinement")) o.hides_refinement = h->boolean();
  v.expect_no_other_keys();
  return o;
}

vision::SensorModelParams read_sensor(const YamlValue& v) {
  vision::SensorModelParams s;
  if (const auto x = v.find("read_noise_dn"))
    s.read_noise_sigma_dn = x->number_in(0.0, 64.0, false, false, "DN");
  if (const auto x = v.find("shot_noise_gain_dn"))
    s.shot_noise_gain_dn = x->number_in(0.0, 10.0, false, false, "DN per electron");
  if (const auto x = v.find("blur_sigma_px"))
    s.defocus_blur_sigma_px = x->number_in(0.0, 20.0, false, false, "px");
  v.expect_no_other_keys();
  return s;
}

// `method: NAME` or `method: {name: NAME, key: value, ...}`, checked against the registry.
controller::MethodChoice read_method(const YamlValue& v,
                                     const std::vector<controller::CameraKnowledge>& cameras) {
  controller::MethodChoice m;
  const YamlValue name = v.is_map() ? v.at("name") : v;
  m.name = name.string();
  const controller::MethodSpec* spec = controller::find_method(m.name);
  if (!spec) name.fail("one of the known methods (" + controller::known_methods() + ")");
  if (v.is_map()) {
    for (const auto& p : spec->parameters) {
      if (const auto x = v.find(p.key)) m.parameters[p.key] = x->number();
    }
  }
  if (const auto problem = controller::check_method(m, cameras)) {
    if (problem->parameter.empty()) name.fail("a method it can run: " + problem->message);
    v.at(problem->parameter).fail(problem->message);
  }
  if (v.is_map()) v.expect_no_other_keys();
  return m;
}

}  // namespace

const char* to_string(TargetPixels p) {
  return p == TargetPixels::kProjection ? "projection" : "observed";
}

std::vector<controller::CameraKnowledge> camera_knowledge(const Scenario& s) {
  std::vector<controller::CameraKnowledge> k;
  for (std::size_t i = 0; i < s.cameras.size(); ++i) {
    controller::CameraKnowledge ck =
        i < s.known.size() ? s.known[i] : controller::CameraKnowledge{};
    ck.name = s.cameras[i].name;
    k.push_back(std::move(ck));
  }
  return k;
}

controller::MethodChoice parse_method_option(const std::string& option, const std::string& text,
                                             const Scenario& s) {
  controller::MethodChoice m;
  const size_t colon = text.find(':');
  m.name = text.substr(0, colon);
  auto fail = [&](const std::string& what) -> void {
    throw UserError(option + " '" + text + "': " + what);
  };
  if (colon != std::string::npos) {
    std::stringstream items(text.substr(colon + 1));
    std::string item;
    while (std::getline(items, item, ',')) {
      const size_t eq = item.find('=');
      if (eq == std::string::npos || eq == 0) fail("expected key=value, got '" + item + "'");
      const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
      if (m.parameters.count(key)) fail("parameter '" + key + "' given twice");
      size_t used = 0;
      double x = 0.0;
      try {
        x = std::stod(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != value.size() || !std::isfinite(x)) {
        fail("parameter '" + key + "': expected a finite number, got '" + value + "'");
      }
      m.parameters[key] = x;
    }
  }
  if (const auto problem = controller::check_method(m, camera_knowledge(s))) {
    // What the cameras lack is stated in the scenario's file: name it.
    const bool knowledge = problem->parameter.empty() && controller::find_method(m.name);
    fail(problem->message + (knowledge ? " (state it in " + s.file + ")" : ""));
  }
  return m;
}

std::vector<int> region_steps(char region, int type, int n) {
  if (type < 1 || type > n) return {};
  const int first = region == 'A' ? (n - 1) / 2 - (type - 1) / 2 : n - type;
  std::vector<int> steps;
  for (int k = 0; k < type; ++k) steps.push_back(first + k);
  return steps;
}

void check_pixel_budget(int width_px, int height_px, const YamlValue& key) {
  if (static_cast<long>(width_px) * height_px > sim::kMaxImagePixels) {
    key.fail("an image of at most " + std::to_string(sim::kMaxImagePixels) +
             " pixels (4096 x 4096: the renderer's memory budget per camera)");
  }
}

std::uint64_t parse_seed(const std::string& option, const std::string& text) {
  const bool digits =
      !text.empty() && text.size() <= 19 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (digits) {
    const std::uint64_t v = std::stoull(text);  // at most 19 digits: no overflow in 64 bits
    if (v <= kMaxSeed) return v;
  }
  throw UserError(option + ": expected a whole number in [0, " + std::to_string(kMaxSeed) +
                  "] (2^62), got '" + text + "'");
}

bool ObstacleRule::hides_from(const std::string& camera) const {
  return cameras.empty() || std::find(cameras.begin(), cameras.end(), camera) != cameras.end();
}

std::vector<int> hidden_steps(const Scenario& s, const std::string& camera) {
  std::set<int> steps;
  for (const auto& o : s.obstacles) {
    if (o.hides_from(camera)) steps.insert(o.steps.begin(), o.steps.end());
  }
  return {steps.begin(), steps.end()};
}

Scenario load_scenario(const std::string& path) {
  return load_scenario(YamlValue::load_file(path), path);
}

std::vector<std::string> load_plugins_key(const YamlValue& plugins) {
  std::vector<std::string> loaded;
  const std::filesystem::path folder = std::filesystem::path(plugins.file()).parent_path();
  for (const auto& item : plugins.sequence()) {
    const std::string given = item.string();
    if (given.empty()) item.fail("the path of a method plug-in, relative to the file's folder");
    const std::filesystem::path p(given);
    const std::string path = (p.is_absolute() ? p : folder / p).string();
    loaded.push_back(load_plugin(path, item.where()).path);
  }
  if (loaded.empty()) plugins.fail("a list of at least one method plug-in (omit the key for none)");
  return loaded;
}

Scenario load_scenario(const YamlValue& root, const std::string& path) {
  Scenario s;
  s.file = path;
  // Before any key that names a method.
  if (const auto plugins = root.find("plugins")) s.plugins = load_plugins_key(*plugins);
  s.name =
      root.find("name") ? root.at("name").string() : std::filesystem::path(path).stem().string();
  if (root.has("name") && s.name.size() > static_cast<std::size_t>(kMaxNameChars))
    root.at("name").fail("a name of at most " + std::to_string(kMaxNameChars) +
                         " characters (every row of a run's tracks repeats it)");
  if (const auto seed = root.find("seed"))
    s.seed = static_cast<std::uint64_t>(seed->integer_in(0, static_cast<long>(kMaxSeed)));

  const YamlValue cams = root.at("cameras");
  std::set<std::string> names;
  for (const auto& item : cams.sequence()) {
    s.camera_motions.emplace_back();
    s.timing.emplace_back();
    s.known.emplace_back();
    s.cameras.push_back(
        read_camera(item, s.camera_motions.back(), s.timing.back(), s.known.back()));
    if (!names.insert(s.cameras.back().name).second)
      item.at("name").fail("a name no other camera has");
  }
  if (static_cast<int>(s.cameras.size()) < kMinCameras) {
    cams.fail("a list of at least " + std::to_string(kMinCameras) +
              " cameras (the joint-angle estimate (6) needs two views)");
  }

  const YamlValue target = root.at("target");
  s.target_mm = target.at("position_mm").vector3();
  const std::string pixels = target.string_or("pixels", "observed");
  if (pixels == "observed") {
    s.target_pixels = TargetPixels::kObserved;
  } else if (pixels == "projection") {
    s.target_pixels = TargetPixels::kProjection;
  } else {
    target.at("pixels").fail(
        "observed (detect the target tag) or projection (ground truth + noise)");
  }
  if (const auto noise = target.find("projection_noise_px")) {
    s.target_projection_noise_px = noise->number_in(0.0, 10.0, false, false, "px");
  }
  target.expect_no_other_keys();
  const bool reachable =
      controller::inverse_kinematics(s.target_mm, 0.0, controller::Elbow::kPositiveTheta2) ||
      controller::inverse_kinematics(s.target_mm, 0.0, controller::Elbow::kNegativeTheta2);
  if (!reachable) {
    target.at("position_mm")
        .fail(
            "a point the SM7 can reach within its joint limits (reach 150-650 mm "
            "from the base axis, height set by d3 in [0, 200] mm)");
  }
  for (std::size_t i = 0; i < s.cameras.size(); ++i)
    check_camera_sees(s.cameras[i], s.target_mm, cams.sequence()[i]);

  s.trajectory = read_trajectory(root.at("trajectory"));
  const int n = static_cast<int>(s.trajectory.size());
  for (std::size_t i = 0; i < s.cameras.size(); ++i) {
    check_camera_motion(s.cameras[i], s.camera_motions[i], s.target_mm, s.trajectory,
                        cams.sequence()[i]);
  }

  if (const auto obs = root.find("obstacles")) {
    for (const auto& item : obs->sequence())
      s.obstacles.push_back(read_obstacle(item, n, s.cameras));
  }
  for (const auto& c : s.cameras) {
    if (static_cast<int>(hidden_steps(s, c.name).size()) >= n) {
      root.at("obstacles")
          .fail("obstacles that leave camera '" + c.name +
                "' some steps with vision data (every step is hidden)");
    }
  }
  if (const auto sensor = root.find("sensor")) s.sensor = read_sensor(*sensor);
  if (const auto motion = root.find("motion")) {
    s.motion = read_motion(*motion, s.trajectory);
    // Compensation computes each sample's exposure time from what the user states of the camera's
    // timing, never from the simulated camera's.
    if (s.motion.compensate) {
      for (std::size_t i = 0; i < s.cameras.size(); ++i) {
        if (!s.known[i].timing) {
          motion->at("compensate")
              .fail("compensation with every camera's timing stated: camera '" + s.cameras[i].name +
                        "' has no known.timing {exposure_ms, line_time_us, latency_ms}",
                    "true");
        }
      }
    }
  }
  if (const auto ctrl = root.find("controller")) {
    if (const auto bound = ctrl->find("max_residual_px"))
      s.max_residual_px =
          bound->number_in(0.0, controller::kUnreachableResidualPx, true, false, "px");
    ctrl->expect_no_other_keys();
  }
  if (const auto method = root.find("method")) s.method = read_method(*method, camera_knowledge(s));
  root.expect_no_other_keys();
  return s;
}

}  // namespace sm7::app
