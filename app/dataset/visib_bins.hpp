#pragma once
// Detection against the tag's visible fraction: the one home of the bins ([0, 0.1), ..., [0.9, 1)
// and 1 exactly in its own bin), of what each bin counts and of how the table is written, shared by
// the dataset's summary (app/dataset/reports.hpp) and `dataset-eval` (app/dataset/evaluate.hpp).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sm7::app {

inline constexpr int kVisibBins = 10;

// One image in which the tag is rendered (visib_fract defined).
struct ImageOutcome {
  double visib_fract = 0.0;
  bool detected = false;
  std::optional<double> centre_error_px, corner_error_max_px;  // when detected
};

struct VisibBin {
  double lo = 0, hi = 0;
  int images = 0, detected = 0;
  std::vector<double> centre_errors, corner_errors;  // px, of the detected images
  double detection_rate() const;                      // detected / images; NaN without images
};

// The bin of a visible fraction: floor(10 v) below 1, bin 10 for exactly 1.
int visib_bin_of(double visib_fract);
std::vector<VisibBin> visib_bins(const std::vector<ImageOutcome>& images);

// summary.csv: visib_fract_lo, visib_fract_hi, images, detected, detection_rate, centre error
// mean / median / max (px); with_corners appends the same three of the worst corner's error.
std::string visib_bins_csv(const std::vector<VisibBin>& bins, bool with_corners);
// The text table for the terminal, the same columns.
std::string visib_bins_table(const std::vector<VisibBin>& bins, bool with_corners);
// summary.json's by_visib_fract (with_corners: plus the corner error's three).
nlohmann::ordered_json visib_bins_json(const std::vector<VisibBin>& bins, bool with_corners);

double mean_of(const std::vector<double>& v);  // NaN when empty (the median: app/infra/stats.hpp)
double max_of(const std::vector<double>& v);   // NaN when empty

}  // namespace sm7::app
