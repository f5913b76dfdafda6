// `fit-camera`.
#include <iostream>
#include <memory>
#include <string>

#include "app/cli/cli.hpp"
#include "app/cli/cmd_fit_camera.hpp"

namespace sm7::app {

void add_fit_commands(CLI::App& cli, Action& action) {
  auto samples = std::make_shared<std::string>();
  auto* fit =
      cli.add_subcommand("fit-camera", "Fit the six-parameter camera model (3)-(5) to samples");
  fit->add_option("--samples", *samples,
                  "CSV with Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px[,weight]")
      ->required();
  fit->callback(
      [samples, &action] { action = [samples] { return run_fit_camera(*samples, std::cout); }; });
}

}  // namespace sm7::app
