#include "app/report/plot.hpp"

#include "app/infra/png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace sm7::app::plot {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr int kShift = 4;  // sub-pixel bits for OpenCV drawing
constexpr double kOne = 1 << kShift;
constexpr int kMinWidth = 160, kMinHeight = 120;

// Font scales and spacing for an image size: 1 at 900 x 600, never below 0.75.
struct Style {
  double s, tick, label, title, legend;
  int pad, tick_len;
};

Style style_for(int width, int height) {
  const double s = std::clamp(std::min(width / 900.0, height / 600.0), 0.75, 2.0);
  return {s,
          0.45 * s,
          0.5 * s,
          0.62 * s,
          0.45 * s,
          static_cast<int>(std::lround(10 * s)),
          static_cast<int>(std::lround(5 * s))};
}

int thickness_for(double scale) {
  return scale >= 0.9 ? 2 : 1;
}

std::string ascii(const std::string& text) {
  std::string out = text;
  for (char& c : out)
    if (static_cast<unsigned char>(c) >= 0x80 || c == '\n' || c == '\t') c = '?';
  return out;
}

// Width and height (ascent + descent) of one line of text.
cv::Size text_size(const std::string& text, double scale) {
  int baseline = 0;
  const cv::Size sz = cv::getTextSize(ascii(text), kFont, scale, thickness_for(scale), &baseline);
  return {sz.width, sz.height + baseline};
}

enum class HAlign { kLeft, kCentre, kRight };
enum class VAlign { kTop, kMiddle, kBottom };

// Draws one line of text with its box aligned to anchor.
void put_text(cv::Mat& img, const std::string& text, cv::Point2d anchor, double scale,
              const cv::Scalar& colour, HAlign h, VAlign v) {
  int baseline = 0;
  const std::string t = ascii(text);
  const int thick = thickness_for(scale);
  const cv::Size sz = cv::getTextSize(t, kFont, scale, thick, &baseline);
  double x = anchor.x;
  if (h == HAlign::kCentre) x -= sz.width / 2.0;
  if (h == HAlign::kRight) x -= sz.width;
  // The origin is the baseline's left end; the box is [y - height, y + baseline].
  double y = anchor.y + sz.height;  // kTop
  if (v == VAlign::kMiddle) y = anchor.y + (sz.height - baseline) / 2.0;
  if (v == VAlign::kBottom) y = anchor.y - baseline;
  cv::putText(img, t, cv::Point(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y))),
              kFont, scale, colour, thick, cv::LINE_AA);
}

// Text rotated 90 degrees counter-clockwise (reading upwards), centred on centre.
void put_text_vertical(cv::Mat& img, const std::string& text, cv::Point2d centre, double scale,
                       const cv::Scalar& colour) {
  const cv::Size sz = text_size(text, scale);
  cv::Mat mask = cv::Mat::zeros(sz.height + 4, sz.width + 4, CV_8UC1);
  put_text(mask, text, {2, 2}, scale, cv::Scalar(255), HAlign::kLeft, VAlign::kTop);
  cv::Mat rotated;
  cv::rotate(mask, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int x0 = static_cast<int>(std::lround(centre.x - rotated.cols / 2.0));
  const int y0 = static_cast<int>(std::lround(centre.y - rotated.rows / 2.0));
  for (int r = 0; r < rotated.rows; ++r) {
    const int y = y0 + r;
    if (y < 0 || y >= img.rows) continue;
    for (int c = 0; c < rotated.cols; ++c) {
      const int x = x0 + c;
      const int a = rotated.at<std::uint8_t>(r, c);
      if (x < 0 || x >= img.cols || a == 0) continue;
      auto& p = img.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k)
        p[k] = cv::saturate_cast<std::uint8_t>((p[k] * (255 - a) + colour[k] * a) / 255.0);
    }
  }
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (true) {
    const std::size_t nl = text.find('\n', start);
    lines.push_back(text.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  return lines;
}

// Tick label: as many decimals as the step needs.
std::string format_tick(double v, double step) {
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 10);
  if (std::abs(v) < step * 1e-6) v = 0;  // no "-0"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string format_value(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 10), v);
  return buf;
}

// Integer sub-pixel coordinates for OpenCV's shift parameter, clamped far outside any image so
// that huge values cannot overflow.
std::int64_t fixed(double v) {
  return static_cast<std::int64_t>(std::llround(std::clamp(v, -1e6, 1e6) * kOne));
}
cv::Point fixed_pt(cv::Point2d p) {
  return {static_cast<int>(fixed(p.x)), static_cast<int>(fixed(p.y))};
}

struct Range {
  double lo, hi;
};

Range widen_degenerate(double lo, double hi) {
  if (hi < lo) std::swap(lo, hi);
  if (!std::isfinite(hi - lo) || !std::isfinite(std::abs(lo) * 1.25) ||
      !std::isfinite(std::abs(hi) * 1.25))
    throw std::invalid_argument("plot: range too wide to draw");
  const double scale = std::max({std::abs(lo), std::abs(hi), std::numeric_limits<double>::min()});
  if (hi - lo <= scale * 1e-12) {
    const double c = (lo + hi) / 2;
    const double d = c != 0 ? std::abs(c) * 0.1 : 1.0;
    return {c - d, c + d};
  }
  return {lo, hi};
}

Range explicit_range(const std::pair<double, double>& r, const char* what) {
  if (!std::isfinite(r.first) || !std::isfinite(r.second))
    throw std::invalid_argument(std::string("plot: non-finite ") + what);
  return widen_degenerate(r.first, r.second);
}

// The padded extent of the finite values, or [0, 1] for none.
Range auto_range(const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(lo <= hi)) return {0, 1};
  const Range r = widen_degenerate(lo, hi);
  if (r.lo != lo || r.hi != hi) return r;
  const double pad = 0.05 * (hi - lo);
  return {lo - pad, hi + pad};
}

