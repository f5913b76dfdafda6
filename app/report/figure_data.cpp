#include "app/report/figure_data.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "app/infra/format.hpp"

namespace sm7::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double coordinate(const std::optional<Eigen::Vector2d>& px, int axis) {
  return px ? (*px)[axis] : kNaN;
}

}  // namespace

std::string tracks_data_csv(const std::string& scenario_name, const TrialResult& trial) {
  std::ostringstream csv;
  csv << "scenario,trial,step,camera,detected_x_px,detected_y_px,model_x_px,model_y_px,"
         "residual_x_px,residual_y_px,vision_data\n";
  for (const TrialStep& step : trial.steps) {
    for (std::size_t c = 0; c < step.cameras.size(); ++c) {
      const StepCamera& cam = step.cameras[c];
      const std::vector<int>& missing = trial.cameras[c].missing_steps;
      const bool vision_data =
          std::find(missing.begin(), missing.end(), step.step) == missing.end();
      csv << csv_field(scenario_name) << ',' << trial.trial << ',' << step.step << ','
          << csv_field(trial.cameras[c].name);
      for (int axis = 0; axis < 2; ++axis) csv << ',' << exact(coordinate(cam.detected_px, axis));
      for (int axis = 0; axis < 2; ++axis) csv << ',' << exact(coordinate(cam.model_px, axis));
      // NaN (empty) unless both exist.
      for (int axis = 0; axis < 2; ++axis)
        csv << ',' << exact(coordinate(cam.detected_px, axis) - coordinate(cam.model_px, axis));
      csv << ',' << (vision_data ? 1 : 0) << '\n';
    }
  }
  return csv.str();
}

std::string placement_bars_csv(const std::vector<PlacementBars>& conditions) {
  std::ostringstream csv;
  csv << "condition,obstacle_type,bar,trials_placed,placement_error_rms_mean_mm,"
         "placement_error_rms_std_mm,paper_range_low_mm,paper_range_high_mm\n";
  for (const PlacementBars& c : conditions) {
    const std::string row = csv_field(c.condition) + ',' + csv_field(c.obstacle_type) + ',';
    csv << row << "simulated," << c.trials_placed << ',' << exact(c.mean_mm) << ','
        << exact(c.std_mm) << ",,\n";
    csv << row << "paper,," << exact(c.paper_mm) << ",," << exact(c.paper_low_mm) << ','
        << exact(c.paper_high_mm) << '\n';
  }
  return csv.str();
}

}  // namespace sm7::app
