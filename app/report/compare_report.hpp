#pragma once
// The files of `sm7sim compare` (docs/methods.md#compare): per condition and method the placement
// error (9) (mean, std, min, max), the Euclidean error, the fit error (8), the extra moves and
// frames, in compare.json and compare.csv; the grouped bar charts' data per region; the methods'
// wall times only in timing.json, so every other file is the same for any --jobs.
#include <string>
#include <vector>

#include "app/infra/staged_output.hpp"
#include "app/rig/trial_result.hpp"
#include "app/scenario/scenario.hpp"

namespace sm7::app {

struct CompareCondition {
  std::string name;       // "no_obstacle", "B_type_3", "B_type_3_hidden_refinement", a scenario's
  char region = '-';      // '-', 'A' or 'B'
  int type = 0;           // steps hidden
  bool hides_refinement = false;
};

struct CompareInput {
  std::string scenario;  // the scenario file (the base scenario with --paper)
  std::uint64_t seed = 0;
  TargetPixels target_pixels = TargetPixels::kObserved;  // the base scenario's (every condition's)
  int trials = 0;
  std::vector<std::string> methods;  // NAME[:key=value,...]
  std::vector<CompareCondition> conditions;
  // results[condition][trial][method]
  std::vector<std::vector<std::vector<TrialResult>>> results;
};

struct CompareReport {
  std::string table;                     // one line per condition and method, for stdout
  std::vector<std::string> figure_data;  // the figures' data files written
  bool all_placed = true;
};

CompareReport write_compare_outputs(StagedOutput& out, const CompareInput& in);

}  // namespace sm7::app
