#pragma once
// `sm7sim sweep SPEC.yaml -o DIR [--shard K/N] [--jobs J] [--force] [--figures F]`: a study over a
// base scenario's keys (spec: app/sweep/sweep_spec.hpp, docs/sweeps.md). Each point runs like `run`
// of the equivalent scenario file (the same trial seeds, the same numbers). A point is the unit of
// resume: DIR/points/NNNNNN.json is written whole as soon as the point's trials are in, and the same
// command run again after a kill makes only the missing points; a folder of another spec is refused.
// Once every point of the shard is in, DIR is committed as a whole (app/infra/staged_output.hpp)
// with sweep.csv, summary.csv, summary.json and the figure `sweep`.
//
// `sm7sim sweep-merge DIR... -o OUT`: shards of one spec into OUT, byte for byte the folder of one
// unsharded run.
#include <string>
#include <vector>

#include "app/infra/shard.hpp"
#include "app/report/figures.hpp"

namespace sm7::app {

inline constexpr const char* kSweepCommand = "sweep";  // the output marker's command, also of a merge
inline constexpr const char* kSweepFile = "sweep.json";
inline constexpr const char* kPointsDir = "points";

struct SweepOptions {
  Shard shard;
  int jobs = 1;
  bool force = false;
  std::vector<std::string> figure_formats{kDefaultFigures};
};

int run_sweep(const std::string& spec_path, const std::string& out_dir, const SweepOptions& options);
int run_sweep_merge(const std::vector<std::string>& dirs, const std::string& out_dir,
                    const SweepOptions& options);

// "points/000042.json"
std::string point_file_name(int index);

}  // namespace sm7::app
