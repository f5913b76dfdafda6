#pragma once
// A sweep's point as a scenario: the base scenario's YAML tree with the point's values set (the
// camera arrangement first, then every key path in the spec's order), read by the ordinary scenario
// loader. A point the loader refuses is kept, invalid, with the loader's message; a parameter path
// that names no key of the scenario schema stops the sweep (UserError naming the spec's key).
#include <optional>
#include <string>
#include <vector>

#include "app/scenario/scenario.hpp"
#include "app/scenario/yaml_reader.hpp"
#include "app/sweep/sweep_spec.hpp"

namespace sm7::app {

struct SweepPoint {
  int index = 0;
  std::vector<YAML::Node> values;   // per parameter
  std::optional<Scenario> scenario; // when valid
  std::string message;              // the loader's message when not
};

// The base scenario, read once: its tree and the scenario it makes (the arrangement's reference).
struct SweepBase {
  std::string text;   // the file's text: each point's tree is read from it anew, keeping its lines
  YamlValue root;
  Scenario scenario;
};
SweepBase load_sweep_base(const SweepSpec& spec);

// The point's YAML tree (exposed for tests: a point equals a file holding this tree).
YAML::Node point_tree(const SweepSpec& spec, const SweepBase& base, const SweepPointValues& values,
                      std::string& edit_problem);

SweepPoint make_point(const SweepSpec& spec, const SweepBase& base, const SweepPointValues& values);

}  // namespace sm7::app
