#pragma once
// The sm7sim command line: each family of subcommands registers itself from its own
// app/cli/cli_*.cpp, so adding a command touches one file and one line of app/cli/main.cpp.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace sm7::app {

// What the parsed subcommand runs; its callback sets it. Returns the exit status.
using Action = std::function<int()>;

void add_scene_commands(CLI::App& cli, Action& action);  // render, export-scene (cli_scene.cpp)
void add_fit_commands(CLI::App& cli, Action& action);    // fit-camera (cli_fit.cpp)
void add_run_commands(CLI::App& cli, Action& action);    // run, paper (cli_run.cpp)
void add_bench_commands(CLI::App& cli, Action& action);  // bench (cli_bench.cpp)
void add_dataset_commands(CLI::App& cli,
                          Action& action);               // dataset, dataset-merge (cli_dataset.cpp)
void add_plot_commands(CLI::App& cli, Action& action);   // plot (cli_plot.cpp)
void add_sweep_commands(CLI::App& cli, Action& action);  // sweep, sweep-merge (cli_sweep.cpp)
void add_status_commands(CLI::App& cli, Action& action);   // status (cli_status.cpp)
void add_methods_commands(CLI::App& cli, Action& action);  // methods (cli_methods.cpp)

// --figures png,svg,pdf|none, the same for every command that draws figures (cli_plot.cpp). The
// text is parsed (app/report/figures.hpp) when the command runs, before any work: bad input stops
// it with nothing written.
CLI::Option* add_figures_option(CLI::App* command, std::string& text);

// --force of the commands that replace their output folder as a whole (run, paper, render,
// export-scene, bench; main.cpp): take a folder that is not this command's own output.
CLI::Option* add_force_option(CLI::App* command, bool& force);

// --full-frames of run, paper, compare and bench: every look draws and exposes the whole image
// and no frame is kept between trials (the same pixels, so the same results; app::RunOptions).
CLI::Option* add_full_frames_option(CLI::App* command, bool& full_frames);

// --plugin PATH (repeatable) of run, paper, compare, sweep, bench and methods: method plug-ins
// loaded (app/plugin/plugin_loader.hpp) when the command runs, before any method name is read
// (cli_methods.cpp).
CLI::Option* add_plugin_option(CLI::App* command, std::vector<std::string>& paths);

}  // namespace sm7::app
