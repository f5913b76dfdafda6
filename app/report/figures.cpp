#include "app/report/figures.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <set>
#include <stdexcept>

#include "app/infra/errors.hpp"
#include "app/infra/format.hpp"
#include "app/infra/progress.hpp"
#include "app/infra/provenance.hpp"
#include "app/report/figure_scripts.hpp"

namespace sm7::app {
namespace fs = std::filesystem;
namespace {

constexpr const char* kDataSuffix = "_data.csv";
std::string joined(const std::vector<std::string>& items, const std::string& separator = ", ") {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : separator) + s;
  return out;
}

// Why no figure was drawn (which interpreters or folders were tried), and what to do about it.
std::string why_not_drawn(const FigureScriptsRun& run) {
  if (run.status == FigureScriptsRun::Status::kNoScripts)
    return "the figure scripts (sm7_figures/) are in none of " + joined(run.tried);
  return "no Python with matplotlib and numpy (tried " + joined(run.tried) + ")";
}
std::string remedy(const FigureScriptsRun& run) {
  if (run.status == FigureScriptsRun::Status::kNoScripts)
    return "set SM7_PYTHON_DIR to the folder holding sm7_figures/";
  return "apt-get install python3-matplotlib python3-numpy (or set SM7_PYTHON to a Python that has "
         "them)";
}

// Draws the figures of data_files with a progress line on stderr ("drawing figures: 2/5
// (fig8_region_A.png), ...": app/infra/progress.hpp), each named relative to `dir`.
FigureScriptsRun draw_with_progress(const std::vector<fs::path>& data_files,
                                    const std::vector<std::string>& formats, const fs::path& dir) {
  Progress progress("drawing figures", static_cast<int>(data_files.size()));
  std::string extension = ".";
  extension += joined(formats, ",");
  const FigureScriptsRun run =
      run_figure_scripts(data_files, formats, [&](int k, const std::string& stem) {
        progress.update(k, fs::path(stem).lexically_relative(dir).string() + extension);
      });
  progress.finish();
  return run;
}

std::string figure_of(const fs::path& data_file) {
  const std::string name = data_file.filename().string();
  return name.substr(0, name.size() - std::string(kDataSuffix).size());
}

}  // namespace

const std::vector<std::string>& figure_names() {
  static const std::vector<std::string> names{kTracksFigure,  kRegionAFigure,  kRegionBFigure,
                                              kDatasetFigure, kCompareAFigure, kCompareBFigure,
                                              kSweepFigure};
  return names;
}

std::string figure_data_file(const std::string& figure) {
  return figure + kDataSuffix;
}

const std::vector<std::string>& figure_formats() {
  static const std::vector<std::string> formats{"png", "svg", "pdf"};
  return formats;
}

std::vector<std::string> parse_figure_formats(const std::string& text) {
  if (text == "none") return {};
  std::set<std::string> asked;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string format = text.substr(start, end - start);
    const auto& known = figure_formats();
    if (std::find(known.begin(), known.end(), format) == known.end()) {
      throw UserError(
          "--figures: expected png, svg and/or pdf, comma-separated (e.g. png,pdf), or "
          "none; got '" +
          text + "'");
    }
    asked.insert(format);
    start = end + 1;
  }
  std::vector<std::string> formats;
  for (const auto& f : figure_formats())
    if (asked.count(f)) formats.push_back(f);
  return formats;
}

void draw_figures(const std::vector<fs::path>& data_files, const std::vector<std::string>& formats,
                  const fs::path& redraw_dir) {
  // A figure beside new data is either drawn from it now or gone: never one of the data before,
  // nor one half drawn when a signal stopped the scripts.
  const auto remove_figures = [&] {
    for (const fs::path& data : data_files) {
      for (const std::string& format : figure_formats()) {
        std::error_code ec;
        fs::remove(data.parent_path() / (figure_of(data) + "." + format), ec);
      }
    }
  };
  remove_figures();
  if (formats.empty() || data_files.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  FigureScriptsRun run;
  try {
    run = draw_with_progress(data_files, formats, redraw_dir);
  } catch (const Interrupted&) {
    remove_figures();
    std::cerr << "sm7sim: figures not drawn (interrupted); the results in " << redraw_dir.string()
              << " are complete: sm7sim plot " << redraw_dir.string() << " draws them\n";
    throw;
  }
  if (run.status == FigureScriptsRun::Status::kBadData) {
    throw std::runtime_error("the figure scripts refused figure data this program wrote in " +
                             redraw_dir.string() + " (their message is above)");
  }
  if (run.status != FigureScriptsRun::Status::kDrawn) {
    std::cerr << "sm7sim: figures skipped: " << why_not_drawn(run)
              << ". To draw them from the data "
              << "files written: " << remedy(run) << ", then sm7sim plot " << redraw_dir.string()
              << "\n";
    return;
  }
  // How long the figures took, where someone is watching (as the progress line: logs stay clean).
  if (::isatty(STDERR_FILENO) == 1) {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "figures: %zu drawn (%s) in %.1f s\n", data_files.size(),
                 joined(formats, ",").c_str(), seconds);
  }
}

int run_plot(const std::string& dir, const std::vector<std::string>& formats) {
  const fs::path folder(dir);
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw UserError(dir +
                    ": no such folder (expected a folder written by sm7sim run, paper or "
                    "dataset)");
  }
  if (formats.empty())
    throw UserError("plot: --figures none draws nothing; give png, svg and/or pdf");
  std::vector<std::string> expected;
  for (const auto& f : figure_names()) expected.push_back(figure_data_file(f));
  std::vector<fs::path> data_files;
  for (auto it = fs::recursive_directory_iterator(folder, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (it->is_regular_file(ec) &&
        std::find(expected.begin(), expected.end(), name) != expected.end())
      data_files.push_back(it->path());
  }
  if (ec) throw UserError(dir + ": cannot be read (" + ec.message() + ")");
  if (data_files.empty()) {
    throw UserError(dir + ": holds no figure data (expected one of " + joined(expected) +
                    ", in the folder or below it, as run, paper and dataset write them)");
  }
  std::sort(data_files.begin(), data_files.end());
  const FigureScriptsRun run = draw_with_progress(data_files, formats, folder);
  if (run.status == FigureScriptsRun::Status::kBadData)
    throw UserError(dir +
                    ": a figure data file is not as sm7sim writes it (the message above "
                    "names it); nothing was drawn");
  if (run.status != FigureScriptsRun::Status::kDrawn) {
    // An environment problem, not bad input and not a bug: exit status 1 with what to do.
    std::cerr << "sm7sim: figures not drawn: " << why_not_drawn(run) << ". " << remedy(run) << "\n";
    return 1;
  }
  record_figures_redrawn(folder);
  std::cout << counted(static_cast<long long>(data_files.size()), "figure") << " ("
            << joined(formats, ",") << ") drawn in " << dir << "\n";
  return 0;
}

}  // namespace sm7::app
