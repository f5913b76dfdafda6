#include "app/sweep/key_path.hpp"

#include <regex>
#include <utility>

namespace sm7::app {

std::optional<KeyPath> parse_key_path(const std::string& text) {
  static const std::regex kStep(R"(^(\.?)([A-Za-z0-9_]+)|^\[([0-9]{1,6})\])");
  KeyPath path{text, {}};
  std::string rest = text;
  std::smatch m;
  while (!rest.empty()) {
    if (!std::regex_search(rest, m, kStep)) return std::nullopt;
    if (m[2].matched) {
      // A name needs a '.' before it, except the first.
      if (path.steps.empty() == (m[1].length() == 1)) return std::nullopt;
      path.steps.push_back({m[2].str(), -1});
    } else {
      if (path.steps.empty()) return std::nullopt;
      path.steps.push_back({"", std::stoi(m[3].str())});
    }
    rest = m.suffix().str();
  }
  if (path.steps.empty()) return std::nullopt;
  return path;
}

std::string KeyPath::canonical() const {
  std::string out;
  for (const KeyStep& s : steps)
    out += s.index < 0 ? (out.empty() ? "" : ".") + s.name : "[" + std::to_string(s.index) + "]";
  return out;
}

bool KeyPath::starts_with(const KeyPath& other) const {
  if (other.steps.size() > steps.size()) return false;
  for (std::size_t i = 0; i < other.steps.size(); ++i)
    if (steps[i].name != other.steps[i].name || steps[i].index != other.steps[i].index)
      return false;
  return true;
}

bool KeyPath::starts_with(const std::string& other) const {
  if (const auto path = parse_key_path(other)) return starts_with(*path);
  if (text.compare(0, other.size(), other) != 0) return false;  // not a path: as text
  return other.size() == text.size() || text[other.size()] == '.' || text[other.size()] == '[';
}

namespace {

// A name's unit suffix and the name without it: "approach_mm" is {"approach", "mm"}.
std::pair<std::string, std::string> split_unit(const std::string& name) {
  for (const char* unit : {"mm", "deg", "px", "s"}) {
    const std::string suffix = std::string("_") + unit;
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      return {name.substr(0, name.size() - suffix.size()), unit};
  }
  return {name, ""};
}

}  // namespace

std::string key_unit(const KeyPath& path) {
  std::string unit;
  for (const KeyStep& s : path.steps)
    if (s.index < 0) unit = split_unit(s.name).second;
  return unit;
}

std::string key_words(const KeyPath& path) {
  const std::string key = path.canonical();
  if (key == "cameras.count") return "number of cameras";
  if (key == "cameras.distance_mm") return "camera distance";
  std::string words, unit;
  for (std::size_t i = 0; i < path.steps.size(); ++i) {
    const KeyStep& s = path.steps[i];
    std::string word;
    if (s.index < 0) {
      auto [name, u] = split_unit(s.name);
      unit = u;
      // "cameras[1]" is "camera 1"
      if (name == "cameras" && i + 1 < path.steps.size() && path.steps[i + 1].index >= 0) {
        word = "camera " + std::to_string(path.steps[++i].index);
      } else {
        word = name;
      }
    } else if (!unit.empty() && s.index < 3) {
      word = std::string(1, "xyz"[s.index]);
    } else {
      word = "[" + std::to_string(s.index) + "]";
    }
    for (char& c : word)
      if (c == '_') c = ' ';
    words += (words.empty() ? "" : " ") + word;
  }
  return words;
}

std::string key_label(const KeyPath& path) {
  const std::string unit = key_unit(path);
  return unit.empty() ? key_words(path) : key_words(path) + ", " + unit;
}

YAML::Node fresh_copy(const YAML::Node& value) {
  if (value.IsScalar()) return YAML::Node(value.Scalar());
  if (value.IsSequence()) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (const auto& item : value) list.push_back(fresh_copy(item));
    return list;
  }
  if (value.IsMap()) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& entry : value) map[entry.first.Scalar()] = fresh_copy(entry.second);
    return map;
  }
  return YAML::Node(YAML::NodeType::Null);
}

std::string set_key(YAML::Node root, const KeyPath& path, const YAML::Node& value) {
  // Node handles are rebound with reset(): assigning one handle to another would change the tree.
  YAML::Node here;
  here.reset(root);
  std::string at;  // the path so far, for messages
  for (std::size_t i = 0; i < path.steps.size(); ++i) {
    const KeyStep& step = path.steps[i];
    const bool last = i + 1 == path.steps.size();
    if (step.index < 0) {
      at += (at.empty() ? "" : ".") + step.name;
      if (!here.IsMap()) {
        return (at.size() > step.name.size() ? at.substr(0, at.size() - step.name.size() - 1)
                                             : std::string("(top level)")) +
               ": not a map, so it has no key '" + step.name + "'";
      }
      if (last) {
        here[step.name] = fresh_copy(value);
        return "";
      }
      if (!here[step.name]) here[step.name] = YAML::Node(YAML::NodeType::Map);
      YAML::Node child = here[step.name];
      here.reset(child);
    } else {
      const std::string list = at;
      at += "[" + std::to_string(step.index) + "]";
      if (!here.IsSequence()) return list + ": not a list, so it has no item " + at;
      if (static_cast<std::size_t>(step.index) >= here.size()) {
        return at + ": the list " + list + " has " + std::to_string(here.size()) + " items";
      }
      if (last) {
        here[step.index] = fresh_copy(value);
        return "";
      }
      YAML::Node child = here[step.index];
      here.reset(child);
    }
  }
  return "";
}

}  // namespace sm7::app
