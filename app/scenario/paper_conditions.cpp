#include "app/scenario/paper_conditions.hpp"

#include <limits>

#include "app/infra/errors.hpp"
#include "core/data_dir.hpp"
#include "vision/parameter_estimator.hpp"

namespace sm7::app {

std::string default_paper_scenario() {
  return data_dir() + "/scenes/paper/no_obstacle.yaml";
}

namespace {

// A base trajectory hosts a condition when the condition's obstacle hides exactly `type` steps,
// region A's lie strictly inside the trajectory (its middle: neither the first nor the last step),
// and every camera keeps enough steps with vision data for the fit (4)-(5). A short base would
// otherwise run conditions whose labels say something their obstacles do not do.
void check_hosts(const Scenario& base, const PaperCondition& c) {
  if (c.region == '-') return;
  const int n = static_cast<int>(base.trajectory.size());
  const std::vector<int>& steps = c.scenario.obstacles.front().steps;
  std::string why;
  if (static_cast<int>(steps.size()) != c.type) {
    why = "it needs " + std::to_string(c.type) + " steps to hide";
  } else if (c.region == 'A' && (steps.front() <= 0 || steps.back() >= n - 1)) {
    why = "its " + std::to_string(c.type) +
          " hidden steps would reach the trajectory's ends, not lie in its middle";
  } else if (n - c.type < vision::kMinFitSamples) {
    why = "it would leave " + std::to_string(n - c.type) +
          " steps with vision data, and the fit (4)-(5) needs " +
          std::to_string(vision::kMinFitSamples);
  }
  if (!why.empty()) {
    throw UserError(base.file +
                    ": trajectory: a base for the paper's conditions needs a trajectory "
                    "that hosts each of them, but its " +
                    std::to_string(n) + " steps cannot host " + c.name + ": " + why +
                    " (the paper's trajectory has 21 steps)");
  }
}

}  // namespace

std::vector<PaperCondition> paper_conditions(const Scenario& base) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<PaperCondition> conditions;
  PaperCondition none;
  none.name = "no_obstacle";
  none.scenario = base;
  none.scenario.obstacles.clear();
  none.paper_placement_mm = 0.505;
  none.paper_placement_text = "0.505";
  none.paper_fit_text = "0.001-1.134";
  conditions.push_back(none);
  const int n = static_cast<int>(base.trajectory.size());
  auto with_region = [&](char region, int type, double paper, double paper_low, double paper_high,
                         const std::string& paper_text, const std::string& fit_text) {
    PaperCondition c;
    c.name = std::string(1, region) + "_type_" + std::to_string(type);
    c.region = region;
    c.type = type;
    c.scenario = base;
    c.scenario.name = base.name + "/" + c.name;
    ObstacleRule rule;
    rule.key = "paper condition " + c.name;
    rule.region = region;
    rule.type = type;
    rule.steps = region_steps(region, type, n);
    c.scenario.obstacles = {rule};
    c.paper_placement_mm = paper;
    c.paper_placement_low_mm = paper_low;
    c.paper_placement_high_mm = paper_high;
    c.paper_placement_text = paper_text;
    c.paper_fit_text = fit_text;
    conditions.push_back(c);
  };
  for (int type = 1; type <= 11; ++type)
    with_region('A', type, kNaN, 0.504, 0.577, "0.504-0.577 (all types)", "0.003-0.797");
  with_region('B', 1, 0.639, kNaN, kNaN, "0.639", "0.006-0.931 (all types)");
  with_region('B', 2, 0.923, kNaN, kNaN, "0.923", "0.006-0.931 (all types)");
  with_region('B', 3, 1.218, kNaN, kNaN, "1.218", "0.006-0.931 (all types)");
  for (const PaperCondition& c : conditions) check_hosts(base, c);
  return conditions;
}

}  // namespace sm7::app
