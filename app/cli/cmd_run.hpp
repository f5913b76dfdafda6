#pragma once
// `sm7sim run SCENARIO -o DIR [--trials N] [--seed S] [--jobs J] [--figures F]`: the vision control
// loop closed on the simulated robot, N noise trials; DIR/result.json, DIR/steps.csv,
// DIR/tracks_data.csv and its figure DIR/tracks.png; with --frames also DIR/frames/ (trial 0's
// images drawn with what the method saw, one video per camera: app/report/run_frames.hpp).
//
// `sm7sim paper -o DIR [--trials N] [--jobs J] [--figures F]`: the paper's experiments (no obstacle,
// region A types 1-11, region B types 1-3) with N trials each; a table beside the paper's values on
// stdout, DIR/summary.json, DIR/summary.csv, the data and figures of Figs 8-9
// (DIR/fig8_region_A_data.csv, DIR/fig8_region_A.png, fig9_region_B likewise), and each condition's
// run outputs in DIR/<condition>/.
//
// The figures are drawn from their data once every file is in place, by one Python process
// (app/report/figures.hpp).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/report/figures.hpp"

namespace sm7::app {

struct RunCommandOptions {
  int trials = 1;
  int jobs = 1;
  std::optional<std::uint64_t> seed;  // overrides the scenario's
  std::string method;                 // --method NAME[:key=value,...]; empty: the scenario's
  std::vector<std::string> figure_formats{kDefaultFigures};  // --figures; empty: none
  bool force = false;   // --force: replace a folder that is not this command's output
  bool frames = false;  // run --frames: trial 0's images with overlays and videos (run_frames.hpp)
  bool full_frames = false;  // --full-frames: whole images, no kept frames (app::RunOptions)
};

int run_run(const std::string& scenario_path, const std::string& out_dir,
            const RunCommandOptions& options);
int run_paper(const std::string& base_scenario_path, const std::string& out_dir,
              const RunCommandOptions& options);

}  // namespace sm7::app
