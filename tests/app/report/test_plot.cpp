// The PNG chart library: nice ticks, the data-to-pixel mapping checked on decoded images, shaded
// bands, NaN gaps, degenerate ranges, determinism, bar counts and grids.
//
// Set SM7_PLOT_SAMPLES_DIR to a folder to also write one sample of each chart kind there.
#include "app/report/plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace sm7::app::plot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

cv::Mat decode(const std::vector<std::uint8_t>& png) {
  cv::Mat img = cv::imdecode(png, cv::IMREAD_COLOR);
  EXPECT_FALSE(img.empty());
  return img;
}

cv::Vec3b bgr(const cv::Scalar& s) {
  return {static_cast<std::uint8_t>(s[0]), static_cast<std::uint8_t>(s[1]),
          static_cast<std::uint8_t>(s[2])};
}

// ---------------------------------------------------------------------------------------------
// Nice ticks

// The independent check: every 1-2-5 step from 1e-12 to 1e12, ascending, listed by hand rather
// than by the library's decade loop; the expected step is the first whose covering tick count
// fits. Counts are taken in long double with the documented slack (a bound within 1e-9 of the span
// of a multiple counts as on it) so only genuinely different choices disagree.
double expected_step(double lo, double hi, int max_ticks) {
  for (int e = -12; e <= 12; ++e) {
    for (const long double m : {1.0L, 2.0L, 5.0L}) {
      const long double step = m * std::pow(10.0L, e);
      const long double slack = 1e-9L * (hi - lo) / step;
      const long double first = std::floor(lo / step + slack);
      const long double last = std::ceil(hi / step - slack);
      if (last - first + 1 <= max_ticks) return static_cast<double>(step);
    }
  }
  return kNaN;
}

void expect_nice(double lo, double hi, int max_ticks) {
  SCOPED_TRACE(testing::Message() << "lo=" << lo << " hi=" << hi << " max=" << max_ticks);
  const Ticks t = nice_ticks(lo, hi, max_ticks);
  ASSERT_GE(t.values.size(), 2u);
  EXPECT_LE(static_cast<int>(t.values.size()), max_ticks);
  // 1-2-5: the mantissa of the step is 1, 2 or 5 (to rounding of pow).
  const double mant = t.step / std::pow(10.0, std::floor(std::log10(t.step) + 1e-12));
  EXPECT_TRUE(std::abs(mant - 1) < 1e-9 || std::abs(mant - 2) < 1e-9 || std::abs(mant - 5) < 1e-9)
      << "step " << t.step;
  EXPECT_NEAR(t.step, expected_step(lo, hi, max_ticks), t.step * 1e-12);
  // Cover, tightly: first <= lo < first + step, last - step < hi <= last (slack 1e-9 span).
  const double slack = (hi - lo) * 1e-9;
  EXPECT_LE(t.values.front(), lo + slack);
  EXPECT_GT(t.values.front(), lo - t.step + slack);
  EXPECT_GE(t.values.back(), hi - slack);
  EXPECT_LT(t.values.back(), hi + t.step - slack);
  // Multiples of step, evenly spaced.
  for (std::size_t i = 0; i < t.values.size(); ++i) {
    const double k = t.values[i] / t.step;
    EXPECT_NEAR(k, std::round(k), 1e-6);
    if (i > 0) {
      EXPECT_NEAR(t.values[i] - t.values[i - 1], t.step, t.step * 1e-9);
    }
  }
}

TEST(NiceTicks, KnownCases) {
  const Ticks a = nice_ticks(0, 20, 5);
  EXPECT_DOUBLE_EQ(a.step, 5);
  EXPECT_EQ(a.values, (std::vector<double>{0, 5, 10, 15, 20}));
  const Ticks b = nice_ticks(0, 1, 11);
  EXPECT_NEAR(b.step, 0.1, 1e-15);
  EXPECT_EQ(b.values.size(), 11u);
  const Ticks c = nice_ticks(-3.2, 7.9, 6);  // step 2 would need -4..8 = 7 ticks
  EXPECT_DOUBLE_EQ(c.step, 5);
  EXPECT_EQ(c.values, (std::vector<double>{-5, 0, 5, 10}));
  const Ticks d = nice_ticks(10, 0, 6);  // swapped
  EXPECT_DOUBLE_EQ(d.step, 2);
  EXPECT_EQ(d.values.front(), 0);
  EXPECT_EQ(d.values.back(), 10);
}

