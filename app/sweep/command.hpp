#pragma once
// `sm7sim sweep SPEC.yaml -o DIR [--trials N] [--shard K/N] [--jobs J] [--frames P,Q] [--force]
// [--figures F]`:
// a study over a base scenario's keys (spec: app/sweep/sweep_spec.hpp, docs/sweeps.md). Each point
// runs like `run` of the equivalent scenario file (the same trial seeds, the same numbers). A point
// is the unit of resume: DIR/points/NNNNNN.json is written whole as soon as the point's trials are
// in, and the same command run again after a kill makes only the missing points; a folder of another
// spec is refused. At the end the results are printed, a line per point, as `paper` prints its own.
// Once every point of the shard is in, DIR is committed as a whole (app/infra/staged_output.hpp)
// with sweep.csv, summary.csv, summary.json and the figure `sweep`. With --frames P,Q,... those
// points' trial 0 is drawn as `run --frames` draws it, into points/NNNNNN/ (committed whole before the
// point's file, so a point is complete with its frames or not at all; kept by resume and merge).
//
// `sm7sim sweep-merge DIR... -o OUT`: shards of one spec into OUT, byte for byte the folder of one
// unsharded run.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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
  // --frames: the points whose trial 0 is drawn like `run --frames`, into the point's folder
  // (point_frames_dir). Results, sweep.json and every other file are the same with or without it.
  std::vector<int> frames;
  // --trials: the trials per point instead of the spec's `trials` (sweep.json records the count,
  // so a folder resumes or merges only with the same).
  std::optional<int> trials;
};

int run_sweep(const std::string& spec_path, const std::string& out_dir, const SweepOptions& options);
int run_sweep_merge(const std::vector<std::string>& dirs, const std::string& out_dir,
                    const SweepOptions& options);

// DIR/sweep.json; UserError naming dir when it is no sweep folder (or one of another version).
nlohmann::ordered_json read_sweep_file(const std::filesystem::path& dir);
// The text of DIR/points/NNNNNN.json when it is complete (written whole, for this index).
std::optional<std::string> complete_point(const std::filesystem::path& dir, int index);

// "points/000042.json"
std::string point_file_name(int index);
// "points/000042": the folder of a point's frames (`--frames`), points/000042/frames/<camera>/...
std::string point_frames_dir(int index);
// The point indices of --frames "3,7" (each once, whole numbers); UserError naming --frames.
std::vector<int> parse_frames_points(const std::string& text);

}  // namespace sm7::app