// Nice ticks of r lying inside r (to a hair).
std::vector<double> ticks_inside(Range r, int max_ticks, double* step) {
  const Ticks t = nice_ticks(r.lo, r.hi, max_ticks);
  *step = t.step;
  std::vector<double> out;
  const double eps = (r.hi - r.lo) * 1e-9;
  for (double v : t.values)
    if (v >= r.lo - eps && v <= r.hi + eps) out.push_back(v);
  return out;
}

// One legend row: a sample (line and/or marker, or a band swatch) and a label.
struct LegendEntry {
  std::string label;
  cv::Scalar colour;
  Marker marker = Marker::kNone;
  bool line = false, filled = true, band = false, bar = false;
  int marker_size = 5, line_width = 2;
};

constexpr int kSampleWidth = 30;

cv::Size legend_size(const std::vector<LegendEntry>& entries, const Style& st) {
  if (entries.empty()) return {0, 0};
  int w = 0, row = 0;
  for (const auto& e : entries) {
    const cv::Size t = text_size(e.label, st.legend);
    w = std::max(w, t.width);
    row = std::max({row, t.height, 2 * e.marker_size + 2});
  }
  row += st.pad / 2;
  const int sample = static_cast<int>(std::lround(kSampleWidth * st.s));
  return {st.pad + sample + st.pad / 2 + w + st.pad,
          st.pad / 2 + static_cast<int>(entries.size()) * row + st.pad / 2};
}

void draw_marker(cv::Mat& img, cv::Point2d c, Marker m, int size, const cv::Scalar& colour,
                 bool filled, int line_width) {
  const double r = size;
  auto poly = [&](std::vector<cv::Point2d> pts) {
    std::vector<cv::Point> p;
    for (const auto& q : pts) p.push_back(fixed_pt(c + q));
    if (filled)
      cv::fillConvexPoly(img, p, colour, cv::LINE_AA, kShift);
    else
      cv::polylines(img, p, true, colour, std::max(1, line_width - 1), cv::LINE_AA, kShift);
  };
  auto stroke = [&](cv::Point2d a, cv::Point2d b) {
    cv::line(img, fixed_pt(c + a), fixed_pt(c + b), colour, line_width, cv::LINE_AA, kShift);
  };
  const double d = r * 0.75;  // diagonal strokes as long as the straight ones look
  switch (m) {
    case Marker::kNone:
      break;
    case Marker::kSquare:
      poly({{-r * 0.85, -r * 0.85},
            {r * 0.85, -r * 0.85},
            {r * 0.85, r * 0.85},
            {-r * 0.85, r * 0.85}});
      break;
    case Marker::kCircle:
      cv::circle(img, fixed_pt(c), static_cast<int>(std::lround(r * kOne)), colour,
                 filled ? cv::FILLED : std::max(1, line_width - 1), cv::LINE_AA, kShift);
      break;
    case Marker::kDiamond:
      poly({{0, -r * 1.15}, {r * 1.15, 0}, {0, r * 1.15}, {-r * 1.15, 0}});
      break;
    case Marker::kTriangle:
      poly({{0, -r * 1.1}, {r * 1.05, r * 0.75}, {-r * 1.05, r * 0.75}});
      break;
    case Marker::kPlus:
      stroke({-r, 0}, {r, 0});
      stroke({0, -r}, {0, r});
      break;
    case Marker::kCross:
      stroke({-d, -d}, {d, d});
      stroke({-d, d}, {d, -d});
      break;
    case Marker::kStar:
      stroke({-r, 0}, {r, 0});
      stroke({0, -r}, {0, r});
      stroke({-d, -d}, {d, d});
      stroke({-d, d}, {d, -d});
      break;
  }
}

