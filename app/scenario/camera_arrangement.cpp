#include "app/scenario/camera_arrangement.hpp"

#include <cmath>
#include <stdexcept>

#include "core/units.hpp"

namespace sm7::app {

double arrangement_elevation_deg(double azimuth_deg) {
  // The default scene: cam_left (+25°, 15°), cam_centre (0°, 20°), cam_right (−25°, 10°).
  constexpr double kLeft = 15.0, kCentre = 20.0, kRight = 10.0;
  const double t = azimuth_deg / kArrangementAzimuthSpanDeg;
  return t >= 0.0 ? kCentre + (kLeft - kCentre) * t : kCentre + (kCentre - kRight) * t;
}

std::vector<ArrangedCamera> arrange_cameras(int count, double distance_mm,
                                            const Eigen::Vector3d& look_at_mm,
                                            double reference_fovy_deg,
                                            double reference_distance_mm) {
  if (count < kMinArrangedCameras || count > kMaxArrangedCameras || !(distance_mm > 0.0) ||
      !(reference_distance_mm > 0.0)) {
    throw std::invalid_argument("arrange_cameras: count or distance out of range");
  }
  const double half_field =
      std::tan(0.5 * reference_fovy_deg / kDegPerRad) * reference_distance_mm / distance_mm;
  std::vector<ArrangedCamera> cameras;
  for (int i = 0; i < count; ++i) {
    ArrangedCamera c;
    c.azimuth_deg = kArrangementAzimuthSpanDeg * (1.0 - 2.0 * i / (count - 1));
    c.elevation_deg = arrangement_elevation_deg(c.azimuth_deg);
    const double a = c.azimuth_deg / kDegPerRad, e = c.elevation_deg / kDegPerRad;
    c.position_mm = look_at_mm + distance_mm * Eigen::Vector3d(std::cos(e) * std::cos(a),
                                                               std::cos(e) * std::sin(a),
                                                               std::sin(e));
    c.fovy_deg = 2.0 * std::atan(half_field) * kDegPerRad;
    cameras.push_back(c);
  }
  return cameras;
}

}  // namespace sm7::app
