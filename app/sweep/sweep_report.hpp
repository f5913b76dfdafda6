#pragma once
// The files of a sweep folder, made from its point files alone (so a merge of shards writes what one
// unsharded run writes): sweep.csv (a row per point and trial), summary.csv and summary.json (a
// record per point: mean, std and max over its trials, app/infra/stats.hpp) and the data of the
// figure `sweep` (placement error against each varied number, a line per method).
#include <string>
#include <vector>

#include "app/infra/json_util.hpp"

namespace sm7::app {

inline constexpr const char* kSweepCsv = "sweep.csv";
inline constexpr const char* kSweepSummaryCsv = "summary.csv";
inline constexpr const char* kSweepSummaryJson = "summary.json";

// The varied keys as sweep.json lists them: [{"key": "cameras.count", "random": false}, ...].
struct SweepFiles {
  std::string sweep_csv, summary_csv, summary_json;
  std::string figure_data;  // sweep_data.csv; empty when no parameter but `method` varies numbers
};
SweepFiles sweep_files(const Json& sweep, const std::vector<Json>& points);

}  // namespace sm7::app