void draw_legend(cv::Mat& img, const std::vector<LegendEntry>& entries, cv::Point origin,
                 const Style& st) {
  const cv::Size size = legend_size(entries, st);
  if (size.width == 0) return;
  const cv::Rect box(origin, size);
  cv::rectangle(img, box, kBackground, cv::FILLED);
  cv::rectangle(img, box, cv::Scalar(170, 170, 170), 1);
  const int row = (size.height - st.pad) / static_cast<int>(entries.size());
  const int sample = static_cast<int>(std::lround(kSampleWidth * st.s));
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double cy = origin.y + st.pad / 2.0 + (static_cast<double>(i) + 0.5) * row;
    const double x0 = origin.x + st.pad, x1 = x0 + sample;
    if (e.band || e.bar) {
      const int h = e.bar ? row - st.pad / 2 : row - 2;
      const cv::Rect swatch(static_cast<int>(x0), static_cast<int>(std::lround(cy - h / 2.0)),
                            sample, h);
      cv::rectangle(img, swatch, e.colour, cv::FILLED);
      if (e.band) cv::rectangle(img, swatch, cv::Scalar(200, 200, 200), 1);
    }
    if (e.line)
      cv::line(img, fixed_pt({x0, cy}), fixed_pt({x1, cy}), e.colour, e.line_width, cv::LINE_AA,
               kShift);
    draw_marker(img, {(x0 + x1) / 2, cy}, e.marker, e.marker_size, e.colour, e.filled,
                e.line_width);
    put_text(img, e.label, {x1 + st.pad / 2.0, cy}, st.legend, kAxisColour, HAlign::kLeft,
             VAlign::kMiddle);
  }
}

// What the frame around the plot needs to know.
struct FrameSpec {
  std::string title, x_label, y_label;
  Range x, y;
  bool numeric_x = true;   // false: categorical (bar groups), x_ticks left empty
  int category_lines = 1;  // lines of category labels under the x axis
  bool y_inverted = false;
  cv::Size legend;  // zero: none
  LegendPosition legend_position = LegendPosition::kRight;
};

Axes layout_frame(const FrameSpec& f, int width, int height, const Style& st) {
  if (width < kMinWidth || height < kMinHeight)
    throw std::invalid_argument("plot: image smaller than 160 x 120");
  const int tick_h = text_size("0123456789.-", st.tick).height;
  const int label_h = text_size("Xy", st.label).height;
  const int title_h = text_size("Xy", st.title).height;

  const int top = st.pad + (f.title.empty() ? st.pad / 2 : title_h + st.pad);
  const int lines = f.numeric_x ? 1 : std::max(1, f.category_lines);
  const int bottom_margin = st.tick_len + st.pad / 2 + lines * tick_h + (lines - 1) * (st.pad / 3) +
                            (f.x_label.empty() ? 0 : st.pad + label_h) + st.pad;
  const int plot_h = height - top - bottom_margin;

  Axes a;
  a.x_lo = f.x.lo, a.x_hi = f.x.hi, a.y_lo = f.y.lo, a.y_hi = f.y.hi;
  a.y_inverted = f.y_inverted;
  a.y_ticks = ticks_inside(f.y, std::clamp(plot_h / static_cast<int>(55 * st.s), 3, 9), &a.y_step);
  int y_label_w = 0;
  for (double v : a.y_ticks)
    y_label_w = std::max(y_label_w, text_size(format_tick(v, a.y_step), st.tick).width);
  const int left =
      st.pad + (f.y_label.empty() ? 0 : label_h + st.pad) + y_label_w + st.pad / 2 + st.tick_len;

  const bool legend_right = f.legend.width > 0 && f.legend_position == LegendPosition::kRight;
  int right_margin = legend_right ? f.legend.width + 2 * st.pad : 2 * st.pad;
  if (f.numeric_x) {
    // Room for half the widest x tick label past the frame: a guess from the range's ends.
    const Ticks t = nice_ticks(f.x.lo, f.x.hi, 11);
    const int w = std::max(text_size(format_tick(t.values.front(), t.step), st.tick).width,
                           text_size(format_tick(t.values.back(), t.step), st.tick).width);
    if (!legend_right) right_margin = std::max(right_margin, w / 2 + st.pad);
  }
  const int plot_w = width - left - right_margin;
  if (plot_w < 20 || plot_h < 20)
    throw std::invalid_argument("plot: no room left for the plot (labels or legend too large)");
  if (f.numeric_x)
    a.x_ticks =
        ticks_inside(f.x, std::clamp(plot_w / static_cast<int>(80 * st.s), 3, 11), &a.x_step);
  a.left = left;
  a.top = top;
  a.right = left + plot_w - 1;
  a.bottom = top + plot_h - 1;
  return a;
}

