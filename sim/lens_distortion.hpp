#pragma once
// A camera's lens: the Brown-Conrady distortion as OpenCV writes it, projected with
// cv::projectPoints and inverted with cv::undistortPoints (libopencv-calib3d), and the remap that
// turns an ideal pinhole render into the image the sensor sees.
//
// How a distorted (or non-square-pixel) camera is rendered: for every pixel (u, v) of the sensor's
// image, the normalized coordinates (x, y) of the ray it sees come from cv::undistortPoints
// (distorted cameras) or from K⁻¹ (rectified images). MuJoCo draws an ideal pinhole image of square
// pixels of focal length max(fx, fy) over the bounding box of those rays plus a margin of
// kRemapMarginPx pixels on every side (so bilinear interpolation always has its four neighbours),
// and cv::remap samples it at the rays (sim/render_plan.hpp).
#include <opencv2/core.hpp>

#include <Eigen/Core>
#include <optional>
#include <string>

#include "sim/gl_frustum.hpp"
#include "sim/lens_spec.hpp"

namespace sm7::sim {

inline constexpr int kRemapMarginPx = 2;
// How closely cv::projectPoints must give back every pixel from its cv::undistortPoints ray for a
// distortion to count as invertible over the image (pixels).
inline constexpr double kRoundTripTolerancePx = 1e-3;

// The pixel of the camera-frame point p_C (OpenCV's frame, z forward, any unit), by
// cv::projectPoints with K and the distortion; the point must be in front (z > 0).
Eigen::Vector2d lens_project(const Intrinsics& K, const Distortion& d, const Eigen::Vector3d& p_C);

// Which image a remap produces: the one the sensor sees (distorted by the lens), or the rectified
// one (the same K, no distortion: what a BOP dataset's cam_K describes exactly).
enum class LensImage { kSensor, kRectified };

struct LensRemap {
  int ideal_width_px = 0, ideal_height_px = 0;  // the pinhole image MuJoCo draws
  GlFrustum ideal_frustum;                      // its frustum
  cv::Mat map_x, map_y;  // CV_32FC1, the image's size: where each pixel comes from in the ideal one
  double max_round_trip_px = 0.0;  // kSensor: the worst |projectPoints(undistortPoints(u)) − u|
};

// The remap of a width_px × height_px camera with intrinsics K and distortion d.
LensRemap make_lens_remap(const Intrinsics& K, const Distortion& d, int width_px, int height_px,
                          LensImage image);

// The remap of the undistorted view of a camera of non-square pixels (K alone, an affine map) for
// its segmentation and depth (sim/render_plan.hpp, label_plan): an ideal image of square pixels of
// focal length scale × max(fx, fy) placed so that, along the axis of the larger focal length, every
// scale-th ideal pixel centre is an image pixel's centre (the maps hold integers there); along the
// other axis an image pixel's nearest ideal centre is at most 0.5 / (scale × max / min) image px
// from its own. kRemapMarginPx ideal pixels beyond the image's outer centres on every side.
LensRemap make_label_remap(const Intrinsics& K, int width_px, int height_px, int scale);

// Why the lens cannot be rendered, or nullopt: a distortion that folds the image (the radial factor
// r (1 + k1 r² + k2 r⁴ + k3 r⁶) stops increasing before it reaches the image's corners, or
// cv::undistortPoints does not invert cv::projectPoints over the pixel grid), or an ideal image over
// the renderer's pixel budget (sim/scene_spec.hpp). The message says what was expected.
std::optional<std::string> lens_problem(const Intrinsics& K, const Distortion& d, int width_px,
                                        int height_px);

}  // namespace sm7::sim
