// `plot`, and the --figures option of every command that draws figures.
#include <memory>
#include <string>

#include "app/cli/cli.hpp"
#include "app/report/figures.hpp"

namespace sm7::app {

CLI::Option* add_figures_option(CLI::App* command, std::string& text) {
  return command->add_option("--figures", text,
                             "Figure formats: png, svg and/or pdf, comma-separated, or none "
                             "(default png); drawn by matplotlib from the figures' data files");
}

void add_plot_commands(CLI::App& cli, Action& action) {
  struct PlotArgs {
    std::string dir, figures = kDefaultFigures;
  };
  auto a = std::make_shared<PlotArgs>();
  auto* plot = cli.add_subcommand(
      "plot",
      "Redraw the figures of a folder written by run, paper or dataset from their data files "
      "(*_data.csv, in the folder and below it)");
  plot->add_option("dir", a->dir, "Folder")->required();
  add_figures_option(plot, a->figures);
  plot->callback([a, &action] {
    action = [a] { return run_plot(a->dir, parse_figure_formats(a->figures)); };
  });
}

}  // namespace sm7::app
