#pragma once
// The data behind the figures of run and paper: one CSV file per figure, beside it, written with the
// results (the figure scripts of python/sm7_figures draw from them, and so can anyone restyling a
// figure). One row per plotted point or bar, the columns named with their units; the numbers exact
// (the shortest text that reads back as the same double), a missing value empty.
#include <string>
#include <vector>

#include "app/rig/trial_result.hpp"

namespace sm7::app {

// tracks_data.csv (Figs 5-7), one trial: one row per step and camera with the detected pixel of the
// tool tag (Xc, Yc; detected_x_px, detected_y_px as in steps.csv), the final model's (3) pixel for the step's F (Xm, Ym), measured minus model,
// and whether the camera had vision data at that step (0: the step is one of its missing_steps).
std::string tracks_data_csv(const std::string& scenario_name, const TrialResult& trial);

// One condition of Figs 8-9: the simulated placement error (9) over its placed trials and the
// paper's value, or the range the paper gives over several conditions (NaN where it gives none).
struct PlacementBars {
  std::string condition;      // "no_obstacle", "A_type_3"
  std::string obstacle_type;  // "none", "3"
  int trials_placed = 0;
  double mean_mm = 0.0, std_mm = 0.0;
  double paper_mm = 0.0, paper_low_mm = 0.0, paper_high_mm = 0.0;
};

// fig8_region_A_data.csv, fig9_region_B_data.csv: per condition a row for the simulated bar (mean,
// std) and one for the paper's (its value, or its range).
std::string placement_bars_csv(const std::vector<PlacementBars>& conditions);

}  // namespace sm7::app
