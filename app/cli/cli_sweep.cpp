// `sweep` and `sweep-merge`.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/cli/cli.hpp"
#include "app/plugin/plugin_loader.hpp"
#include "app/report/figures.hpp"
#include "app/sweep/command.hpp"

namespace sm7::app {
namespace {

struct SweepArgs {
  std::string spec, out_dir, shard, frames, figures = kDefaultFigures;
  std::optional<int> trials;  // the spec's unless given
  SweepOptions options;
  std::vector<std::string> inputs;
  std::vector<std::string> plugins;
};

}  // namespace

void add_sweep_commands(CLI::App& cli, Action& action) {
  auto a = std::make_shared<SweepArgs>();
  auto* sweep = cli.add_subcommand("sweep",
                                   "A study over a scenario's keys: every point of a sweep spec "
                                   "run like `run` (docs/sweeps.md); "
                                   "resumes an interrupted run");
  sweep->add_option("spec", a->spec, "Sweep spec YAML file")->required();
  sweep->add_option("-o,--out", a->out_dir, "Output folder")->required();
  sweep->add_option("--trials", a->trials,
                    "Noise trials per point instead of the spec's trials (a folder resumes only "
                    "with the count it was made with)");
  sweep->add_option("--shard", a->shard,
                    "K/N: make shard K of N (the points K, K+N, ...); merge with sweep-merge");
  sweep->add_option("--jobs", a->options.jobs, "Worker processes on this machine")
      ->default_val(1)
      ->check(CLI::Range(1, 256));
  sweep->add_option("--frames", a->frames,
                    "P,Q,...: those points' trial 0 drawn like `run --frames`, into "
                    "DIR/points/NNNNNN/frames (docs/sweeps.md)");
  add_force_option(sweep, a->options.force);
  add_figures_option(sweep, a->figures);
  add_plugin_option(sweep, a->plugins);
  sweep->callback([a, &action] {
    action = [a] {
      load_plugins(a->plugins);
      if (!a->shard.empty()) a->options.shard = parse_shard(a->shard, "points");
      if (!a->frames.empty()) a->options.frames = parse_frames_points(a->frames);
      a->options.trials = a->trials;
      a->options.figure_formats = parse_figure_formats(a->figures);
      return run_sweep(a->spec, a->out_dir, a->options);
    };
  });

  auto m = std::make_shared<SweepArgs>();
  auto* merge = cli.add_subcommand(
      "sweep-merge", "Merge sweep shards into one folder (identical to one unsharded run)");
  merge->add_option("dirs", m->inputs, "Shard folders")->required();
  merge->add_option("-o,--out", m->out_dir, "Output folder")->required();
  add_force_option(merge, m->options.force);
  add_figures_option(merge, m->figures);
  merge->callback([m, &action] {
    action = [m] {
      m->options.figure_formats = parse_figure_formats(m->figures);
      return run_sweep_merge(m->inputs, m->out_dir, m->options);
    };
  });
}

}  // namespace sm7::app
