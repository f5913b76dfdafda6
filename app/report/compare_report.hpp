#pragma once
// The files of `sm7sim compare` (docs/methods.md#compare): per condition and method the placement
// error (9) (mean, std, min, max), the Euclidean error, the fit error (8), the extra moves and
// frames, in compare.json and compare.csv; the grouped bar charts' data per region; the methods'
// wall times only in timing.json, so every other file is the same for any --jobs.
#include <string>
#include <utility>
#include <vector>

#include "app/infra/json_util.hpp"

#include "app/infra/staged_output.hpp"
#include "app/rig/trial_result.hpp"
#include "app/scenario/scenario.hpp"

namespace sm7::app {

struct CompareCondition {
  std::string name;   // "no_obstacle", "B_type_3", "B_type_3_hidden_refinement", a scenario's
  char region = '-';  // '-', 'A' or 'B'
  int type = 0;       // steps hidden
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
  Json document;                                           // compare.json's
  std::vector<std::pair<std::string, std::string>> files;  // name, text: what the folder holds
};

// The files, in memory.
CompareReport compare_report(const CompareInput& in);
CompareReport write_compare_outputs(StagedOutput& out, const CompareInput& in);

// The conditions compare runs on `base`: with paper the paper's (paper_conditions) and region B's
// once more with the obstacle also hiding the refinement looks, else `base` alone. Fills in's
// scenario, seed, target pixels and conditions and returns the conditions' scenarios, in order.
std::vector<Scenario> compare_conditions(const Scenario& base, bool paper, CompareInput& in);

// Everything of `sm7sim compare -o DIR` after the trials (one function for the command and the
// module sm7): the files staged and committed with provenance.json, then the figures drawn.
CompareReport write_compare_folder(const std::string& out_dir, const CompareInput& in,
                                   const std::vector<std::string>& figure_formats);

}  // namespace sm7::app
