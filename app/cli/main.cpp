// sm7sim: the command-line entry point. Each family of subcommands registers itself
// (app/cli/cli_*.cpp); the work lives in the folder whose job it is (docs/architecture.md).
//
// Exit status: 0 success; 1 a failure of the run itself (a bug, an environment problem, or a result
// the command reports as failed, such as a fit that did not converge); 2 bad input (the message
// names the file, the key and what was expected; nothing is written).
#include <mujoco/mujoco.h>

#include <exception>
#include <iostream>
#include <set>
#include <string>

#include "app/cli/build_info.hpp"
#include "app/cli/cli.hpp"
#include "app/infra/errors.hpp"
#include "app/infra/provenance.hpp"
#include "app/infra/version.hpp"
#include "sim/gl_backend.hpp"

namespace {

// The first argument that is not an option, when it names none of cli's commands ("" otherwise).
// The top level has flags (--help, --version) and one option with a value (--gl NAME, --gl=NAME),
// so that argument is the command.
std::string unknown_command(CLI::App& cli, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--gl") {
      ++i;
      continue;
    }
    if (!arg.empty() && arg[0] == '-') continue;
    for (const CLI::App* sub : cli.get_subcommands([](CLI::App*) { return true; }))
      if (sub->check_name(arg)) return "";
    return arg;
  }
  return "";
}

// No option of any command takes an empty value: `--shard "$SHARD"` with the variable unset in a job
// script must stop (exit 2), not run as if --shard had not been given. Flags take no value.
void refuse_empty_values(CLI::App& app) {
  const CLI::Validator non_empty(
      [](std::string& value) {
        return value.empty() ? std::string("expected a value, got an empty one") : std::string();
      },
      "");
  for (CLI::Option* option : app.get_options())
    if (option->get_type_size_max() > 0) option->check(non_empty);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    refuse_empty_values(*sub);
}

// Every option of `app` (not its subcommands') with the value the command runs with, for
// provenance.json: what was given, as typed (several values: an array); else the default (the
// variable's value once parsed, where CLI11 can print it; null where there is none); flags true or
// false.
void add_option_values(CLI::App& app, sm7::app::Json& options) {
  for (CLI::Option* option : app.get_options()) {
    const std::string& name = option->get_single_name();
    if (name == "help" || name == "help-all" || name == "version") continue;
    const std::string key = option->get_positional() ? name : "--" + name;
    if (option->get_expected_max() == 0) {  // a flag
      options[key] = option->count() > 0;
    } else if (option->count() > 0) {
      const auto& values = option->results();
      options[key] = values.size() == 1 ? sm7::app::Json(values.front()) : sm7::app::Json(values);
    } else {
      option->capture_default_str();
      const std::string value = option->get_default_str();
      options[key] = value.empty() ? sm7::app::Json(nullptr) : sm7::app::Json(value);
    }
  }
}

// "2.2.2" from mj_version()'s 222.
std::string mujoco_version() {
  const int v = mj_version();
  return std::to_string(v / 100) + "." + std::to_string(v / 10 % 10) + "." + std::to_string(v % 10);
}

// The commands that render (their provenance names the GL renderer).
bool renders(const std::string& command) {
  static const std::set<std::string> rendering{"run",     "paper", "compare", "sweep",
                                               "dataset", "bench", "render"};
  return rendering.count(command) > 0;
}

}  // namespace

namespace sm7::app {
CLI::Option* add_force_option(CLI::App* command, bool& force) {
  return command->add_flag("--force", force,
                           "Replace the -o folder as a whole even if it is not this command's "
                           "output (everything in it is removed)");
}
CLI::Option* add_full_frames_option(CLI::App* command, bool& full_frames) {
  return command->add_flag("--full-frames", full_frames,
                           "Draw and expose every look's whole image and keep no frame between "
                           "trials (the same results; docs/performance.md)");
}
}  // namespace sm7::app

int main(int argc, char** argv) {
  using namespace sm7::app;
  begin_provenance(argc, argv);
  set_provenance_source_commit(source_commit());
  CLI::App cli{"sm7sim: the SM7 vision-control testbed (camera-space manipulation, simulated)"};
  cli.set_version_flag("--version", kVersion);
  cli.require_subcommand(1);
  std::string gl;
  cli.add_option("--gl", gl,
                 "OpenGL back end: osmesa (software, the default) or egl (a GPU through EGL, else "
                 "Mesa's software EGL); overrides the environment variable MUJOCO_GL")
      ->type_name("osmesa|egl");
  Action action;
  add_scene_commands(cli, action);
  add_fit_commands(cli, action);
  add_run_commands(cli, action);
  add_bench_commands(cli, action);
  add_dataset_commands(cli, action);
  add_plot_commands(cli, action);
  add_sweep_commands(cli, action);
  add_status_commands(cli, action);
  add_methods_commands(cli, action);
  refuse_empty_values(cli);

  // CLI11 reports a word that names no command as "a subcommand is required": say what it is.
  if (const std::string unknown = unknown_command(cli, argc, argv); !unknown.empty()) {
    std::cerr << "sm7sim: unknown command '" << unknown << "'; the commands are:";
    for (const CLI::App* sub : cli.get_subcommands([](CLI::App*) { return true; }))
      std::cerr << " " << sub->get_name();
    std::cerr << " (sm7sim --help explains them)\n";
    return 2;
  }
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
    // The GL back end, before any work: an unknown name or an unusable EGL is bad input (exit 2).
    if (!gl.empty()) {
      const auto backend = sm7::sim::parse_gl_backend(gl);
      if (!backend) throw UserError("--gl '" + gl + "': expected 'osmesa' (the default) or 'egl'");
      sm7::sim::select_gl_backend(*backend);
    }
    // EGL is checked in a child process: the workers a command forks load it themselves (an EGL
    // loaded here before the fork hung them).
    if (sm7::sim::current_gl_backend() == sm7::sim::GlBackend::kEgl)
      sm7::sim::check_gl_backend_in_child();
    // What the output folder records of this run (provenance.json).
    Json options = Json::object();
    add_option_values(cli, options);
    std::string command;
    for (CLI::App* sub : cli.get_subcommands()) {
      command = sub->get_name();
      add_option_values(*sub, options);
    }
    set_provenance_command(command, std::move(options));
    set_provenance_mujoco_version(mujoco_version());
    set_provenance_gl_renderer([command]() -> std::optional<std::string> {
      if (!renders(command)) return std::nullopt;
      if (auto here = sm7::sim::gl_renderer_of_this_process()) return here;
      return sm7::sim::gl_renderer_in_child();  // the workers rendered
    });
    const int status = action();
    finish_provenance();
    return status;
  } catch (const sm7::sim::GlBackendError& e) {
    std::cerr << "sm7sim: " << e.what() << "\n";
    return 2;
  } catch (const Interrupted& e) {
    std::cerr << "sm7sim: " << e.what()
              << ": every worker stopped, no partial output written (a "
                 "dataset resumes from its complete samples)\n";
    return 128 + e.signal;
  } catch (const UserError& e) {
    std::cerr << "sm7sim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sm7sim: internal error: " << e.what() << "\n";
    return 1;
  }
}
