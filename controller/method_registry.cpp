#include "controller/method_registry.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "controller/changepoint_method.hpp"
#include "controller/orthographic_method.hpp"
#include "controller/pinhole_method.hpp"

namespace sm7::controller {
namespace {

// Parameter defaults, chosen on the synthetic tests (tests/controller/test_methods.cpp) and the
// reasons in docs/methods.md, with one exception: changepoint's model_error_px is set from the fit
// errors (8) the paper scene's cameras leave (docs/methods.md says how), so on that scene it is not
// an independent choice.
std::vector<MethodParameter> refinement_parameters() {
  return {
      {"rounds", 1, 10, true, 3, "refinement looks at most"},
      {"weight", 0.001, 1000, false, 10, "weight of a refinement sample in W (trajectory: 1)"},
      {"standoff_mm", 0, 50, false, 0, "each look this much higher than the estimate (d3 less)"},
      {"tolerance_mm", 0, 10, false, 0.001,
       "stop when the commanded point moves less than this between looks"},
  };
}

RefinementRule refinement_rule(const MethodValues& v) {
  RefinementRule r;
  r.rounds = static_cast<int>(v.at("rounds"));
  r.weight = v.at("weight");
  r.standoff_mm = v.at("standoff_mm");
  r.tolerance_mm = v.at("tolerance_mm");
  return r;
}

std::unique_ptr<EstimationMethod> orthographic(OrthographicMethodOptions o,
                                               const std::vector<CameraKnowledge>& cameras) {
  return std::make_unique<OrthographicMethod>(std::move(o), cameras);
}

std::vector<MethodSpec> build_registry() {
  const decltype(MethodSpec::missing) nothing_missing;  // empty: needs nothing of the cameras
  std::vector<MethodSpec> r;
  r.push_back({"paper",
               "the paper's method: W = I in (4)-(5), the estimate (6)-(7) after the trajectory",
               {},
               nothing_missing,
               [](const MethodValues&, const std::vector<CameraKnowledge>& c) {
                 return orthographic({}, c);
               }});
  r.push_back({"weighted",
               "skewing: a sample d px from the target's pixel weighs 1 + (peak - 1) exp(-d / "
               "length_px) in W",
               {{"peak", 1, 1000, false, 10, "weight of a sample on the target's pixel"},
                {"length_px", 1, 10000, false, 30, "distance over which the extra weight decays"}},
               nothing_missing,
               [](const MethodValues& v, const std::vector<CameraKnowledge>& c) {
                 OrthographicMethodOptions o;
                 o.skewing = {v.at("peak"), v.at("length_px")};
                 return orthographic(o, c);
               }});
  r.push_back({"refine",
               "refinement looks: move to the estimate, every camera looks, the samples join the "
               "fit with a weight, refit, re-estimate",
               refinement_parameters(), nothing_missing,
               [](const MethodValues& v, const std::vector<CameraKnowledge>& c) {
                 OrthographicMethodOptions o;
                 o.refinement = refinement_rule(v);
                 return orthographic(o, c);
               }});
  std::vector<MethodParameter> flat = refinement_parameters();
  flat[0].min = 0;  // rounds: 0 is flattening alone
  r.push_back({"flattened",
               "flattening: pixels rescaled about each camera's stated principal point by depth "
               "(its stated distance, or its stated focal length over the fitted scale), so the "
               "orthographic model fits a perspective camera; with refinement looks",
               flat,
               [](const MethodValues&,
                  const std::vector<CameraKnowledge>& cameras) -> std::optional<std::string> {
                 for (std::size_t i = 0; i < cameras.size(); ++i) {
                   if (auto m = flattening_missing(cameras[i], i)) return m;
                 }
                 return std::nullopt;
               },
               [](const MethodValues& v, const std::vector<CameraKnowledge>& c) {
                 OrthographicMethodOptions o;
                 o.refinement = refinement_rule(v);
                 o.flattening.enabled = true;
                 return orthographic(o, c);
               }});
  r.push_back({"pinhole",
               "the calibrated baseline: each camera's pinhole fitted to a 3-D grid of calibration "
               "poses (DLT and Gauss-Newton), the target triangulated and reached by inverse "
               "kinematics",
               {{"grid", 2, 5, true, 3, "calibration poses per axis (grid^3 poses)"},
                {"margin_mm", 0, 200, false, 20,
                 "the calibration box beyond the trajectory's tool points, each side"}},
               nothing_missing,
               [](const MethodValues& v, const std::vector<CameraKnowledge>&) {
                 return std::unique_ptr<EstimationMethod>(std::make_unique<PinholeMethod>(
                     PinholeOptions{static_cast<int>(v.at("grid")), v.at("margin_mm")}));
               }});
  r.push_back(
      {"changepoint",
       "a camera that moved: per camera a chi-square test of the one-C fit; if it fails, the "
       "step K that splits the samples into two explained segments, and the camera is left "
       "out of (6)-(7)",
       {{"model_error_px", 0, 5, false, 0.3,
         "the orthographic model's own error per axis, added to the detector's noise"},
        {"min_segment", 4, 10, true, 6, "samples each segment of a split needs"}},
       nothing_missing,
       [](const MethodValues& v, const std::vector<CameraKnowledge>&) {
         ChangePointRule rule;
         rule.model_error_px = v.at("model_error_px");
         rule.min_segment = static_cast<int>(v.at("min_segment"));
         return std::unique_ptr<EstimationMethod>(std::make_unique<ChangePointMethod>(rule));
       }});
  return r;
}

// The shortest text that reads back as v (0.3, not 0.29999999999999999).
std::string number(double v) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof(text), v).ptr;
  return std::string(text, end);
}