TEST(NiceTicks, RandomRangesMatchTheIndependentCheck) {
  std::mt19937_64 rng(20240607);
  std::uniform_real_distribution<double> decade(-6, 6), unit(-1, 1), width(0.001, 1);
  for (int i = 0; i < 3000; ++i) {
    const double scale = std::pow(10.0, decade(rng));
    const double lo = unit(rng) * scale * 3;
    const double hi = lo + width(rng) * scale;
    expect_nice(lo, hi, 3 + static_cast<int>(rng() % 10));
  }
  // Pixel-like ranges and the step axis.
  expect_nice(0, 20, 11);
  expect_nice(-1, 21, 11);
  expect_nice(312.4, 347.9, 9);
  expect_nice(-243.686, 512.949, 7);
}

TEST(NiceTicks, DegenerateAndInvalid) {
  for (const double v : {5.0, 0.0, -1e-9, 1e9}) {
    SCOPED_TRACE(v);
    const Ticks t = nice_ticks(v, v, 8);
    ASSERT_GE(t.values.size(), 2u);
    EXPECT_LE(t.values.front(), v);
    EXPECT_GE(t.values.back(), v);
    EXPECT_LT(t.values.front(), t.values.back());
  }
  EXPECT_THROW(nice_ticks(kNaN, 1, 8), std::invalid_argument);
  EXPECT_THROW(nice_ticks(0, std::numeric_limits<double>::infinity(), 8), std::invalid_argument);
  EXPECT_THROW(nice_ticks(0, 1, 2), std::invalid_argument);  // fewer than 3: rejected
}

// ---------------------------------------------------------------------------------------------
// Line/scatter charts

// Pure red and pure blue markers: no other element of a chart has R = 255 with G = B < 250 (or
// B = 255 with G = R), and anti-aliased edges blend them only with white (grid off).
const cv::Scalar kRed{0, 0, 255}, kBlue{255, 0, 0};

// Centroid of the pixels of one saturated primary, weighted by how much of the colour each holds
// (255 - the two other channels' mean), so anti-aliased edges count by their coverage.
// channel: 2 for red, 0 for blue. Only pixels within `roi` are considered.
cv::Point2d centroid_of(const cv::Mat& img, int channel, cv::Rect roi, double* weight = nullptr) {
  double sw = 0, sx = 0, sy = 0;
  roi &= cv::Rect(0, 0, img.cols, img.rows);
  const int o1 = (channel + 1) % 3, o2 = (channel + 2) % 3;
  for (int y = roi.y; y < roi.y + roi.height; ++y)
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (p[channel] < 250 || std::abs(p[o1] - p[o2]) > 2 || p[o1] >= 250) continue;
      const double w = 255.0 - (p[o1] + p[o2]) / 2.0;
      sw += w, sx += w * x, sy += w * y;
    }
  if (weight) *weight = sw;
  return sw > 0 ? cv::Point2d(sx / sw, sy / sw) : cv::Point2d(kNaN, kNaN);
}

Series marker_at(double x, double y, cv::Scalar colour, Marker m = Marker::kSquare) {
  Series s;
  s.x = {x};
  s.y = {y};
  s.marker = m;
  s.colour = colour;
  return s;
}

