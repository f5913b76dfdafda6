#pragma once
// A sweep spec: a study over a base scenario's keys, loaded strictly (schema: docs/sweeps.md).
//
//   name: cameras                        optional; default the file's stem
//   scenario: ../paper/no_obstacle.yaml  the base scenario, relative to the spec's folder
//   trials: 2                            noise trials per point (the seeds `run` gives them)
//   seed: 7                              for the random values (not the trials')
//   random_points: 10                    how many random draws, when a parameter has a range
//   set:                                 optional: keys every point sets alike (before parameters)
//     cameras[0].bump: {at_step: 10, translate_mm: [0, 0, 0], rotate_deg: [0, 0, 0]}
//   parameters:
//     - {key: cameras.count, values: [2, 3, 4]}           a grid: the points are the product
//     - {key: trajectory.approach_mm[2], range: [132.3, 172.3]}   a random value per draw
//     - {name: k1, keys: [cameras[0].distortion.k1, cameras[1].distortion.k1], values: [0, -0.1]}
//                                                         several keys set to one value
//
// The points: every combination of the grid parameters' values (the first parameter varies
// slowest), each with every random draw. Draw d sets random parameter j to lo + (hi − lo) · u with u
// the first uniform of CounterRng(derive_seed(seed, {d, j})), the same on every machine and shard.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "app/sweep/key_path.hpp"

namespace sm7::app {

// The sweep's own keys: they generate the camera list (app/scenario/camera_arrangement.hpp).
inline constexpr const char* kCameraCountKey = "cameras.count";
inline constexpr const char* kCameraDistanceKey = "cameras.distance_mm";
inline constexpr int kMaxSweepPoints = 100000;  // points are named with six digits
inline constexpr int kMaxSweepTrials = 10000;

struct SweepParameter {
  std::string name;                // the key, or `name` of a parameter of several keys
  std::vector<KeyPath> paths;      // the keys it sets (one, or `keys`)
  std::vector<YAML::Node> values;  // a grid parameter's values
  bool random = false;             // a range instead
  double lo = 0.0, hi = 0.0;
  std::string where;  // "FILE:LINE: parameters[0].key", for messages about it
};

struct SweepSpec {
  std::string file, name;
  std::string scenario_file;   // resolved against the spec's folder
  std::string scenario_where;  // "FILE:LINE: scenario", for a message about it
  int trials = 1;
  std::uint64_t seed = 1;
  int random_points = 0;                            // 0 without random parameters
  std::vector<std::pair<KeyPath, YAML::Node>> set;  // `set`, in the file's order
  std::vector<SweepParameter> parameters;
  std::vector<std::string> plugins;  // `plugins`: canonical paths, loaded by load_sweep_spec
};

// Loads and checks the spec (not yet the points: sweep_points, nor the base scenario:
// load_sweep_base); UserError naming the file, the line and the key otherwise.
SweepSpec load_sweep_spec(const std::string& path);

// One point: the value each parameter takes, in the spec's order.
struct SweepPointValues {
  int index = 0;
  std::vector<YAML::Node> values;
};
std::vector<SweepPointValues> sweep_points(const SweepSpec& spec);

// A value as text for CSV files and plots: a scalar as written, a list or map in YAML's flow style.
std::string value_text(const YAML::Node& value);

}  // namespace sm7::app