cv::Rect plot_rect(const Axes& a) {
  return {static_cast<int>(a.left), static_cast<int>(a.top), static_cast<int>(a.right - a.left) + 1,
          static_cast<int>(a.bottom - a.top) + 1};
}

void draw_grid(cv::Mat& img, const Axes& a, bool vertical) {
  const cv::Rect r = plot_rect(a);
  for (double v : a.y_ticks) {
    const int y = static_cast<int>(std::lround(a.py(v)));
    cv::line(img, {r.x, y}, {r.x + r.width - 1, y}, kGridColour, 1);
  }
  if (!vertical) return;
  for (double v : a.x_ticks) {
    const int x = static_cast<int>(std::lround(a.px(v)));
    cv::line(img, {x, r.y}, {x, r.y + r.height - 1}, kGridColour, 1);
  }
}

// Frame, ticks, tick labels, axis labels and title.
void draw_frame(cv::Mat& img, const Axes& a, const FrameSpec& f, const Style& st) {
  const cv::Rect r = plot_rect(a);
  cv::rectangle(img, r, kAxisColour, 1);
  const int bottom = r.y + r.height - 1;
  for (double v : a.y_ticks) {
    const int y = static_cast<int>(std::lround(a.py(v)));
    cv::line(img, {r.x - st.tick_len, y}, {r.x, y}, kAxisColour, 1);
    put_text(img, format_tick(v, a.y_step), {r.x - st.tick_len - st.pad / 2.0, double(y)}, st.tick,
             kAxisColour, HAlign::kRight, VAlign::kMiddle);
  }
  for (double v : a.x_ticks) {
    const int x = static_cast<int>(std::lround(a.px(v)));
    cv::line(img, {x, bottom}, {x, bottom + st.tick_len}, kAxisColour, 1);
    put_text(img, format_tick(v, a.x_step), {double(x), double(bottom + st.tick_len + st.pad / 2)},
             st.tick, kAxisColour, HAlign::kCentre, VAlign::kTop);
  }
  const int tick_h = text_size("0123456789.-", st.tick).height;
  const int lines = f.numeric_x ? 1 : std::max(1, f.category_lines);
  if (!f.x_label.empty()) {
    const double y =
        bottom + st.tick_len + st.pad / 2 + lines * tick_h + (lines - 1) * (st.pad / 3) + st.pad;
    put_text(img, f.x_label, {r.x + r.width / 2.0, y}, st.label, kAxisColour, HAlign::kCentre,
             VAlign::kTop);
  }
  if (!f.y_label.empty()) {
    const int label_h = text_size("Xy", st.label).height;
    put_text_vertical(img, f.y_label, {st.pad + label_h / 2.0, r.y + r.height / 2.0}, st.label,
                      kAxisColour);
  }
  if (!f.title.empty())
    put_text(img, f.title, {img.cols / 2.0, double(st.pad)}, st.title, cv::Scalar(20, 20, 20),
             HAlign::kCentre, VAlign::kTop);
}

cv::Point legend_origin(const Axes& a, cv::Size legend, const FrameSpec& f, const Style& st) {
  if (f.legend_position == LegendPosition::kInsideTopRight)
    return {static_cast<int>(a.right) - st.pad - legend.width, static_cast<int>(a.top) + st.pad};
  return {static_cast<int>(a.right) + st.pad, static_cast<int>(a.top)};
}

cv::Scalar series_colour(const Chart& chart, std::size_t i) {
  return chart.series[i].colour.value_or(palette(static_cast<int>(i)));
}