TEST(Chart, MarkersLandWhereTheMappingSays) {
  // Tolerance 1.5 px: the marker is drawn at 1/16 px with anti-aliasing, so the weighted centroid
  // of a symmetric filled marker lies within a fraction of a pixel of its centre (0.1 px here).
  // 1.5 px catches a mis-scaled or inverted axis (tens of px) but not a one-pixel shift of the
  // frame; the frame-colour checks at the mapping's ends below catch that.
  for (const bool inverted : {false, true}) {
    for (const Marker m : {Marker::kSquare, Marker::kCircle, Marker::kDiamond}) {
      SCOPED_TRACE(testing::Message() << "inverted=" << inverted << " marker=" << int(m));
      Chart c;
      c.title = "mapping";
      c.x_label = "x";
      c.y_label = "y";
      c.grid = false;
      c.x_range = {{0, 10}};
      c.y_range = {{0, 100}};
      c.y_inverted = inverted;
      c.series = {marker_at(3.3, 71.7, kRed, m), marker_at(8.05, 12.4, kBlue, m)};
      c.series[0].label = "red";
      c.series[1].label = "blue";
      c.legend = LegendPosition::kNone;  // the legend would repeat the colours
      const Axes a = chart_axes(c, 900, 600);
      const cv::Mat img = decode(render_chart_png(c, 900, 600));
      ASSERT_EQ(img.cols, 900);
      ASSERT_EQ(img.rows, 600);
      const cv::Rect plot(static_cast<int>(a.left), static_cast<int>(a.top),
                          static_cast<int>(a.right - a.left) + 1,
                          static_cast<int>(a.bottom - a.top) + 1);
      for (const auto& [ch, x, y] : {std::tuple{2, 3.3, 71.7}, std::tuple{0, 8.05, 12.4}}) {
        const cv::Point2d want = a.to_pixel(x, y);
        double w = 0;
        const cv::Point2d got = centroid_of(img, ch, plot, &w);
        ASSERT_GT(w, 0);
        EXPECT_NEAR(got.x, want.x, 1.5);
        EXPECT_NEAR(got.y, want.y, 1.5);
      }
      // The mapping's ends are the drawn frame: its edges are axis-coloured.
      EXPECT_EQ(
          img.at<cv::Vec3b>(static_cast<int>((a.top + a.bottom) / 2), static_cast<int>(a.left)),
          bgr(kAxisColour));
      EXPECT_EQ(
          img.at<cv::Vec3b>(static_cast<int>(a.bottom), static_cast<int>((a.left + a.right) / 2)),
          bgr(kAxisColour));
      EXPECT_DOUBLE_EQ(a.px(0), a.left);
      EXPECT_DOUBLE_EQ(a.px(10), a.right);
      EXPECT_DOUBLE_EQ(a.py(0), inverted ? a.top : a.bottom);
      EXPECT_DOUBLE_EQ(a.py(100), inverted ? a.bottom : a.top);
    }
  }
}

TEST(Chart, TicksAreNiceAndInsideTheRange) {
  Chart c;
  c.series = {marker_at(0, 312.4, kRed), marker_at(20, 347.9, kRed)};
  c.x_range = {{-0.5, 20.5}};
  const Axes a = chart_axes(c, 900, 600);
  ASSERT_FALSE(a.x_ticks.empty());
  ASSERT_FALSE(a.y_ticks.empty());
  EXPECT_EQ(a.x_ticks.front(), 0);
  EXPECT_EQ(a.x_ticks.back(), 20);
  for (double t : a.y_ticks) {
    EXPECT_GE(t, a.y_lo);
    EXPECT_LE(t, a.y_hi);
  }
  // Auto y range: the data padded by 5 % each side.
  EXPECT_NEAR(a.y_lo, 312.4 - 0.05 * 35.5, 1e-9);
  EXPECT_NEAR(a.y_hi, 347.9 + 0.05 * 35.5, 1e-9);
}

