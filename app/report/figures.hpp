#pragma once
// The figures of run, paper and dataset. Each figure's data is a CSV file beside it, written with
// the results (figure_data.hpp; the dataset's in app/dataset/reports.cpp), and the figure is drawn
// from that file by the matplotlib scripts of python/sm7_figures (figure_scripts.hpp): all of a
// command's figures in one Python process, after its results are in place.
#include <filesystem>
#include <string>
#include <vector>

namespace sm7::app {

// The figures by name: figure F's data is F_data.csv, its drawings F.png, F.svg, F.pdf.
inline constexpr const char* kTracksFigure = "tracks";          // Figs 5-7, run (per condition)
inline constexpr const char* kRegionAFigure = "fig8_region_A";  // Fig 8, paper
inline constexpr const char* kRegionBFigure = "fig9_region_B";  // Fig 9, paper
inline constexpr const char* kDatasetFigure = "summary";        // dataset, dataset-merge
inline constexpr const char* kCompareAFigure = "compare_region_A";  // compare, region A
inline constexpr const char* kCompareBFigure = "compare_region_B";  // compare, region B
inline constexpr const char* kSweepFigure = "sweep";                // sweep, sweep-merge
const std::vector<std::string>& figure_names();
std::string figure_data_file(const std::string& figure);  // "tracks" -> "tracks_data.csv"
const std::vector<std::string>& figure_formats();         // png, svg, pdf

// The value of --figures: "png", "svg", "pdf" comma-separated (any order, repeats ignored) or
// "none"; the formats in the order of figure_formats(), empty for none. UserError otherwise.
inline constexpr const char* kDefaultFigures = "png";
std::vector<std::string> parse_figure_formats(const std::string& text);

// After a command wrote figure data (data_files, committed): removes the drawings beside each data
// file, which would show the data before, and draws `formats` (empty: none). Without Python and
// matplotlib the data stay and one note on stderr says how to get the figures (`apt-get install
// python3-matplotlib`, then `sm7sim plot redraw_dir`); the command's result is unchanged.
void draw_figures(const std::vector<std::filesystem::path>& data_files,
                  const std::vector<std::string>& formats, const std::filesystem::path& redraw_dir);

// `sm7sim plot DIR [--figures F]`: redraws the figure of every figure data file under DIR. UserError
// (nothing written) for a missing folder, one without figure data, --figures none or a data file
// the scripts refuse; exit status 1 (and what to install) without Python and matplotlib.
int run_plot(const std::string& dir, const std::vector<std::string>& formats);

}  // namespace sm7::app
