#include "app/sweep/sweep_point.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

#include "app/infra/errors.hpp"
#include "app/infra/format.hpp"
#include "app/scenario/camera_arrangement.hpp"

namespace sm7::app {
namespace {

YAML::Node flow_vector(const Eigen::Vector3d& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int i = 0; i < 3; ++i) n.push_back(exact(v[i]));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

// What the user states of an arranged camera (its `known` block, the reference camera's): the
// distance scales with the arrangement's, and so does the focal length, as the zoom that keeps the
// field (camera_arrangement.hpp) sets it: f ∝ 1 / tan(fovy / 2) ∝ distance. A statement's error
// stays the same fraction; nothing is taken from the simulated camera.
void scale_stated_lengths(YAML::Node camera, double factor) {
  const YAML::Node& read = camera;  // const: a lookup that adds no key
  if (!read["known"] || !read["known"].IsMap()) return;
  YAML::Node known = camera["known"];
  for (const char* key : {"distance_mm", "focal_px", "focal_mm"}) {
    const YAML::Node value = read["known"][key];
    if (value && value.IsScalar()) known[key] = exact(value.as<double>() * factor);
  }
}

// The camera list of cameras.count and cameras.distance_mm, from the base's first camera.
YAML::Node arranged_cameras(const SweepBase& base, int count, double distance_mm) {
  const sim::CameraSpec& ref = base.scenario.cameras.front();
  const double ref_distance = (ref.position_mm - ref.look_at_mm).norm();
  const YAML::Node first = base.root.tree()["cameras"][0];
  YAML::Node list(YAML::NodeType::Sequence);
  const auto cams = arrange_cameras(count, distance_mm, ref.look_at_mm, ref.fovy_deg, ref_distance);
  for (std::size_t i = 0; i < cams.size(); ++i) {
    YAML::Node c = fresh_copy(first);  // every other key of the reference camera kept
    c["name"] = "cam_" + std::to_string(i);
    c["position_mm"] = flow_vector(cams[i].position_mm);
    c["fovy_deg"] = exact(cams[i].fovy_deg);
    scale_stated_lengths(c, distance_mm / ref_distance);
    list.push_back(c);
  }
  return list;
}

}  // namespace

SweepBase load_sweep_base(const SweepSpec& spec) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(spec.scenario_file, ec)) {
    throw UserError(spec.scenario_where +
                    ": expected the base scenario's file, relative to the spec's folder, got no "
                    "such file (looked for " +
                    std::filesystem::absolute(spec.scenario_file, ec).string() + ")");
  }
  YamlValue root = YamlValue::load_file(spec.scenario_file);
  Scenario s = load_scenario(root, spec.scenario_file);
  // The arrangement gives each camera a fovy_deg: a reference camera stating intrinsics (a focal
  // length in pixels instead) cannot be arranged so.
  for (const SweepParameter& p : spec.parameters) {
    const std::string& key = p.paths.front().text;
    if ((key == kCameraCountKey || key == kCameraDistanceKey) &&
        root.tree()["cameras"][0]["intrinsics"]) {
      throw UserError(p.where + ": " + key +
                      ": the camera arrangement sets each camera's fovy_deg "
                      "from the base scenario's first camera, and that camera (" +
                      spec.scenario_file +
                      ", cameras[0]) states intrinsics; give it a fovy_deg instead, or vary "
                      "cameras[i].KEY of the scenario's own cameras");
    }
  }
  std::ifstream in(spec.scenario_file, std::ios::binary);
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return {std::move(text), YamlValue::from_tree(root.tree(), spec.scenario_file), std::move(s)};
}

YAML::Node point_tree(const SweepSpec& spec, const SweepBase& base, const SweepPointValues& values,
                      std::string& edit_problem) {
  YAML::Node tree = YAML::Load(base.text);  // read anew: its nodes keep their lines
  std::optional<int> count;
  std::optional<double> distance;
  for (std::size_t j = 0; j < spec.parameters.size(); ++j) {
    const std::string& key = spec.parameters[j].paths.front().text;
    if (key == kCameraCountKey) count = values.values[j].as<int>();
    if (key == kCameraDistanceKey) distance = values.values[j].as<double>();
  }
  if (count || distance) {
    const sim::CameraSpec& ref = base.scenario.cameras.front();
    tree["cameras"] =
        arranged_cameras(base, count.value_or(static_cast<int>(base.scenario.cameras.size())),
                         distance.value_or((ref.position_mm - ref.look_at_mm).norm()));
  }
  // The base's plug-ins by their canonical paths: the point is read as the base's file name alone,
  // from no folder a relative path could be resolved against (they are loaded already).
  if (!base.scenario.plugins.empty()) {
    YAML::Node plugins(YAML::NodeType::Sequence);
    for (const std::string& p : base.scenario.plugins) plugins.push_back(p);
    tree["plugins"] = plugins;
  }
  edit_problem.clear();
  for (const auto& [path, value] : spec.set) {
    if (edit_problem.empty()) edit_problem = set_key(tree, path, value);
  }
  for (std::size_t j = 0; j < spec.parameters.size() && edit_problem.empty(); ++j) {
    for (const KeyPath& path : spec.parameters[j].paths) {
      if (path.text == kCameraCountKey || path.text == kCameraDistanceKey) continue;
      if (edit_problem.empty()) edit_problem = set_key(tree, path, values.values[j]);
    }
  }
  return tree;
}

SweepPoint make_point(const SweepSpec& spec, const SweepBase& base,
                      const SweepPointValues& values) {
  SweepPoint p;
  p.index = values.index;
  p.values = values.values;
  std::string problem;
  const YAML::Node tree = point_tree(spec, base, values, problem);
  // The point's messages name the base by its file's name, as sweep.json does: the folder's files
  // are the same wherever the command was run from and however its path was spelled.
  const std::string file = std::filesystem::path(spec.scenario_file).filename().string();
  if (!problem.empty()) {
    p.message = file + ": " + problem;
    return p;
  }
  try {
    p.scenario = load_scenario(YamlValue::from_tree(tree, file), file);
  } catch (const UnknownKeyError& e) {
    const auto refuse = [&](const std::string& where, const KeyPath& path) {
      throw UserError(spec.file + ": " + where + ": expected a key of the scenario schema, got '" +
                      path.text + "' (the scenario loader: " + e.what() + ")");
    };
    for (const auto& [path, value] : spec.set)
      if (path.starts_with(e.key)) refuse("set." + path.text, path);
    for (std::size_t j = 0; j < spec.parameters.size(); ++j) {
      const auto& paths = spec.parameters[j].paths;
      for (std::size_t k = 0; k < paths.size(); ++k) {
        if (paths[k].starts_with(e.key)) {
          refuse("parameters[" + std::to_string(j) + "]." +
                     (paths.size() == 1 ? std::string("key") : "keys[" + std::to_string(k) + "]"),
                 paths[k]);
        }
      }
    }
    p.message = e.what();
  } catch (const UserError& e) {
    p.message = e.what();
  }
  return p;
}

}  // namespace sm7::app
