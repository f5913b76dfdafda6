#pragma once
// The paper's experimental conditions (the obstacle types of its Table II) and reference values (its
// results table), as docs/paper.md ("The experiment") gives them.
#include <limits>
#include <string>
#include <vector>

#include "app/scenario/scenario.hpp"

namespace sm7::app {

struct PaperCondition {
  std::string name;                 // "no_obstacle", "A_type_3", "B_type_2"
  char region = '-';                // '-', 'A' or 'B'
  int type = 0;                     // steps hidden
  Scenario scenario;                // the base scenario with this condition's obstacle
  double paper_placement_mm = 0.0;  // NaN where the paper gives only a range
  // The range the paper gives over several conditions (region A: over all its types); NaN where
  // it gives a value of its own.
  double paper_placement_low_mm = std::numeric_limits<double>::quiet_NaN();
  double paper_placement_high_mm = std::numeric_limits<double>::quiet_NaN();
  std::string paper_placement_text;
  std::string paper_fit_text;  // the paper's fit error range (8), px
};

// The paper's default scene: scenes/paper/no_obstacle.yaml in the data folder (core/data_dir.hpp).
std::string default_paper_scenario();

// No obstacle; region A types 1-11; region B types 1-3; each hiding the tag from every camera.
std::vector<PaperCondition> paper_conditions(const Scenario& base);

}  // namespace sm7::app
