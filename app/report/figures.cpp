#include "app/report/figures.hpp"

#include <cmath>
#include <limits>
#include <set>

#include "app/report/plot.hpp"

namespace sm7::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double coordinate(const std::optional<Eigen::Vector2d>& px, int axis) {
  return px ? (*px)[axis] : kNaN;
}

}  // namespace

std::vector<std::uint8_t> pixel_tracks_png(const Scenario& scenario, const TrialResult& trial) {
  const plot::Marker measured[] = {plot::Marker::kSquare, plot::Marker::kCircle,
                                   plot::Marker::kDiamond, plot::Marker::kTriangle};
  const plot::Marker model[] = {plot::Marker::kPlus, plot::Marker::kCross, plot::Marker::kStar};
  std::set<int> missing;
  for (const TrialCamera& c : trial.cameras)
    missing.insert(c.missing_steps.begin(), c.missing_steps.end());
  std::vector<plot::Chart> charts(2);
  for (int axis = 0; axis < 2; ++axis) {
    plot::Chart& chart = charts[axis];
    chart.title =
        std::string(axis == 0 ? "X" : "Y") + " of the tool tag per camera: measured vs model (3)";
    chart.x_label = "step";
    chart.y_label = axis == 0 ? "Xc, Xm (px)" : "Yc, Ym (px)";
    chart.x_range = std::pair<double, double>(-0.5, static_cast<double>(trial.steps.size()) - 0.5);
    for (int s : missing) chart.shaded_x.emplace_back(s - 0.5, s + 0.5);
    if (!missing.empty()) chart.shaded_label = "no vision data";
    for (std::size_t c = 0; c < trial.cameras.size(); ++c) {
      plot::Series meas, mod;
      meas.label = trial.cameras[c].name + " measured";
      mod.label = trial.cameras[c].name + " model";
      meas.marker = measured[c % 4];
      mod.marker = model[c % 3];
      meas.filled = false;
      meas.colour = mod.colour = plot::palette(static_cast<int>(c));
      for (const TrialStep& step : trial.steps) {
        const double x = step.step;
        meas.x.push_back(x);
        mod.x.push_back(x);
        meas.y.push_back(coordinate(step.cameras[c].detected_px, axis));
        mod.y.push_back(coordinate(step.cameras[c].model_px, axis));
      }
      chart.series.push_back(meas);
      chart.series.push_back(mod);
    }
  }
  return plot::render_grid_png(charts, 1, 1000, 420,
                               scenario.name + ", trial " + std::to_string(trial.trial));
}

std::vector<std::uint8_t> placement_bars_png(const std::string& title,
                                             const std::vector<BarEntry>& entries) {
  plot::BarChart chart;
  chart.title = title;
  chart.y_label = "placement error (9), mm";
  chart.bar_names = {"simulated (mean +- std)", "paper"};
  for (const BarEntry& e : entries) {
    plot::BarGroup g;
    g.label = e.label;
    g.values = {e.mean, e.paper};
    g.err_low = {e.std, kNaN};
    g.err_high = {e.std, kNaN};
    chart.groups.push_back(g);
  }
  return plot::render_bar_chart_png(chart, 1100, 600);
}

}  // namespace sm7::app