TEST(Chart, ShadedBandsCoverTheirXPixels) {
  Chart c;
  c.grid = false;
  c.legend = LegendPosition::kNone;
  c.x_range = {{0, 20}};
  c.y_range = {{0, 1}};
  c.shaded_x = {{4, 7}, {13.5, 12.5}};  // the second one reversed on purpose
  const Axes a = chart_axes(c, 900, 600);
  const cv::Mat img = decode(render_chart_png(c, 900, 600));
  const int row = static_cast<int>((a.top + a.bottom) / 2);
  // A pixel is in a band when its centre is; pixels within 1 px of a band edge may go either way
  // (rounding of the edge), everything else must be exactly band-grey or exactly white.
  const std::vector<std::pair<double, double>> bands = {{a.px(4), a.px(7)},
                                                        {a.px(12.5), a.px(13.5)}};
  int band_pixels = 0;
  for (int x = static_cast<int>(a.left) + 1; x < static_cast<int>(a.right); ++x) {
    const cv::Vec3b p = img.at<cv::Vec3b>(row, x);
    bool inside = false, near_edge = false;
    for (const auto& [p0, p1] : bands) {
      inside |= x >= p0 + 1 && x <= p1 - 1;
      near_edge |= std::abs(x - p0) < 1 || std::abs(x - p1) < 1;
    }
    if (p == bgr(kBandColour)) ++band_pixels;
    if (near_edge) continue;
    EXPECT_EQ(p, inside ? bgr(kBandColour) : bgr(kBackground)) << "column " << x;
  }
  const double expected = (a.px(7) - a.px(4)) + (a.px(13.5) - a.px(12.5));
  EXPECT_NEAR(band_pixels, expected, 2.0);  // one pixel of rounding per band
  // The band spans the full plot height.
  const int col = static_cast<int>(std::lround(a.px(5.5)));
  EXPECT_EQ(img.at<cv::Vec3b>(static_cast<int>(a.top) + 1, col), bgr(kBandColour));
  EXPECT_EQ(img.at<cv::Vec3b>(static_cast<int>(a.bottom) - 1, col), bgr(kBandColour));
}

TEST(Chart, MissingPointsDrawNothingAndBreakTheLine) {
  Chart c;
  c.grid = false;
  c.legend = LegendPosition::kNone;
  c.x_range = {{-1, 3}};
  c.y_range = {{0, 2}};
  Series s;
  s.x = {0, 1, 2};
  s.y = {1, kNaN, 1};
  s.colour = kRed;
  s.line = true;  // a line 0 -> 2 would pass through (1, 1)
  c.series = {s};
  const Axes a = chart_axes(c, 900, 600);
  const cv::Mat img = decode(render_chart_png(c, 900, 600));
  const auto red_near = [&](double x, double y) {
    const cv::Point2d p = a.to_pixel(x, y);
    double w = 0;
    centroid_of(img, 2, cv::Rect(static_cast<int>(p.x) - 15, static_cast<int>(p.y) - 15, 31, 31),
                &w);
    return w;
  };
  EXPECT_GT(red_near(0, 1), 0);
  EXPECT_GT(red_near(2, 1), 0);
  EXPECT_EQ(red_near(1, 1), 0);
  EXPECT_EQ(red_near(0.5, 1), 0);

  // Infinite values, all-NaN and empty series: no crash, and the automatic range ignores them.
  Chart d;
  Series t;
  t.x = {0, 1, 2, 3, 4};
  t.y = {kNaN, 10, std::numeric_limits<double>::infinity(), 20, kNaN};
  t.line = true;
  Series all_nan;
  all_nan.x = {kNaN, kNaN};
  all_nan.y = {1, 2};
  d.series = {t, all_nan, Series{}};
  const Axes b = chart_axes(d, 900, 600);
  EXPECT_NEAR(b.x_lo, 1 - 0.1, 1e-9);
  EXPECT_NEAR(b.x_hi, 3 + 0.1, 1e-9);
  EXPECT_NEAR(b.y_lo, 10 - 0.5, 1e-9);
  EXPECT_NEAR(b.y_hi, 20 + 0.5, 1e-9);
  EXPECT_FALSE(decode(render_chart_png(d)).empty());
}

