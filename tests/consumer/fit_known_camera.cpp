// A consumer of the installed sm7::vision: the camera model (3) of a known C projects a grid of
// points exactly, and fit_camera (4)-(5) recovers C from those projections.
#include <cmath>
#include <cstdio>
#include <vector>

#include "vision/camera_model.hpp"
#include "vision/parameter_estimator.hpp"

int main() {
  using namespace sm7::vision;
  CameraParams C;
  C << 1.1, 0.2, -0.3, 0.25, 330.0, 250.0;  // sign-normalised (C1 > 0)
  std::vector<Sample> samples;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 2; ++k) {
        Sample s;
        s.F_mm = {450.0 + 40.0 * i, -60.0 + 40.0 * j, 80.0 + 50.0 * k};
        s.pixel_px = project(C, s.F_mm);
        samples.push_back(s);
      }
  const FitResult fit = fit_camera(samples);
  const double error = (fit.C - C).norm();
  std::printf("fit: %s, %d iterations, |C - C_true| = %.3g, rms %.3g px\n", to_string(fit.status),
              fit.iterations, error, fit.rms_px);
  return fit.converged() && error < 1e-9 * (1.0 + C.norm()) && fit.rms_px < 1e-9 ? 0 : 1;
}
