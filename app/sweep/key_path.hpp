#pragma once
// A scenario key by its path, as messages spell it ("trajectory.approach_mm", "cameras[1].fovy_deg",
// "trajectory.approach_mm[2]"), and setting it in a scenario's YAML tree. A sweep's point is the base
// scenario's tree with its parameters set this way, then read by the ordinary scenario loader, so a
// point is checked exactly as a file saying the same would be.
#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

namespace sm7::app {

struct KeyStep {
  std::string name;  // a map key; empty for an index step
  int index = -1;    // a list index (>= 0) for an index step
};

struct KeyPath {
  std::string text;  // as written
  std::vector<KeyStep> steps;
  // The path as the scenario loader spells it: indices without leading zeros ("cameras[02]" is
  // "cameras[2]"), so two spellings of one key compare equal.
  std::string canonical() const;
  // True when `other` ("cameras[0].distortion") is this path or one of its leading parts, step by
  // step (so "cameras[00].x" starts with "cameras[0]").
  bool starts_with(const KeyPath& other) const;
  bool starts_with(const std::string& other) const;
};

// Parses NAME(.NAME | [INDEX])*, NAME of letters, digits and '_'; std::nullopt when malformed.
std::optional<KeyPath> parse_key_path(const std::string& text);

// The key in words with its unit, for a figure's axis: "trajectory.approach_mm[2]" is "trajectory
// approach z, mm", "cameras[0].pose.yaw_deg" "camera 0 pose yaw, deg", cameras.count "number of
// cameras". The unit is the last name's suffix (_mm, _deg, _px, _s); an index into such a list of
// three is its x, y or z.
std::string key_label(const KeyPath& path);
// key_label's words ("trajectory approach z") and its unit ("mm", or "" when the key names none).
std::string key_words(const KeyPath& path);
std::string key_unit(const KeyPath& path);

// A deep copy of `value` whose nodes carry no position: a value a sweep sets has no line in the base
// file, so a message about it names none (YAML::Clone would give every node line 1).
YAML::Node fresh_copy(const YAML::Node& value);

// Sets the value at `path` in `root` to a fresh_copy of `value`, creating the maps of missing keys (a key
// the base leaves out). Returns why it cannot ("cameras[4]: the list has 3 items") or "" when set.
std::string set_key(YAML::Node root, const KeyPath& path, const YAML::Node& value);

}  // namespace sm7::app
