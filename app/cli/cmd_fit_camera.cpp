// `sm7sim fit-camera`: samples CSV in, one JSON object out (see the header).
#include "app/cli/cmd_fit_camera.hpp"

#include <nlohmann/json.hpp>

#include "app/scenario/samples_csv.hpp"
#include "vision/parameter_estimator.hpp"

namespace sm7::app {

int run_fit_camera(const std::string& csv_path, std::ostream& out) {
  const std::vector<vision::Sample> samples = read_samples_csv(csv_path);
  const vision::FitResult fit = vision::fit_camera(samples);
  nlohmann::ordered_json j;
  if (fit.converged()) {
    j["C"] = std::vector<double>(fit.C.data(), fit.C.data() + fit.C.size());
    j["rms_px"] = fit.rms_px;
  } else {
    j["C"] = nullptr;
    j["rms_px"] = nullptr;
  }
  j["iterations"] = fit.iterations;
  j["converged"] = fit.converged();
  j["status"] = vision::to_string(fit.status);
  j["samples_used"] = fit.samples_used;
  out << j.dump() << '\n';  // doubles printed to round-trip
  return fit.converged() ? 0 : 1;
}

}  // namespace sm7::app
