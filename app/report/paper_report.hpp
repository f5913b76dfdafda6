#pragma once
// What `paper` writes besides each condition's run outputs: summary.json and summary.csv (per
// condition: placement error (9) mean/std/min/max, fit error (8) range, the paper's values) and
// the data of the bar charts of Figs 8-9; and the table it prints beside the paper.
#include <string>
#include <vector>

#include "app/infra/staged_output.hpp"
#include "app/rig/trial_result.hpp"
#include "app/scenario/paper_conditions.hpp"

namespace sm7::app {

struct PaperReport {
  std::string table;        // for stdout
  bool all_placed = false;  // every trial of every condition placed
  // The figure data written (relative to out.dir()): each condition's tracks, Figs 8 and 9.
  std::vector<std::string> figure_data;
};

// results: conditions.size() * trials_per_condition trials, condition by condition.
PaperReport write_paper_outputs(StagedOutput& out, const Scenario& base,
                                const std::vector<PaperCondition>& conditions,
                                const std::vector<TrialResult>& results, int trials_per_condition);

}  // namespace sm7::app