TEST(Chart, DegenerateRanges) {
  // All y equal: the range is widened around the value, which lands mid-height.
  Chart flat;
  Series s;
  s.x = {0, 1, 2, 3};
  s.y = {5, 5, 5, 5};
  s.line = true;
  flat.series = {s};
  const Axes a = chart_axes(flat, 900, 600);
  EXPECT_LT(a.y_lo, 5);
  EXPECT_GT(a.y_hi, 5);
  EXPECT_NEAR(a.py(5), (a.top + a.bottom) / 2, 1e-9);
  EXPECT_FALSE(a.y_ticks.empty());
  EXPECT_FALSE(decode(render_chart_png(flat)).empty());

  // A single point at (0, 0): both axes widened to +-1, the point at the centre.
  Chart one;
  one.grid = false;
  one.legend = LegendPosition::kNone;
  one.series = {marker_at(0, 0, kRed)};
  const Axes b = chart_axes(one, 600, 400);
  EXPECT_DOUBLE_EQ(b.x_lo, -1);
  EXPECT_DOUBLE_EQ(b.x_hi, 1);
  const cv::Mat img = decode(render_chart_png(one, 600, 400));
  const cv::Point2d got = centroid_of(img, 2, cv::Rect(0, 0, img.cols, img.rows));
  EXPECT_NEAR(got.x, (b.left + b.right) / 2, 1.5);  // as in MarkersLandWhereTheMappingSays
  EXPECT_NEAR(got.y, (b.top + b.bottom) / 2, 1.5);

  // No data at all: [0, 1] both ways. An explicit empty range is widened, a reversed one swapped.
  Chart empty;
  empty.title = "nothing";
  const Axes e = chart_axes(empty, 900, 600);
  EXPECT_EQ(e.x_lo, 0);
  EXPECT_EQ(e.x_hi, 1);
  EXPECT_FALSE(decode(render_chart_png(empty)).empty());
  empty.x_range = {{3, 3}};
  empty.y_range = {{10, -10}};
  const Axes f = chart_axes(empty, 900, 600);
  EXPECT_LT(f.x_lo, 3);
  EXPECT_GT(f.x_hi, 3);
  EXPECT_EQ(f.y_lo, -10);
  EXPECT_EQ(f.y_hi, 10);
}

TEST(Chart, InvalidInputThrows) {
  Chart c;
  Series s;
  s.x = {1, 2};
  s.y = {1};
  c.series = {s};
  EXPECT_THROW(render_chart_png(c), std::invalid_argument);
  Chart d;
  d.y_range = {{0, kNaN}};
  EXPECT_THROW(render_chart_png(d), std::invalid_argument);
  EXPECT_THROW(render_chart_png(Chart{}, 100, 50), std::invalid_argument);
  Chart e;
  e.series = {marker_at(-1e308, 0, kRed), marker_at(1e308, 1, kRed)};  // span overflows
  EXPECT_THROW(render_chart_png(e), std::invalid_argument);
  EXPECT_THROW(nice_ticks(-1e308, 1e308, 5), std::invalid_argument);
}

// A chart with everything in it: measured (NaN gaps) and model tracks for three cameras.
Chart tracks_chart(int axis) {
  Chart c;
  c.title = axis == 0 ? "Xm: measured vs model" : "Ym: measured vs model";
  c.x_label = "step";
  c.y_label = axis == 0 ? "Xm (px)" : "Ym (px)";
  c.x_range = {{-0.5, 20.5}};
  c.shaded_x = {{7.5, 12.5}};
  c.shaded_label = "occluded";
  const Marker measured[] = {Marker::kSquare, Marker::kCircle, Marker::kDiamond};
  const Marker model[] = {Marker::kPlus, Marker::kCross, Marker::kStar};
  for (int q = 0; q < 3; ++q) {
    Series m, p;
    m.label = "camera " + std::to_string(q + 1) + " measured";
    p.label = "camera " + std::to_string(q + 1) + " model";
    m.marker = measured[q];
    m.filled = false;
    p.marker = model[q];
    m.colour = p.colour = palette(q);
    p.line = true;
    p.line_width = 1;
    for (int k = 0; k <= 20; ++k) {
      const double t = k / 20.0;
      const double v = axis == 0 ? 180 + 90 * q + 140 * t - 30 * t * t
                                 : 400 - 60 * q - 180 * t + 20 * std::sin(3 * t + q);
      m.x.push_back(k);
      p.x.push_back(k);
      p.y.push_back(v);
      m.y.push_back(k >= 8 && k <= 12 ? kNaN : v + 1.5 * std::sin(7.0 * k + q));
    }
    c.series.push_back(m);
    c.series.push_back(p);
  }
  return c;
}

