#pragma once
// Every estimation method by name (docs/methods.md): one entry per method with its parameters'
// schema (range, whether whole, default) and its factory. The scenario key `method`, the option
// --method, the messages that list the known methods and parameters, and docs/methods.md all read
// this one table.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "controller/estimation_method.hpp"

namespace sm7::controller {

struct MethodParameter {
  std::string key;
  double min = 0.0, max = 0.0;          // inclusive range
  bool whole = false;                   // a whole number
  std::optional<double> default_value;  // nullopt: optional without a default (see meaning)
  std::string meaning;
};

using MethodValues = std::map<std::string, double>;  // key -> value, defaults filled in

struct MethodSpec {
  std::string name;
  std::string summary;
  std::vector<MethodParameter> parameters;
  // What the method needs that neither the parameters nor what the user states of the cameras
  // give: a message naming the camera or the parameter and the missing key, or nullopt.
  std::function<std::optional<std::string>(const MethodValues&,
                                           const std::vector<CameraKnowledge>&)>
      missing;
  std::function<std::unique_ptr<EstimationMethod>(const MethodValues&,
                                                  const std::vector<CameraKnowledge>&)>
      make;
};

const std::vector<MethodSpec>& method_registry();
const MethodSpec* find_method(const std::string& name);
// "paper, weighted, refine, flattened, pinhole, changepoint"
std::string known_methods();
// "rounds (whole number in [1, 10], default 3), weight (...)"; "none" for no parameters.
std::string known_parameters(const MethodSpec& spec);

// A method as a user chose it: its name and the parameters given (the others take defaults).
struct MethodChoice {
  std::string name = "paper";
  std::map<std::string, double> parameters;
  // NAME[:key=value,...] with the values as given, keys in order.
  std::string text() const;
  bool operator==(const MethodChoice&) const = default;
};

// What is wrong with a choice: the parameter concerned ("" for the name) and a message that lists
// what is known.
struct MethodProblem {
  std::string parameter;
  std::string message;
};
std::optional<MethodProblem> check_method(const MethodChoice& choice,
                                          const std::vector<CameraKnowledge>& cameras);

// The given parameters and the defaults of the others.
MethodValues method_values(const MethodChoice& choice);

// Builds a checked choice; throws std::invalid_argument with check_method's message otherwise.
std::unique_ptr<EstimationMethod> make_method(const MethodChoice& choice,
                                              const std::vector<CameraKnowledge>& cameras);

}  // namespace sm7::controller