std::vector<LegendEntry> chart_legend(const Chart& chart) {
  std::vector<LegendEntry> entries;
  if (chart.legend == LegendPosition::kNone) return entries;
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const Series& s = chart.series[i];
    if (s.label.empty()) continue;
    LegendEntry e;
    e.label = s.label;
    e.colour = series_colour(chart, i);
    e.marker = s.marker;
    e.line = s.line;
    e.filled = s.filled;
    e.marker_size = s.marker_size;
    e.line_width = s.line_width;
    entries.push_back(e);
  }
  if (!chart.shaded_label.empty() && !chart.shaded_x.empty()) {
    LegendEntry e;
    e.label = chart.shaded_label;
    e.colour = kBandColour;
    e.band = true;
    entries.push_back(e);
  }
  return entries;
}

FrameSpec chart_frame(const Chart& chart, const Style& st) {
  std::vector<double> xs, ys;
  for (const Series& s : chart.series) {
    if (s.x.size() != s.y.size())
      throw std::invalid_argument("plot: series '" + s.label + "' has x and y of unequal length");
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
        xs.push_back(s.x[i]), ys.push_back(s.y[i]);
  }
  for (const auto& [x0, x1] : chart.shaded_x) xs.push_back(x0), xs.push_back(x1);
  FrameSpec f;
  f.title = chart.title;
  f.x_label = chart.x_label;
  f.y_label = chart.y_label;
  f.x = chart.x_range ? explicit_range(*chart.x_range, "x range") : auto_range(xs);
  f.y = chart.y_range ? explicit_range(*chart.y_range, "y range") : auto_range(ys);
  f.y_inverted = chart.y_inverted;
  f.legend = legend_size(chart_legend(chart), st);
  f.legend_position = chart.legend;
  return f;
}

}  // namespace

cv::Scalar palette(int i) {
  static constexpr int kTab10[10][3] = {
      {31, 119, 180}, {255, 127, 14},  {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
      {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};  // RGB
  const int k = std::max(i, 0) % 10;
  return {double(kTab10[k][2]), double(kTab10[k][1]), double(kTab10[k][0])};
}

Ticks nice_ticks(double lo, double hi, int max_ticks) {
  if (!std::isfinite(lo) || !std::isfinite(hi))
    throw std::invalid_argument("nice_ticks: non-finite bounds");
  // Two ticks cannot cover a range with 0 strictly inside; three always can.
  if (max_ticks < 3) throw std::invalid_argument("nice_ticks: max_ticks < 3");
  const Range r = widen_degenerate(lo, hi);
  const double span = r.hi - r.lo;
  // Start one decade below the raw step and take the first 1-2-5 step that fits; it comes within
  // about two decades (a step >= max(|lo|, |hi|) gives at most 3 ticks).
  const int e0 = static_cast<int>(std::floor(std::log10(span / (max_ticks - 1)))) - 1;
  for (int e = e0; e < e0 + 400; ++e) {
    for (const double m : {1.0, 2.0, 5.0}) {
      const double step = m * std::pow(10.0, e);
      // Slack of 1e-9 of the span, so that a bound that is a multiple of step in decimal (0.3 for
      // step 0.1) counts as on a tick despite binary rounding.
      const double slack = 1e-9 * span / step;
      const double first = std::floor(r.lo / step + slack);
      const double last = std::ceil(r.hi / step - slack);
      if (last - first + 1 <= max_ticks) {
        Ticks t;
        t.step = step;
        for (double k = first; k <= last; ++k) t.values.push_back(k * step);
        return t;
      }
    }
  }
  throw std::logic_error("nice_ticks: no step found");
}

Axes chart_axes(const Chart& chart, int width_px, int height_px) {
  const Style st = style_for(width_px, height_px);
  return layout_frame(chart_frame(chart, st), width_px, height_px, st);
}

cv::Mat draw_chart(const Chart& chart, int width_px, int height_px) {
  const Style st = style_for(width_px, height_px);
  const FrameSpec f = chart_frame(chart, st);
  const Axes a = layout_frame(f, width_px, height_px, st);
  cv::Mat img(height_px, width_px, CV_8UC3, kBackground);
  const cv::Rect pr = plot_rect(a);
  cv::Mat plot = img(pr);  // drawing here clips to the frame
  const cv::Point2d offset(-a.left, -a.top);

  for (const auto& [x0, x1] : chart.shaded_x) {
    if (!std::isfinite(x0) || !std::isfinite(x1)) continue;
    double p0 = a.px(std::min(x0, x1)), p1 = a.px(std::max(x0, x1));
    // Whole pixels whose centres lie within the band.
    const int c0 = std::max(0, static_cast<int>(std::ceil(p0 - a.left - 1e-9)));
    const int c1 = std::min(pr.width - 1, static_cast<int>(std::floor(p1 - a.left + 1e-9)));
    if (c1 >= c0)
      cv::rectangle(plot, cv::Rect(c0, 0, c1 - c0 + 1, pr.height), kBandColour, cv::FILLED);
  }
  if (chart.grid) draw_grid(img, a, true);

  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const Series& s = chart.series[i];
    const cv::Scalar colour = series_colour(chart, i);
    auto finite = [&](std::size_t k) { return std::isfinite(s.x[k]) && std::isfinite(s.y[k]); };
    if (s.line) {
      const cv::Size2l clip_box(static_cast<std::int64_t>((pr.width + 200) * kOne),
                                static_cast<std::int64_t>((pr.height + 200) * kOne));
      const cv::Point2l margin(static_cast<std::int64_t>(100 * kOne),
                               static_cast<std::int64_t>(100 * kOne));
      for (std::size_t k = 1; k < s.x.size(); ++k) {
        if (!finite(k - 1) || !finite(k)) continue;
        const cv::Point2d p = a.to_pixel(s.x[k - 1], s.y[k - 1]) + offset;
        const cv::Point2d q = a.to_pixel(s.x[k], s.y[k]) + offset;
        cv::Point2l lp(fixed(p.x), fixed(p.y)), lq(fixed(q.x), fixed(q.y));
        lp += margin, lq += margin;
        if (!cv::clipLine(clip_box, lp, lq)) continue;
        lp -= margin, lq -= margin;
        cv::line(plot, cv::Point(static_cast<int>(lp.x), static_cast<int>(lp.y)),
                 cv::Point(static_cast<int>(lq.x), static_cast<int>(lq.y)), colour, s.line_width,
                 cv::LINE_AA, kShift);
      }
    }
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!finite(k)) continue;
      const cv::Point2d p = a.to_pixel(s.x[k], s.y[k]) + offset;
      const double reach = 2.0 * s.marker_size + s.line_width;
      if (p.x < -reach || p.y < -reach || p.x > pr.width + reach || p.y > pr.height + reach)
        continue;
      draw_marker(plot, p, s.marker, s.marker_size, colour, s.filled, s.line_width);
    }
  }

  draw_frame(img, a, f, st);
  const std::vector<LegendEntry> legend = chart_legend(chart);
  if (!legend.empty()) draw_legend(img, legend, legend_origin(a, f.legend, f, st), st);
  return img;
}

