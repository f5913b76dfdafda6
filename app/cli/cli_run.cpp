// `run` and `paper`.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/cli/cli.hpp"
#include "app/cli/cmd_compare.hpp"
#include "app/cli/cmd_run.hpp"
#include "app/plugin/plugin_loader.hpp"
#include "app/report/figures.hpp"
#include "app/scenario/paper_conditions.hpp"
#include "app/scenario/scenario.hpp"
#include "controller/method_registry.hpp"

namespace sm7::app {
namespace {

struct RunArgs {
  std::string scenario, out_dir, figures = kDefaultFigures;
  RunCommandOptions options;
  std::string seed;  // as typed: parsed by parse_seed, the one range of every seed
  std::vector<std::string> plugins;
};

// The options of every command that runs trials (run, paper, compare), declared once.
void add_trial_options(CLI::App* sub, std::string& out_dir, int& jobs, std::string& seed,
                       std::string& figures, bool& force, bool& full_frames,
                       std::vector<std::string>& plugins) {
  sub->add_option("-o,--out", out_dir, "Output folder")->required();
  sub->add_option("--jobs", jobs, "Worker processes on this machine")
      ->default_val(1)
      ->check(CLI::Range(1, 256));
  sub->add_option("--seed", seed, "Override the scenario's seed (a whole number in [0, 2^62])");
  add_figures_option(sub, figures);
  add_force_option(sub, force);
  add_full_frames_option(sub, full_frames);
  add_plugin_option(sub, plugins);
}

// The options run and paper share; each applies its own default number of trials.
CLI::App* add_run_like(CLI::App& cli, const std::string& name, const std::string& help,
                       int default_trials, const std::shared_ptr<RunArgs>& a) {
  auto* sub = cli.add_subcommand(name, help);
  add_trial_options(sub, a->out_dir, a->options.jobs, a->seed, a->figures, a->options.force,
                    a->options.full_frames, a->plugins);
  sub->add_option("--trials", a->options.trials,
                  "Noise trials (per condition), default " + std::to_string(default_trials))
      ->check(CLI::Range(1, 100000));
  sub->add_option("--method", a->options.method,
                  "Estimation method NAME[:key=value,...] instead of the scenario's (default "
                  "paper); known: " +
                      controller::known_methods() + " and those of --plugin (docs/methods.md)");
  sub->preparse_callback([a, default_trials](std::size_t) { a->options.trials = default_trials; });
  return sub;
}

}  // namespace

void add_run_commands(CLI::App& cli, Action& action) {
  auto r = std::make_shared<RunArgs>();
  auto* run =
      add_run_like(cli, "run", "Run the vision control loop on a scenario (N noise trials)", 1, r);
  run->add_option("scenario", r->scenario, "Scenario YAML file")->required();
  run->add_flag("--frames", r->options.frames,
                "Also write trial 0's images with the detection, the model's pixel (3), the target "
                "and the hidden steps drawn, and one video per camera, to DIR/frames/");
  run->callback([r, run, &action] {
    const bool seed = run->count("--seed") > 0;
    action = [r, seed] {
      load_plugins(r->plugins);
      if (seed) r->options.seed = parse_seed("--seed", r->seed);
      r->options.figure_formats = parse_figure_formats(r->figures);
      return run_run(r->scenario, r->out_dir, r->options);
    };
  });

  auto p = std::make_shared<RunArgs>();
  auto* paper = add_run_like(
      cli, "paper", "The paper's experiments: no obstacle, region A types 1-11, region B 1-3", 10,
      p);
  paper->add_option("--scenario", p->scenario,
                    "Base scenario (default scenes/paper/no_obstacle.yaml)");
  paper->callback([p, paper, &action] {
    const bool seed = paper->count("--seed") > 0;
    if (p->scenario.empty()) p->scenario = default_paper_scenario();
    action = [p, seed] {
      load_plugins(p->plugins);
      if (seed) p->options.seed = parse_seed("--seed", p->seed);
      p->options.figure_formats = parse_figure_formats(p->figures);
      return run_paper(p->scenario, p->out_dir, p->options);
    };
  });

  auto c = std::make_shared<CompareOptions>();
  auto out_dir = std::make_shared<std::string>();
  auto seed = std::make_shared<std::string>();
  auto figures = std::make_shared<std::string>(kDefaultFigures);
  auto plugins = std::make_shared<std::vector<std::string>>();
  auto* compare = cli.add_subcommand(
      "compare", "Every method on the same observations of each trial (docs/methods.md)");
  compare->add_option("scenario", c->scenario, "Scenario YAML file (or --paper)");
  compare->add_flag("--paper", c->paper,
                    "The paper's 15 conditions on the default scene, and region B with the "
                    "refinement looks hidden");
  add_trial_options(compare, *out_dir, c->jobs, *seed, *figures, c->force, c->full_frames,
                    *plugins);
  compare
      ->add_option("--methods", c->methods,
                   "Methods NAME[:key=value,...], comma-separated; known: " +
                       controller::known_methods() + " and those of --plugin (sm7sim methods)")
      ->required();
  compare->add_option("--trials", c->trials, "Noise trials per condition")
      ->default_val(1)
      ->check(CLI::Range(1, 100000));
  compare->callback([c, out_dir, seed, figures, plugins, compare, &action] {
    if (c->paper == !c->scenario.empty()) {
      throw CLI::ValidationError("compare", "give either a SCENARIO or --paper");
    }
    const bool has_seed = compare->count("--seed") > 0;
    action = [c, out_dir, seed, figures, plugins, has_seed] {
      load_plugins(*plugins);
      if (has_seed) c->seed = parse_seed("--seed", *seed);
      c->figure_formats = parse_figure_formats(*figures);
      return run_compare(*out_dir, *c);
    };
  });
}

}  // namespace sm7::app