std::deque<MethodSpec>& registry() {
  static std::deque<MethodSpec> methods = [] {
    std::vector<MethodSpec> built_in = build_registry();
    return std::deque<MethodSpec>(built_in.begin(), built_in.end());
  }();
  return methods;
}

// What is wrong with one spec on its own, or "".
std::string spec_problem(const MethodSpec& m) {
  if (m.name.empty()) return "a method without a name";
  for (char c : m.name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
      return "method name '" + m.name + "' has a character other than a letter, digit, _ or -";
  }
  if (!m.make) return "method '" + m.name + "' has no factory";
  for (const auto& p : m.parameters) {
    const bool bad_range = !std::isfinite(p.min) || !std::isfinite(p.max) || p.min > p.max;
    const bool bad_default =
        p.default_value &&
        (!std::isfinite(*p.default_value) || *p.default_value < p.min || *p.default_value > p.max ||
         (p.whole && *p.default_value != std::floor(*p.default_value)));
    if (p.key.empty() || bad_range || bad_default) {
      return "method '" + m.name + "': parameter '" + p.key +
             "' needs a key, a finite range min <= max and a default inside it";
    }
  }
  return "";
}

}  // namespace

const std::deque<MethodSpec>& method_registry() {
  return registry();
}

void add_methods(std::vector<MethodSpec> specs) {
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const MethodSpec& m = specs[i];
    if (const std::string problem = spec_problem(m); !problem.empty()) {
      throw std::invalid_argument(m.source + ": " + problem);
    }
    const MethodSpec* earlier = find_method(m.name);
    for (std::size_t j = 0; j < i && !earlier; ++j) {
      if (specs[j].name == m.name) earlier = &specs[j];
    }
    if (earlier) {
      throw std::invalid_argument("two methods named '" + m.name + "': " + earlier->source +
                                  " and " + m.source);
    }
  }
  for (MethodSpec& m : specs) registry().push_back(std::move(m));
}

const MethodSpec* find_method(const std::string& name) {
  for (const auto& m : method_registry())
    if (m.name == name) return &m;
  return nullptr;
}

std::string known_methods() {
  std::string s;
  for (const auto& m : method_registry()) s += (s.empty() ? "" : ", ") + m.name;
  return s;
}

std::string known_parameters(const MethodSpec& spec) {
  std::string s;
  for (const auto& p : spec.parameters) {
    s += (s.empty() ? "" : ", ") + p.key + " (" + (p.whole ? "whole number" : "number") + " in [" +
         number(p.min) + ", " + number(p.max) + "]" +
         (p.default_value ? ", default " + number(*p.default_value) : ", optional") + ")";
  }
  return s.empty() ? "none" : s;
}

std::string MethodChoice::text() const {
  std::string s = name;
  char sep = ':';
  for (const auto& [k, v] : parameters) {
    s += sep + k + "=" + number(v);
    sep = ',';
  }
  return s;
}

std::optional<MethodProblem> check_method(const MethodChoice& choice,
                                          const std::vector<CameraKnowledge>& cameras) {
  const MethodSpec* spec = find_method(choice.name);
  if (!spec) {
    return MethodProblem{"", "unknown method '" + choice.name + "'; known: " + known_methods()};
  }
  for (const auto& [key, value] : choice.parameters) {
    const MethodParameter* p = nullptr;
    for (const auto& q : spec->parameters)
      if (q.key == key) p = &q;
    if (!p) {
      return MethodProblem{key, "method '" + spec->name + "' has no parameter '" + key +
                                    "'; its parameters: " + known_parameters(*spec)};
    }
    if (!std::isfinite(value) || value < p->min || value > p->max ||
        (p->whole && value != std::floor(value))) {
      return MethodProblem{key, "method '" + spec->name + "': " + key + " = " + number(value) +
                                    " is not a " + (p->whole ? "whole number" : "number") +
                                    " in [" + number(p->min) + ", " + number(p->max) + "]"};
    }
  }
  if (auto m = spec->missing ? spec->missing(method_values(choice), cameras) : std::nullopt) {
    return MethodProblem{"", "method '" + spec->name + "': " + *m};
  }
  return std::nullopt;
}

MethodValues method_values(const MethodChoice& choice) {
  MethodValues v;
  if (const MethodSpec* spec = find_method(choice.name)) {
    for (const auto& p : spec->parameters)
      if (p.default_value) v[p.key] = *p.default_value;
  }
  for (const auto& [k, x] : choice.parameters) v[k] = x;
  return v;
}

std::unique_ptr<EstimationMethod> make_method(const MethodChoice& choice,
                                              const std::vector<CameraKnowledge>& cameras) {
  if (const auto problem = check_method(choice, cameras)) {
    throw std::invalid_argument(problem->message);
  }
  return find_method(choice.name)->make(method_values(choice), cameras);
}

}  // namespace sm7::controller
