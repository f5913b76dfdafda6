#pragma once
// The paper's figures, redrawn from simulated results (PNG).
#include <cstdint>
#include <string>
#include <vector>

#include "app/rig/trial_result.hpp"
#include "app/scenario/scenario.hpp"

namespace sm7::app {

// Figs 5-7: per camera, the measured pixel track of the tool tag beside the final model's (3)
// pixels for the same F, X above Y, steps without vision data shaded.
std::vector<std::uint8_t> pixel_tracks_png(const Scenario& scenario, const TrialResult& trial);

// Figs 8-9: placement error (9) per condition, simulated mean ± std beside the paper's value.
struct BarEntry {
  std::string label;
  double mean = 0.0, std = 0.0;
  double paper = 0.0;  // NaN: the paper gives no single value
};
std::vector<std::uint8_t> placement_bars_png(const std::string& title,
                                             const std::vector<BarEntry>& entries);

}  // namespace sm7::app
