#include "app/sweep/sweep_spec.hpp"

#include <cmath>
#include <filesystem>
#include <set>

#include "app/infra/errors.hpp"
#include "app/infra/format.hpp"
#include "app/scenario/camera_arrangement.hpp"
#include "app/scenario/scenario.hpp"
#include "app/scenario/yaml_reader.hpp"
#include "app/sweep/sweep_report.hpp"
#include "core/random.hpp"
#include "core/seeds.hpp"

namespace sm7::app {
namespace fs = std::filesystem;
namespace {

constexpr double kMaxCameraDistanceMm = 20000.0;

// A key path: the text `text`, read at `key` (which a message names).
KeyPath read_path(const std::string& text, const YamlValue& key) {
  const auto path = parse_key_path(text);
  if (!path) {
    key.fail(
        "a scenario key path such as trajectory.approach_mm, cameras[1].fovy_deg or "
        "trajectory.approach_mm[2]",
        "the path '" + text + "'");
  }
  const bool arrangement = path->text == kCameraCountKey || path->text == kCameraDistanceKey;
  if (!arrangement && path->steps.size() >= 2 && path->steps[0].name == "cameras" &&
      path->steps[1].index < 0) {
    key.fail(std::string(kCameraCountKey) + " or " + kCameraDistanceKey +
             " (the sweep's camera arrangement) or a camera's own key, cameras[i].KEY");
  }
  return *path;
}

SweepParameter read_parameter(const YamlValue& v) {
  SweepParameter p;
  if (v.has("key") == v.has("keys")) v.fail("either key (one path) or keys (with name), not both");
  if (const auto key = v.find("key")) {
    p.paths.push_back(read_path(key->string(), *key));
    p.name = p.paths.front().text;
    // A name of its own: the column's, where the key's would be one of the files' (`seed`).
    if (const auto name = v.find("name")) {
      if (p.name == "method") name->fail("no name (the key method is the method column itself)");
      p.name = name->string();
      if (p.name.empty()) name->fail("a name for the column of this key");
    }
  } else {
    const YamlValue keys = v.at("keys");
    for (const auto& k : keys.sequence()) {
      p.paths.push_back(read_path(k.string(), k));
      if (p.paths.back().text == kCameraCountKey || p.paths.back().text == kCameraDistanceKey)
        k.fail("a scenario key (the camera arrangement's keys stand alone, as key)");
    }
    if (p.paths.size() < 2) keys.fail("a list of at least two key paths (one: use key)");
    p.name = v.at("name").string();
    if (p.name.empty()) v.at("name").fail("a name for the column of these keys");
  }
  const KeyPath& path = p.paths.front();
  const bool has_values = v.has("values"), has_range = v.has("range");
  if (has_values == has_range) v.fail("either values (a grid) or range (random values), not both");
  if (has_values) {
    const YamlValue values = v.at("values");
    const auto items = values.sequence();
    if (items.empty()) values.fail("a list of at least one value");
    for (const auto& item : items) {
      if (path.text == kCameraCountKey) {
        item.integer_in(kMinArrangedCameras, kMaxArrangedCameras);
      } else if (path.text == kCameraDistanceKey) {
        item.number_in(0.0, kMaxCameraDistanceMm, true, false, "mm");
      }
      p.values.push_back(YAML::Clone(item.tree()));
    }
  } else {
    const YamlValue range = v.at("range");
    if (path.text == kCameraCountKey)
      range.fail("values: a list of whole numbers (the number of cameras takes a grid)");
    const auto items = range.sequence();
    if (items.size() != 2) range.fail("[lo, hi], two numbers with lo < hi");
    p.random = true;
    p.lo = items[0].number();
    p.hi = items[1].number();
    if (!(p.lo < p.hi)) range.fail("[lo, hi] with lo < hi");
    // Every draw lo + (hi − lo)·u is a finite number when hi − lo is one.
    if (!std::isfinite(p.hi - p.lo)) {
      range.fail("[lo, hi] whose width hi − lo is a finite number",
                 "[" + exact(p.lo) + ", " + exact(p.hi) + "], whose width overflows");
    }
    if (path.text == kCameraDistanceKey) {
      items[0].number_in(0.0, kMaxCameraDistanceMm, true, false, "mm");
      items[1].number_in(0.0, kMaxCameraDistanceMm, true, false, "mm");
    }
  }
  // A name that is a column of the files would lose its column or give two of one name; the key
  // `method` is the method column itself.
  if (is_sweep_column(p.name) && !(p.name == "method" && v.has("key"))) {
    const YamlValue at = v.at(v.has("name") ? "name" : "key");
    at.fail(
        "a parameter name that is not a column of sweep.csv or summary.csv (point, method, "
        "trial, seed, status, message, ...)",
        "'" + p.name + "'");
  }
  p.where = v.at(v.has("key") ? "key" : "keys").where();
  v.expect_no_other_keys();
  return p;
}

}  // namespace

std::string value_text(const YAML::Node& value) {
  if (value.IsScalar()) return value.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << value;
  return e.c_str();
}

SweepSpec load_sweep_spec(const std::string& path) {
  const YamlValue root = YamlValue::load_file(path);
  SweepSpec s;
  s.file = path;
  s.name = root.find("name") ? root.at("name").string() : fs::path(path).stem().string();
  // The plug-ins first: their methods may be named by the base scenario, `set` and the parameters.
  if (const auto plugins = root.find("plugins")) s.plugins = load_plugins_key(*plugins);
  const YamlValue scenario = root.at("scenario");
  const fs::path base(scenario.string());
  s.scenario_file = base.is_absolute()
                        ? base.string()
                        : (fs::path(path).parent_path() / base).lexically_normal().string();
  s.scenario_where = scenario.where();
  if (const auto t = root.find("trials"))
    s.trials = static_cast<int>(t->integer_in(1, kMaxSweepTrials));
  if (const auto seed = root.find("seed"))
    s.seed = static_cast<std::uint64_t>(seed->integer_in(0, static_cast<long>(kMaxSeed)));
  const YamlValue params = root.at("parameters");
  const auto items = params.sequence();
  if (items.empty()) params.fail("a list of at least one parameter {key, values | range}");
  std::set<std::string> names;
  bool random = false;
  long points = 1;
  std::vector<std::pair<KeyPath, YamlValue>> paths;  // every key set, and where
  if (const auto set = root.find("set")) {
    if (!set->is_map()) set->fail("a map of key paths and their values");
    if (set->tree().size() == 0) {
      set->fail("a map of at least one key path and its value (or no set)", "an empty map");
    }
    for (const auto& entry : set->tree()) {
      const YamlValue key = set->at(entry.first.Scalar());
      s.set.emplace_back(read_path(entry.first.Scalar(), key), YAML::Clone(entry.second));
      if (s.set.back().first.text == kCameraCountKey ||
          s.set.back().first.text == kCameraDistanceKey)
        key.fail("a scenario key (the camera arrangement's keys are parameters)");
      paths.emplace_back(s.set.back().first, key);
    }
  }
  // Both spellings, when they differ: "trajectory.approach_mm[02] is trajectory.approach_mm[2]".
  const auto spelled = [](const KeyPath& a, const KeyPath& b) {
    return a.text == b.text ? a.text : a.text + " is " + b.text;
  };
  for (std::size_t j = 0; j < items.size(); ++j) {
    const YamlValue& item = items[j];
    s.parameters.push_back(read_parameter(item));
    const SweepParameter& p = s.parameters.back();
    if (!names.insert(p.name).second)
      item.at(item.has("name") ? "name" : "key").fail("a name no other parameter has");
    for (const auto& q : p.paths) {
      const bool arrangement = q.text == kCameraCountKey || q.text == kCameraDistanceKey;
      for (std::size_t k = 0; k < paths.size(); ++k) {
        const KeyPath& other = paths[k].first;
        const bool in_set = k < s.set.size();
        // The arrangement makes the whole camera list from the base's first camera: a set entry
        // of that list, of a whole camera or of what the arrangement writes would undo it.
        if (arrangement && in_set && other.steps[0].name == "cameras" &&
            (other.steps.size() == 1 || (other.steps.size() == 2 && other.steps[1].index >= 0) ||
             (other.steps.size() == 3 &&
              (other.steps[2].name == "name" || other.steps[2].name == "position_mm" ||
               other.steps[2].name == "fovy_deg" || other.steps[2].name == "intrinsics")))) {
          paths[k].second.fail(
              "a key the camera arrangement of parameters[" + std::to_string(j) + "] (" + q.text +
              ") does not make: it makes every camera's name, position_mm and fovy_deg from the "
              "base scenario's first camera (put the cameras in the base scenario, or set another "
              "key of a camera, cameras[i].KEY)");
        }
        const bool same = q.canonical() == other.canonical();
        // A parameter may set a key inside a set entry (set comes first), nothing else nests.
        const bool inside_set = in_set && !same;
        if ((q.starts_with(other) && !inside_set) || other.starts_with(q)) {
          item.at(item.has("key") ? "key" : "keys")
              .fail(same
                        ? "a key no other parameter or set entry varies (" + spelled(q, other) + ")"
                        : "a key that neither holds nor lies inside another parameter's or set "
                          "entry's (" +
                              other.text + ")");
        }
      }
      paths.emplace_back(q, item);
    }
    random = random || p.random;
    if (!p.random) {
      points *= static_cast<long>(p.values.size());
      if (points > kMaxSweepPoints)
        params.fail("at most " + std::to_string(kMaxSweepPoints) + " points in all");
    }
  }
  if (const auto n = root.find("random_points")) {
    if (!random) n->fail("no random_points: no parameter has a range (or give one a range)");
    s.random_points = static_cast<int>(n->integer_in(1, kMaxSweepPoints));
    if (points * s.random_points > kMaxSweepPoints)
      n->fail("at most " + std::to_string(kMaxSweepPoints) +
              " points in all (grid points x draws)");
  } else if (random) {
    root.at("random_points");  // missing: the error names it
  }
  root.expect_no_other_keys();
  return s;
}

std::vector<SweepPointValues> sweep_points(const SweepSpec& spec) {
  std::vector<int> grid;  // the grid parameters' indices
  for (int j = 0; j < static_cast<int>(spec.parameters.size()); ++j)
    if (!spec.parameters[j].random) grid.push_back(j);
  const int draws = spec.random_points > 0 ? spec.random_points : 1;
  std::vector<SweepPointValues> points;
  std::vector<std::size_t> at(grid.size(), 0);  // odometer over the grid, last fastest
  while (true) {
    for (int d = 0; d < draws; ++d) {
      SweepPointValues p;
      p.index = static_cast<int>(points.size());
      for (int j = 0, g = 0; j < static_cast<int>(spec.parameters.size()); ++j) {
        const SweepParameter& q = spec.parameters[j];
        if (q.random) {
          CounterRng rng(derive_seed(
              spec.seed, {static_cast<std::uint64_t>(d), static_cast<std::uint64_t>(j)}));
          p.values.push_back(YAML::Node(exact(q.lo + (q.hi - q.lo) * rng.uniform())));
        } else {
          p.values.push_back(q.values[at[g++]]);
        }
      }
      points.push_back(std::move(p));
    }
    int k = static_cast<int>(grid.size()) - 1;
    while (k >= 0 && ++at[k] == spec.parameters[grid[k]].values.size()) at[k--] = 0;
    if (k < 0) break;
  }
  return points;
}

}  // namespace sm7::app