std::vector<std::uint8_t> render_chart_png(const Chart& chart, int width_px, int height_px) {
  return encode_png(draw_chart(chart, width_px, height_px));
}

namespace {

std::vector<LegendEntry> bar_legend(const BarChart& chart, std::size_t positions) {
  std::vector<LegendEntry> entries;
  if (chart.legend == LegendPosition::kNone) return entries;
  for (std::size_t i = 0; i < chart.bar_names.size() && i < std::max<std::size_t>(positions, 1);
       ++i) {
    if (chart.bar_names[i].empty()) continue;
    LegendEntry e;
    e.label = chart.bar_names[i];
    e.colour = i < chart.colours.size() ? chart.colours[i] : palette(static_cast<int>(i));
    e.marker = Marker::kNone;
    e.bar = true;
    entries.push_back(e);
  }
  return entries;
}

std::size_t bar_positions(const BarChart& chart) {
  std::size_t n = 0;
  for (const BarGroup& g : chart.groups) n = std::max(n, g.values.size());
  return n;
}

FrameSpec bar_frame(const BarChart& chart, const Style& st) {
  std::vector<double> ys{0.0};
  double lo = 0, hi = 0;
  int lines = 1;
  for (const BarGroup& g : chart.groups) {
    const std::size_t n = g.values.size();
    if ((!g.err_low.empty() && g.err_low.size() != n) ||
        (!g.err_high.empty() && g.err_high.size() != n))
      throw std::invalid_argument("plot: bar group '" + g.label +
                                  "' has error bars of the wrong length");
    lines = std::max(lines, static_cast<int>(split_lines(g.label).size()));
    for (std::size_t i = 0; i < n; ++i) {
      const double v = g.values[i];
      if (!std::isfinite(v)) continue;
      double top = v, bot = v;
      if (!g.err_high.empty() && std::isfinite(g.err_high[i])) top = v + std::abs(g.err_high[i]);
      if (!g.err_low.empty() && std::isfinite(g.err_low[i])) bot = v - std::abs(g.err_low[i]);
      lo = std::min({lo, bot, top}), hi = std::max({hi, top, bot});
    }
  }
  FrameSpec f;
  f.title = chart.title;
  f.x_label = chart.x_label;
  f.y_label = chart.y_label;
  f.numeric_x = false;
  f.category_lines = lines;
  f.x = {-0.5, std::max<double>(1, static_cast<double>(chart.groups.size())) - 0.5};
  if (chart.y_range) {
    f.y = explicit_range(*chart.y_range, "y range");
  } else {
    // Bars grow from 0; headroom above (below) the extremes for the value labels.
    const double head = chart.value_decimals >= 0 ? 0.12 : 0.05;
    const Range r = widen_degenerate(lo, hi);
    const double span = r.hi - r.lo;
    f.y = {lo < 0 ? r.lo - head * span : r.lo, hi > 0 ? r.hi + head * span : r.hi};
    if (lo == 0 && hi == 0) f.y = {0, 1};
  }
  f.legend = legend_size(bar_legend(chart, bar_positions(chart)), st);
  f.legend_position = chart.legend;
  return f;
}

}  // namespace

