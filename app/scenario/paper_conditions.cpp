#include "app/scenario/paper_conditions.hpp"

#include <limits>

namespace sm7::app {

std::string default_paper_scenario() {
  return std::string(SM7_SOURCE_DIR) + "/scenes/paper/no_obstacle.yaml";
}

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
  return conditions;
}

}  // namespace sm7::app