BarChart placement_bars() {
  BarChart b;
  b.title = "Placement error (9) by obstacle type";
  b.x_label = "obstacle region and type";
  b.y_label = "placement error (mm)";
  b.bar_names = {"simulated (mean, min/max)", "paper"};
  b.groups = {{"none", {0.48, 0.505}, {0.05, kNaN}, {0.07, kNaN}},
              {"A type 1", {0.61, 0.652}, {0.08, kNaN}, {0.1, kNaN}},
              {"A type 5", {0.9, 0.873}, {0.12, kNaN}, {0.2, kNaN}},
              {"A type 11", {1.4, 1.52}, {0.3, kNaN}, {0.25, kNaN}},
              {"B type 1", {0.7, kNaN}, {0.1, kNaN}, {0.1, kNaN}},
              {"B type 3\n(near target)", {2.1, 2.33}, {0.4, kNaN}, {0.5, kNaN}}};
  return b;
}

TEST(Chart, SameInputSameBytes) {
  const Chart c = tracks_chart(0);
  EXPECT_EQ(render_chart_png(c), render_chart_png(c));
  EXPECT_NE(render_chart_png(c), render_chart_png(tracks_chart(1)));
  const BarChart b = placement_bars();
  EXPECT_EQ(render_bar_chart_png(b), render_bar_chart_png(b));
  EXPECT_EQ(render_grid_png({c, tracks_chart(1)}), render_grid_png({c, tracks_chart(1)}));
}

// ---------------------------------------------------------------------------------------------
// Bar charts

// Runs of consecutive pixels in a row whose colour is one of `colours`; returns the index of the
// colour of each run. Bars are unanti-aliased filled rectangles, so their pixels match exactly.
std::vector<int> colour_runs(const cv::Mat& img, int row, const std::vector<cv::Scalar>& colours,
                             std::vector<std::pair<int, int>>* extents = nullptr) {
  std::vector<int> runs;
  int current = -1;
  for (int x = 0; x < img.cols; ++x) {
    int which = -1;
    for (std::size_t k = 0; k < colours.size(); ++k)
      if (img.at<cv::Vec3b>(row, x) == bgr(colours[k])) which = static_cast<int>(k);
    if (which >= 0 && which != current) {
      runs.push_back(which);
      if (extents) extents->push_back({x, x});
    }
    if (which >= 0 && extents) extents->back().second = x;
    current = which;
  }
  return runs;
}

