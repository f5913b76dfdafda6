#pragma once
// `sm7sim compare (SCENARIO | --paper) -o DIR --methods a,b,... [--trials N] [--jobs J] [--seed S]
// [--figures F]`: every method on the same observations of each trial (docs/methods.md#compare).
// With --paper the conditions are the paper's 15 on the default scene plus region B types 1-3
// with the obstacle also hiding the refinement looks; DIR/compare.json, DIR/compare.csv,
// DIR/timing.json and the grouped bar charts compare_region_A and compare_region_B.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sm7::app {

struct CompareOptions {
  std::string scenario;  // empty with paper
  bool paper = false;
  std::string methods;  // as typed
  int trials = 1;
  int jobs = 1;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> figure_formats;
  bool force = false;        // replace an -o folder that is not compare's own
  bool full_frames = false;  // --full-frames: whole images, no kept frames (app::RunOptions)
};

int run_compare(const std::string& out_dir, const CompareOptions& options);

}  // namespace sm7::app
