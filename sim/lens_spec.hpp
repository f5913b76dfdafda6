#pragma once
// A camera's lens as a scenario gives it: calibrated intrinsics (instead of fovy_deg) and the
// Brown-Conrady distortion as OpenCV writes it (k1, k2, p1, p2, k3). Plain data; app/scenario
// validates what a user wrote, sim/lens_distortion.hpp renders and projects it.
#include <optional>

namespace sm7::sim {

// The camera matrix K in pixels (core/gray_image.hpp's convention: the centre of pixel (0, 0) is at
// (0, 0)).
struct Intrinsics {
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
  bool operator==(const Intrinsics&) const = default;
};

// OpenCV's distortion vector (k1, k2, p1, p2, k3) on normalized image coordinates.
struct Distortion {
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  bool is_zero() const { return k1 == 0.0 && k2 == 0.0 && p1 == 0.0 && p2 == 0.0 && k3 == 0.0; }
  bool operator==(const Distortion&) const = default;
};

}  // namespace sm7::sim
