#pragma once
// The figure scripts (python/sm7_figures: matplotlib, one function per figure) and the Python that
// runs them. sm7sim runs them as a tool: once per command, for all of its figures.
//
// The scripts' folder (the one holding sm7_figures/): $SM7_PYTHON_DIR when set; else python/ in
// the project's data folder (core/data_dir.hpp: ../share/sm7sim/python beside an installed program,
// the source tree's python/ for a build).
// The interpreter: $SM7_PYTHON when set, and only it; else /usr/bin/python3 (Debian's, for which
// python3-matplotlib is installed), else python3 on PATH: the first that imports matplotlib and
// numpy.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace sm7::app {

struct FigureScriptsRun {
  enum class Status {
    kDrawn,
    kNoScripts,     // no folder holds the scripts
    kNoMatplotlib,  // no interpreter imports matplotlib and numpy (or none exists)
    kBadData,       // the scripts refused a data file (their message is on stderr)
  };
  Status status = Status::kDrawn;
  std::vector<std::string> tried;  // kNoScripts: the folders looked in; kNoMatplotlib: interpreters
};

// Draws the figure of every data file (a *_data.csv the scripts know) in every format ("png",
// "svg", "pdf") beside it, in one Python process. std::runtime_error when the scripts fail in
// another way (a crash: its traceback is on stderr).
// on_figure(k, stem) as figure k (from 1) of data_files is written, stem its path without the
// extension.
FigureScriptsRun run_figure_scripts(
    const std::vector<std::filesystem::path>& data_files, const std::vector<std::string>& formats,
    const std::function<void(int, const std::string&)>& on_figure = {});

}  // namespace sm7::app
