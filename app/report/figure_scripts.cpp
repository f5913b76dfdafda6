#include "app/report/figure_scripts.hpp"

#include <charconv>
#include <cstdlib>
#include <stdexcept>

#include "app/infra/programs.hpp"
#include "core/data_dir.hpp"

namespace sm7::app {
namespace fs = std::filesystem;
namespace {

// python/sm7_figures/__main__.py exits with these (and prints nothing for kExitNoMatplotlib when
// asked to, so that sm7sim says it once).
constexpr int kExitBadData = 2;
constexpr int kExitNoMatplotlib = 3;

std::string env_or_empty(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr ? value : "";
}

bool holds_scripts(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "sm7_figures" / "__main__.py", ec);
}

// The scripts' folder, or empty; `tried` gets every folder looked in.
fs::path scripts_dir(std::vector<std::string>& tried) {
  std::vector<fs::path> candidates;
  if (const std::string env = env_or_empty("SM7_PYTHON_DIR"); !env.empty()) {
    candidates.push_back(env);  // an explicit choice is the only one
  } else {
    // The project's data folder (core/data_dir.hpp: share/sm7sim beside an installed program,
    // the source tree for a build) holds python/ as it holds models/ and scenes/.
    candidates.push_back(fs::path(data_dir()) / "python");
  }
  for (const fs::path& dir : candidates) {
    tried.push_back(dir.lexically_normal().string());
    if (holds_scripts(dir)) return fs::absolute(dir).lexically_normal();
  }
  return {};
}

std::vector<std::string> interpreters() {
  if (const std::string env = env_or_empty("SM7_PYTHON"); !env.empty()) return {env};
  return {"/usr/bin/python3", "python3"};
}

}  // namespace

FigureScriptsRun run_figure_scripts(const std::vector<fs::path>& data_files,
                                    const std::vector<std::string>& formats,
                                    const std::function<void(int, const std::string&)>& on_figure) {
  FigureScriptsRun run;
  const fs::path scripts = scripts_dir(run.tried);
  if (scripts.empty()) {
    run.status = FigureScriptsRun::Status::kNoScripts;
    return run;
  }
  run.tried.clear();
  std::string format_list;
  for (const std::string& f : formats) format_list += (format_list.empty() ? "" : ",") + f;
  std::string pythonpath = scripts.string();
  if (const std::string old = env_or_empty("PYTHONPATH"); !old.empty()) pythonpath += ":" + old;
  // No __pycache__ written into the scripts' folder (a source tree, or a read-only installation);
  // Agg, the non-interactive backend, whatever the user's matplotlibrc says.
  const std::vector<std::pair<std::string, std::string>> env{
      {"PYTHONPATH", pythonpath}, {"PYTHONDONTWRITEBYTECODE", "1"}, {"MPLBACKEND", "Agg"}};
  for (const std::string& python : interpreters()) {
    std::vector<std::string> argv{python,      "-m",        "sm7_figures",
                                  "--formats", format_list, "--quiet-if-missing"};
    for (const fs::path& f : data_files) argv.push_back(f.string());
    run.tried.push_back(python);
    // The scripts' progress lines: "K<TAB>STEM" (python/sm7_figures/__main__.py).
    const auto on_report = [&](const std::string& line) {
      const std::size_t tab = line.find('\t');
      if (tab == std::string::npos || !on_figure) return;
      int k = 0;
      const auto [end, ec] = std::from_chars(line.data(), line.data() + tab, k);
      if (ec == std::errc() && end == line.data() + tab) on_figure(k, line.substr(tab + 1));
    };
    const ProgramExit exit =
        run_program(argv, env,
                    on_figure ? std::function<void(const std::string&)>(on_report)
                              : std::function<void(const std::string&)>());
    if (!exit.started || exit.code == kExitNoMatplotlib) continue;  // try the next interpreter
    if (exit.code == 0) {
      run.status = FigureScriptsRun::Status::kDrawn;
    } else if (exit.code == kExitBadData) {
      run.status = FigureScriptsRun::Status::kBadData;
    } else {
      throw std::runtime_error("the figure scripts (" + (scripts / "sm7_figures").string() +
                               ") failed under " + python + " with exit status " +
                               std::to_string(exit.code) + "; their messages are above");
    }
    return run;
  }
  run.status = FigureScriptsRun::Status::kNoMatplotlib;
  return run;
}

}  // namespace sm7::app