BarLayout bar_chart_layout(const BarChart& chart, int width_px, int height_px) {
  const Style st = style_for(width_px, height_px);
  BarLayout out;
  out.axes = layout_frame(bar_frame(chart, st), width_px, height_px, st);
  const Axes& a = out.axes;
  const cv::Rect pr = plot_rect(a);
  const double group_w = a.px(1) - a.px(0);
  const double base = std::clamp(a.py(0), a.top, a.bottom);
  for (std::size_t g = 0; g < chart.groups.size(); ++g) {
    const BarGroup& grp = chart.groups[g];
    const std::size_t n = grp.values.size();
    std::vector<cv::Rect> rects(n);
    const double bar_w = n ? group_w * 0.8 / static_cast<double>(n) : 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double v = grp.values[i];
      if (!std::isfinite(v)) continue;
      const double x0 =
          a.px(static_cast<double>(g)) - group_w * 0.4 + static_cast<double>(i) * bar_w;
      const double vy = std::clamp(a.py(v), a.top, a.bottom);
      const int c0 = static_cast<int>(std::lround(x0));
      const int c1 = static_cast<int>(std::lround(x0 + bar_w)) - 1;
      const int r0 = static_cast<int>(std::lround(std::min(vy, base)));
      const int r1 = static_cast<int>(std::lround(std::max(vy, base)));
      if (c1 < c0) continue;
      rects[i] = cv::Rect(c0, r0, c1 - c0 + 1, r1 - r0 + 1) & pr;
    }
    out.bars.push_back(std::move(rects));
  }
  return out;
}

