// sm7sim: the command-line entry point. Each subcommand's work lives in app/cmd_*.cpp.
//
// Exit status: 0 success; 1 a failure of the run itself (a bug, an environment problem, or a result
// the command reports as failed, such as a fit that did not converge); 2 bad input (the message
// names the file, the key and what was expected; nothing is written).
#include <CLI/CLI.hpp>

#include <exception>
#include <functional>
#include <iostream>
#include <string>

#include "app/cmd_fit_camera.hpp"
#include "app/cmd_render.hpp"
#include "app/cmd_run.hpp"
#include "app/errors.hpp"

namespace sm7::app {
const char* version();
}

int main(int argc, char** argv) {
  using namespace sm7::app;
  CLI::App cli{"sm7sim: the SM7 vision-control testbed (camera-space manipulation, simulated)"};
  cli.set_version_flag("--version", version());
  cli.require_subcommand(1);
  std::function<int()> action;

  std::string scenario, out_dir, samples;
  int step = 0;

  auto* render = cli.add_subcommand("render", "Drive the robot to one step of a scenario and render every camera");
  render->add_option("scenario", scenario, "Scenario YAML file")->required();
  render->add_option("--step", step, "Trajectory step (0-based)")->default_val(0);
  render->add_option("-o,--out", out_dir, "Output folder")->required();
  render->callback([&] { action = [&] { return run_render(scenario, step, out_dir); }; });

  auto* export_scene = cli.add_subcommand("export-scene", "Write the complete MJCF scene, for mujoco-simulate");
  export_scene->add_option("scenario", scenario, "Scenario YAML file")->required();
  export_scene->add_option("-o,--out", out_dir, "Output folder")->required();
  export_scene->callback([&] { action = [&] { return run_export_scene(scenario, out_dir); }; });

  auto* fit = cli.add_subcommand("fit-camera", "Fit the six-parameter camera model (3)-(5) to samples");
  fit->add_option("--samples", samples, "CSV with Fx_mm,Fy_mm,Fz_mm,Xc_px,Yc_px[,weight]")->required();
  fit->callback([&] { action = [&] { return run_fit_camera(samples, std::cout); }; });

  RunOptions run_options;
  std::uint64_t seed = 0;
  auto add_run_options = [&](CLI::App* sub, int default_trials) {
    sub->add_option("-o,--out", out_dir, "Output folder")->required();
    // The two subcommands share run_options, so each applies its own default in its callback.
    sub->add_option("--trials", run_options.trials,
                    "Noise trials (per condition), default " + std::to_string(default_trials))
        ->check(CLI::Range(1, 100000));
    sub->add_option("--jobs", run_options.jobs, "Worker processes on this machine")
        ->default_val(1)
        ->check(CLI::Range(1, 256));
    sub->add_option("--seed", seed, "Override the scenario's seed");
  };
  auto* run = cli.add_subcommand("run", "Run the vision control loop on a scenario (N noise trials)");
  run->add_option("scenario", scenario, "Scenario YAML file")->required();
  add_run_options(run, 1);
  run->callback([&] {
    if (run->count("--seed")) run_options.seed = seed;
    if (!run->count("--trials")) run_options.trials = 1;
    action = [&] { return run_run(scenario, out_dir, run_options); };
  });

  auto* paper = cli.add_subcommand("paper", "The paper's experiments: no obstacle, region A types 1-11, region B 1-3");
  paper->add_option("--scenario", scenario, "Base scenario (default scenes/paper/no_obstacle.yaml)");
  add_run_options(paper, 10);
  paper->callback([&] {
    if (paper->count("--seed")) run_options.seed = seed;
    if (!paper->count("--trials")) run_options.trials = 10;
    if (scenario.empty()) scenario = default_paper_scenario();
    action = [&] { return run_paper(scenario, out_dir, run_options); };
  });

  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    cli.exit(e);
    return 2;
  }
  try {
    return action();
  } catch (const UserError& e) {
    std::cerr << "sm7sim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sm7sim: internal error: " << e.what() << "\n";
    return 1;
  }
}
