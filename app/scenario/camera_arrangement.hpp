#pragma once
// Where the cameras of a sweep's `cameras.count` and `cameras.distance_mm` go (docs/sweeps.md): the
// default scene's arrangement (scenes/paper/no_obstacle.yaml) stretched to N cameras at one distance.
//
//   azimuth   camera i of N (i = 0 .. N-1): a_i = +25° − 50° · i / (N − 1), about +x (the direction
//             the arm reaches in), evenly spread over the default scene's span [−25°, +25°];
//   elevation piecewise linear in the azimuth through the default scene's three cameras:
//             15° at +25°, 20° at 0°, 10° at −25°;
//   position  look_at + distance · (cos e cos a, cos e sin a, sin e), around the reference camera's
//             look-at point;
//   fovy      chosen so that the field of view at the look-at point stays the reference camera's:
//             tan(fovy / 2) · distance = tan(fovy_ref / 2) · distance_ref. The workspace keeps its
//             size in the image (about the same pixels per mm) at every distance, so a study of the
//             distance measures the perspective, not the resolution.
//
// The reference camera is the base scenario's first; every other key of it (resolution, ...) is
// kept for every camera.
#include <Eigen/Core>
#include <vector>

namespace sm7::app {

inline constexpr int kMinArrangedCameras = 2;
inline constexpr int kMaxArrangedCameras = 16;
inline constexpr double kArrangementAzimuthSpanDeg = 25.0;  // ± about +x

struct ArrangedCamera {
  double azimuth_deg = 0.0, elevation_deg = 0.0;
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();
  double fovy_deg = 0.0;
};

// The elevation of the rule at an azimuth in [−25°, +25°].
double arrangement_elevation_deg(double azimuth_deg);

// `count` cameras in [kMinArrangedCameras, kMaxArrangedCameras], `distance_mm` > 0 from look_at_mm;
// the reference camera's fovy and distance set the field (above).
std::vector<ArrangedCamera> arrange_cameras(int count, double distance_mm,
                                            const Eigen::Vector3d& look_at_mm,
                                            double reference_fovy_deg,
                                            double reference_distance_mm);

}  // namespace sm7::app
