#pragma once
// The files of a sweep folder, made from its point files alone (so a merge of shards writes what one
// unsharded run writes): sweep.csv (a row per point and trial), summary.csv and summary.json (a
// record per point: mean, std and max over its trials, app/infra/stats.hpp) and the data of the
// figure `sweep` (placement error against each varied number, a line per method).
#include <array>
#include <string>
#include <vector>

#include "app/infra/json_util.hpp"

namespace sm7::app {

inline constexpr const char* kSweepCsv = "sweep.csv";
inline constexpr const char* kSweepSummaryCsv = "summary.csv";
inline constexpr const char* kSweepSummaryJson = "summary.json";

// The columns of sweep.csv and summary.csv after `point` and the parameters' values. The statistics
// are named as `paper` and `compare` name them (placement_error_rms_mean_mm: the quantity, the
// statistic, the unit). A parameter's name is none of these and not `point` (load_sweep_spec),
// but the key `method`, whose values are the method column.
inline constexpr std::array<const char*, 11> kSweepCsvColumns = {"method",
                                                                 "trial",
                                                                 "seed",
                                                                 "status",
                                                                 "error_x_mm",
                                                                 "error_y_mm",
                                                                 "error_z_mm",
                                                                 "placement_error_rms_mm",
                                                                 "placement_error_euclid_mm",
                                                                 "fit_rms_max_px",
                                                                 "message"};
inline constexpr std::array<const char*, 14> kSweepSummaryColumns = {
    "method",
    "status",
    "trials",
    "trials_placed",
    "placement_error_rms_mean_mm",
    "placement_error_rms_std_mm",
    "placement_error_rms_max_mm",
    "placement_error_euclid_mean_mm",
    "placement_error_euclid_std_mm",
    "placement_error_euclid_max_mm",
    "fit_rms_mean_px",
    "fit_rms_max_px",
    "looks_missed_fraction",
    "message"};
// looks_missed_fraction: of every camera's trajectory looks over the point's trials, the fraction
// in which the detector found no tool tag (an obstacle's or the image's fault: blur, the tag out of
// view), from each trial's cameras' missing_steps and samples_used.
// Files written with the names these columns had before (placement_error_rms_mm_mean, ...,
// fit_rms_px_max) still read where a sweep's files are read back: python/sm7_figures/data.py.

// True when a parameter may not be named `name`: `point` or a column of the files (kSweep*Columns).
bool is_sweep_column(const std::string& name);

struct SweepFiles {
  std::string sweep_csv, summary_csv, summary_json;
  std::string figure_data;  // sweep_data.csv; empty when no parameter but `method` varies numbers
  std::string table;        // the results, a line per point, for stdout
};
SweepFiles sweep_files(const Json& sweep, const std::vector<Json>& points);

}  // namespace sm7::app
