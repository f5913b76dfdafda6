#pragma once
// Small PNG charts for the app's reports (the paper's Figs 5-9): line/scatter charts with markers,
// NaN gaps and shaded x bands; grouped bar charts with error bars; panels stacked into a grid.
//
// Drawn with OpenCV core/imgproc only (anti-aliased lines, FONT_HERSHEY_SIMPLEX text), encoded by
// app/infra/png.hpp. No global state: the same input gives the same bytes. Text is ASCII only: any byte
// >= 0x80 is drawn as '?' (write "theta", not the Greek letter).
//
// Pixel convention (as OpenCV drawing): pixel (i, j) is the pixel whose centre is at (i, j); the
// mapping functions below return such continuous coordinates.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace sm7::app::plot {

// Colours are BGR.
inline const cv::Scalar kBackground{255, 255, 255};
inline const cv::Scalar kGridColour{222, 222, 222};
inline const cv::Scalar kBandColour{236, 236, 236};  // shaded x intervals (e.g. occluded steps)
inline const cv::Scalar kAxisColour{60, 60, 60};     // frame, ticks, text
inline const cv::Scalar kErrorBarColour{40, 40, 40};

// A fixed ten-colour palette (matplotlib's "tab10"); i wraps around, negative i counts as 0.
cv::Scalar palette(int i);

enum class Marker {
  kNone,
  kSquare,
  kCircle,
  kDiamond,
  kTriangle,
  kPlus,   // +   (always drawn as strokes)
  kCross,  // x
  kStar,   // *   (+ and x together)
};

enum class LegendPosition { kRight, kInsideTopRight, kNone };

struct Series {
  std::string label;         // legend entry; empty: not in the legend
  std::vector<double> x, y;  // same length; a non-finite x or y is a missing point
  Marker marker = Marker::kCircle;
  std::optional<cv::Scalar> colour;  // unset: palette(index of the series in the chart)
  bool line = false;                 // join consecutive points; a missing point breaks the line
  bool filled = true;                // square/circle/diamond/triangle filled, else outlined
  int marker_size = 5;               // half-width in pixels
  int line_width = 2;                // pixels, for the line and stroked markers
};

struct Chart {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  std::vector<std::pair<double, double>> shaded_x;  // [x0, x1] intervals drawn as grey bands
  std::string shaded_label;                         // legend entry for the bands; empty: none
  // Axis ranges; unset: the data's extent (and the bands') padded by 5 % each side, or +-10 % of
  // the value (+-1 at 0) when all values are equal, or [0, 1] with no data. An explicit range is
  // used as given (lo > hi swapped, lo == hi widened as above).
  std::optional<std::pair<double, double>> x_range, y_range;
  bool y_inverted = false;  // y grows downwards, as image rows do
  bool grid = true;
  LegendPosition legend = LegendPosition::kRight;
};

// Tick positions with a 1-2-5 step (step = m * 10^k, m in {1, 2, 5}): the smallest such step whose
// ticks, from the last multiple of step <= lo to the first >= hi, number at most max_ticks. So the
// ticks cover [lo, hi] (to 1e-9 of the span: 0.3 counts as a multiple of 0.1). lo > hi is swapped;
// lo == hi is widened to +-10 % (+-1 at 0). Throws std::invalid_argument for non-finite bounds, a
// span that overflows or max_ticks < 3 (two ticks cannot cover a range with 0 inside).
struct Ticks {
  double step = 1;
  std::vector<double> values;  // values[i] = (first + i) * step, exactly this product
};
Ticks nice_ticks(double lo, double hi, int max_ticks);

// The data-to-pixel mapping of a drawn chart.
struct Axes {
  // The plot frame in pixel coordinates; x_lo maps to left, x_hi to right, y_lo to bottom (top
  // when y_inverted) and y_hi to top (bottom).
  double left = 0, top = 0, right = 0, bottom = 0;
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  bool y_inverted = false;
  std::vector<double> x_ticks, y_ticks;  // the labelled ticks (inside the ranges)
  double x_step = 1, y_step = 1;

  double px(double x) const { return left + (x - x_lo) / (x_hi - x_lo) * (right - left); }
  double py(double y) const {
    const double f = (y - y_lo) / (y_hi - y_lo);
    return y_inverted ? top + f * (bottom - top) : bottom - f * (bottom - top);
  }
  cv::Point2d to_pixel(double x, double y) const { return {px(x), py(y)}; }
};

// Throws std::invalid_argument for x/y of unequal length, a non-finite explicit range or an image
// smaller than 160 x 120.
Axes chart_axes(const Chart& chart, int width_px, int height_px);
cv::Mat draw_chart(const Chart& chart, int width_px, int height_px);  // CV_8UC3
std::vector<std::uint8_t> render_chart_png(const Chart& chart, int width_px = 900,
                                           int height_px = 600);

// Grouped bars: group g is centred at x = g; within it one bar per entry of values, side by side.
struct BarGroup {
  std::string label;           // under the group; '\n' starts another line
  std::vector<double> values;  // a non-finite value draws no bar
  // Optional error bars, as distances below and above the value (std: both = std; min/max:
  // value - min and max - value). Empty: none; else the same length as values (NaN: none).
  std::vector<double> err_low, err_high;
};

struct BarChart {
  std::string title, x_label, y_label;
  std::vector<std::string> bar_names;  // legend: one name per bar position in a group
  std::vector<BarGroup> groups;
  std::vector<cv::Scalar> colours;  // per bar position; missing entries: palette(position)
  // Unset: from 0 (bars start at 0) to the extreme value or error bar end, plus headroom for the
  // value labels.
  std::optional<std::pair<double, double>> y_range;
  int value_decimals = 3;  // value printed above each bar with this many decimals; < 0: none
  bool grid = true;
  LegendPosition legend = LegendPosition::kRight;
};

struct BarLayout {
  Axes axes;  // x in group units: x_lo = -0.5, x_hi = groups - 0.5; x_ticks empty
  std::vector<std::vector<cv::Rect>> bars;  // [group][bar]: the filled pixels; empty if no bar
};

// Throws std::invalid_argument for error vectors of the wrong length, a non-finite explicit range
// or an image smaller than 160 x 120.
BarLayout bar_chart_layout(const BarChart& chart, int width_px, int height_px);
cv::Mat draw_bar_chart(const BarChart& chart, int width_px, int height_px);  // CV_8UC3
std::vector<std::uint8_t> render_bar_chart_png(const BarChart& chart, int width_px = 900,
                                               int height_px = 600);

// Panels (CV_8UC3, any sizes) in a grid of `columns` columns, row by row, each centred in a cell
// as large as the largest panel; an optional title above. Throws std::invalid_argument for no
// panels, columns < 1 or a panel that is not CV_8UC3.
cv::Mat compose_grid(const std::vector<cv::Mat>& panels, int columns,
                     const std::string& title = "");
// Charts drawn at panel size, stacked `columns` wide (1: one above the other).
std::vector<std::uint8_t> render_grid_png(const std::vector<Chart>& charts, int columns = 1,
                                          int panel_width_px = 900, int panel_height_px = 400,
                                          const std::string& title = "");

}  // namespace sm7::app::plot
