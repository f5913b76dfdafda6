// `render` and `export-scene`.
#include <memory>
#include <string>

#include "app/cli/cli.hpp"
#include "app/cli/cmd_render.hpp"

namespace sm7::app {

void add_scene_commands(CLI::App& cli, Action& action) {
  struct Args {
    std::string scenario, out_dir;
    int step = 0;
    bool force = false;
  };
  auto a = std::make_shared<Args>();

  auto* render = cli.add_subcommand(
      "render", "Drive the robot to one step of a scenario and render every camera");
  render->add_option("scenario", a->scenario, "Scenario YAML file")->required();
  render->add_option("--step", a->step, "Trajectory step (0-based)")->default_val(0);
  render->add_option("-o,--out", a->out_dir, "Output folder")->required();
  add_force_option(render, a->force);
  render->callback([a, &action] {
    action = [a] { return run_render(a->scenario, a->step, a->out_dir, a->force); };
  });

  auto* export_scene =
      cli.add_subcommand("export-scene", "Write the complete MJCF scene, for mujoco-simulate");
  export_scene->add_option("scenario", a->scenario, "Scenario YAML file")->required();
  export_scene->add_option("-o,--out", a->out_dir, "Output folder")->required();
  add_force_option(export_scene, a->force);
  export_scene->callback(
      [a, &action] { action = [a] { return run_export_scene(a->scenario, a->out_dir, a->force); }; });
}

}  // namespace sm7::app