cv::Mat draw_bar_chart(const BarChart& chart, int width_px, int height_px) {
  const Style st = style_for(width_px, height_px);
  const FrameSpec f = bar_frame(chart, st);
  const BarLayout layout = bar_chart_layout(chart, width_px, height_px);
  const Axes& a = layout.axes;
  cv::Mat img(height_px, width_px, CV_8UC3, kBackground);
  if (chart.grid) draw_grid(img, a, false);
  const cv::Rect pr = plot_rect(a);
  cv::Mat plot = img(pr);
  const cv::Point2d offset(-a.left, -a.top);
  const double group_w = a.px(1) - a.px(0);

  for (std::size_t g = 0; g < chart.groups.size(); ++g) {
    const BarGroup& grp = chart.groups[g];
    for (std::size_t i = 0; i < grp.values.size(); ++i) {
      const cv::Rect& r = layout.bars[g][i];
      if (r.empty()) continue;
      const cv::Scalar colour =
          i < chart.colours.size() ? chart.colours[i] : palette(static_cast<int>(i));
      cv::rectangle(img, r, colour, cv::FILLED);
    }
  }
  // Error bars and value labels above the bars.
  for (std::size_t g = 0; g < chart.groups.size(); ++g) {
    const BarGroup& grp = chart.groups[g];
    const std::size_t n = grp.values.size();
    const double bar_w = n ? group_w * 0.8 / static_cast<double>(n) : 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double v = grp.values[i];
      if (!std::isfinite(v)) continue;
      const double cx =
          a.px(static_cast<double>(g)) - group_w * 0.4 + (static_cast<double>(i) + 0.5) * bar_w;
      double top = v, bot = v;
      if (!grp.err_high.empty() && std::isfinite(grp.err_high[i]))
        top = v + std::abs(grp.err_high[i]);
      if (!grp.err_low.empty() && std::isfinite(grp.err_low[i])) bot = v - std::abs(grp.err_low[i]);
      if (top != bot) {
        const double cap = std::min(bar_w * 0.25, 8 * st.s);
        const cv::Point2d pt = cv::Point2d(cx, a.py(top)) + offset;
        const cv::Point2d pb = cv::Point2d(cx, a.py(bot)) + offset;
        const int w = std::max(1, static_cast<int>(std::lround(1.5 * st.s)));
        cv::line(plot, fixed_pt(pt), fixed_pt(pb), kErrorBarColour, w, cv::LINE_AA, kShift);
        for (const cv::Point2d& e : {pt, pb})
          cv::line(plot, fixed_pt(e - cv::Point2d(cap, 0)), fixed_pt(e + cv::Point2d(cap, 0)),
                   kErrorBarColour, w, cv::LINE_AA, kShift);
      }
      if (chart.value_decimals >= 0) {
        const double scale = st.tick * 0.9;
        const std::string text = format_value(v, chart.value_decimals);
        if (v >= 0)
          put_text(img, text, {cx, a.py(std::max(top, v)) - st.pad / 3.0}, scale, kAxisColour,
                   HAlign::kCentre, VAlign::kBottom);
        else
          put_text(img, text, {cx, a.py(std::min(bot, v)) + st.pad / 3.0}, scale, kAxisColour,
                   HAlign::kCentre, VAlign::kTop);
      }
    }
  }
  // A baseline at 0 when 0 is inside the frame.
  const double base = a.py(0);
  if (base > a.top && base < a.bottom) {
    const int y = static_cast<int>(std::lround(base));
    cv::line(img, {pr.x, y}, {pr.x + pr.width - 1, y}, kAxisColour, 1);
  }
  draw_frame(img, a, f, st);
  // Group labels, centred under each group.
  const int tick_h = text_size("0123456789.-", st.tick).height;
  for (std::size_t g = 0; g < chart.groups.size(); ++g) {
    const std::vector<std::string> lines = split_lines(chart.groups[g].label);
    double scale = st.tick;
    for (const std::string& l : lines)
      while (scale > 0.3 && text_size(l, scale).width > group_w * 0.98) scale *= 0.9;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const double y =
          a.bottom + st.tick_len + st.pad / 2.0 + static_cast<double>(k) * (tick_h + st.pad / 3);
      put_text(img, lines[k], {a.px(static_cast<double>(g)), y}, scale, kAxisColour,
               HAlign::kCentre, VAlign::kTop);
    }
  }
  const std::vector<LegendEntry> legend = bar_legend(chart, bar_positions(chart));
  if (!legend.empty()) draw_legend(img, legend, legend_origin(a, f.legend, f, st), st);
  return img;
}

std::vector<std::uint8_t> render_bar_chart_png(const BarChart& chart, int width_px, int height_px) {
  return encode_png(draw_bar_chart(chart, width_px, height_px));
}

cv::Mat compose_grid(const std::vector<cv::Mat>& panels, int columns, const std::string& title) {
  if (panels.empty()) throw std::invalid_argument("compose_grid: no panels");
  if (columns < 1) throw std::invalid_argument("compose_grid: columns < 1");
  int cw = 0, ch = 0;
  for (const cv::Mat& p : panels) {
    if (p.type() != CV_8UC3) throw std::invalid_argument("compose_grid: a panel is not CV_8UC3");
    cw = std::max(cw, p.cols), ch = std::max(ch, p.rows);
  }
  const int n = static_cast<int>(panels.size());
  const int cols = std::min(columns, n);
  const int rows = (n + cols - 1) / cols;
  const Style st = style_for(cw * cols, std::max(ch, 600));
  const int title_h = title.empty() ? 0 : text_size(title, st.title * 1.1).height + 2 * st.pad;
  cv::Mat out(title_h + rows * ch, cols * cw, CV_8UC3, kBackground);
  if (!title.empty())
    put_text(out, title, {out.cols / 2.0, double(st.pad)}, st.title * 1.1, cv::Scalar(20, 20, 20),
             HAlign::kCentre, VAlign::kTop);
  for (int k = 0; k < n; ++k) {
    const cv::Mat& p = panels[k];
    const int x = (k % cols) * cw + (cw - p.cols) / 2;
    const int y = title_h + (k / cols) * ch + (ch - p.rows) / 2;
    p.copyTo(out(cv::Rect(x, y, p.cols, p.rows)));
  }
  return out;
}

std::vector<std::uint8_t> render_grid_png(const std::vector<Chart>& charts, int columns,
                                          int panel_width_px, int panel_height_px,
                                          const std::string& title) {
  std::vector<cv::Mat> panels;
  for (const Chart& c : charts) panels.push_back(draw_chart(c, panel_width_px, panel_height_px));
  return encode_png(compose_grid(panels, columns, title));
}

}  // namespace sm7::app::plot