TEST(BarChart, OneBarPerFiniteValue) {
  BarChart b;
  b.title = "bars";
  b.y_label = "mm";
  b.bar_names = {"sim", "paper"};
  b.groups = {{"a", {1.0, 2.0}, {}, {}}, {"b", {3.0, 0.5}, {}, {}}, {"c", {2.5, 1.5}, {}, {}}};
  const BarLayout layout = bar_chart_layout(b, 900, 600);
  const cv::Mat img = decode(render_bar_chart_png(b, 900, 600));
  // Three pixels above the baseline every bar (the lowest is 0.5 = tens of px tall) is crossed.
  const int row = static_cast<int>(std::lround(layout.axes.py(0))) - 3;
  std::vector<std::pair<int, int>> extents;
  const std::vector<int> runs = colour_runs(img, row, {palette(0), palette(1)}, &extents);
  EXPECT_EQ(runs, (std::vector<int>{0, 1, 0, 1, 0, 1}));
  // ...and where the layout says (the legend swatches are above this row, right of the frame).
  ASSERT_EQ(extents.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    const cv::Rect& r = layout.bars[k / 2][k % 2];
    EXPECT_EQ(extents[k].first, r.x);
    EXPECT_EQ(extents[k].second, r.x + r.width - 1);
  }
  // Bar heights follow the values: the top of bar (b, sim) is at py(3) within a pixel (rounding).
  EXPECT_NEAR(layout.bars[1][0].y, layout.axes.py(3.0), 1.0);

  // A missing value draws no bar; own colours are used.
  b.groups[1].values[1] = kNaN;
  b.colours = {cv::Scalar(0, 0, 255), cv::Scalar(255, 0, 0)};
  const cv::Mat img2 = decode(render_bar_chart_png(b, 900, 600));
  EXPECT_EQ(colour_runs(img2, row, b.colours), (std::vector<int>{0, 1, 0, 0, 1}));
  EXPECT_TRUE(bar_chart_layout(b, 900, 600).bars[1][1].empty());
}

TEST(BarChart, ErrorBarsReachTheirEnds) {
  BarChart b;
  b.value_decimals = -1;
  b.legend = LegendPosition::kNone;
  b.groups = {{"a", {2.0}, {0.5}, {1.0}}};
  const BarLayout layout = bar_chart_layout(b, 900, 600);
  const Axes& a = layout.axes;
  EXPECT_GE(a.y_hi, 3.0);  // the range includes the error bar's top
  const cv::Mat img = decode(render_bar_chart_png(b, 900, 600));
  const cv::Rect& r = layout.bars[0][0];
  const int cx = r.x + r.width / 2;
  // Dark pixels along the bar's centre column reach py(3) (above the bar) within 2 px (a 1.5 px
  // anti-aliased line with a cap, rounded to whole pixels).
  int highest = img.rows;
  for (int y = 0; y < img.rows; ++y) {
    const cv::Vec3b p = img.at<cv::Vec3b>(y, cx);
    if (p[0] < 120 && p[1] < 120 && p[2] < 120 && y > a.top + 1) highest = std::min(highest, y);
  }
  EXPECT_NEAR(highest, a.py(3.0), 2.0);

  BarGroup bad{"bad", {1, 2}, {0.1}, {}};
  b.groups = {bad};
  EXPECT_THROW(render_bar_chart_png(b), std::invalid_argument);
}

TEST(BarChart, DegenerateInput) {
  BarChart b;  // no groups
  EXPECT_FALSE(decode(render_bar_chart_png(b)).empty());
  b.groups = {{"zero", {0.0, 0.0}, {}, {}}, {"neg", {-1.0, kNaN}, {}, {}}};
  EXPECT_FALSE(decode(render_bar_chart_png(b)).empty());
}

// ---------------------------------------------------------------------------------------------
// Grids

TEST(Grid, PanelsStackedInOrder) {
  const std::vector<Chart> charts = {tracks_chart(0), tracks_chart(1)};
  const cv::Mat grid = decode(render_grid_png(charts, 1, 900, 400));
  ASSERT_EQ(grid.cols, 900);
  ASSERT_EQ(grid.rows, 800);
  const cv::Mat top = draw_chart(charts[0], 900, 400), bottom = draw_chart(charts[1], 900, 400);
  EXPECT_EQ(cv::norm(grid(cv::Rect(0, 0, 900, 400)), top, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(grid(cv::Rect(0, 400, 900, 400)), bottom, cv::NORM_INF), 0);

  const cv::Mat two = compose_grid({top, bottom, top}, 2, "three panels");
  EXPECT_EQ(two.cols, 1800);
  EXPECT_GT(two.rows, 800);  // two rows plus a title strip
  EXPECT_THROW(compose_grid({}, 1), std::invalid_argument);
  EXPECT_THROW(compose_grid({top}, 0), std::invalid_argument);
  EXPECT_THROW(compose_grid({cv::Mat(10, 10, CV_8UC1)}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace sm7::app::plot
