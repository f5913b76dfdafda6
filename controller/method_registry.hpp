#pragma once
// Every estimation method by name (docs/methods.md): one entry per method with its parameters'
// schema (range, whether whole, default) and its factory. The scenario key `method`, the option
// --method, the messages that list the known methods and parameters, and docs/methods.md all read
// this one table. The built-in methods are in it from the start; methods from outside the build (a
// plug-in library, a Python class) are added to it at run time (add_methods), before any scenario
// that names them is read, and are then checked and made by the same code.
#include <deque>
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

// Where the built-in methods come from (MethodSpec::source).
inline constexpr const char* kBuiltInSource = "built-in";

struct MethodSpec {
  std::string name;
  std::string summary;
  std::vector<MethodParameter> parameters;
  // What the method needs that neither the parameters nor what the user states of the cameras
  // give: a message naming the camera or the parameter and the missing key, or nullopt. Empty: the
  // method needs nothing of the cameras.
  std::function<std::optional<std::string>(const MethodValues&,
                                           const std::vector<CameraKnowledge>&)>
      missing;
  std::function<std::unique_ptr<EstimationMethod>(const MethodValues&,
                                                  const std::vector<CameraKnowledge>&)>
      make;
  // kBuiltInSource, or where the method came from (a plug-in library's path, "python:module.Class").
  std::string source = kBuiltInSource;
};

// In order: the built-in methods, then the added ones in the order added. References stay valid
// while methods are added.
const std::deque<MethodSpec>& method_registry();
// Adds `specs`, all or none: throws std::invalid_argument naming the name and both sources when a
// name is already known or given twice, or a spec has no name, no factory or a parameter whose
// default lies outside its range.
void add_methods(std::vector<MethodSpec> specs);
const MethodSpec* find_method(const std::string& name);
// "paper, weighted, refine, flattened, pinhole, changepoint" and the added ones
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
