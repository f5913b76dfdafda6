#pragma once
// Test support: an exact synthetic renderer of a tag36h11 tag under a known homography, a pose
// generator and error statistics. The ground truth it gives is in the pixel convention of
// core/gray_image.hpp (centre of pixel (0, 0) at (0, 0); pixel (i, j) covers [i-0.5, i+0.5] x [j-0.5,
// j+0.5]).
//
// Tag coordinates (u, v) are those of apriltag_to_image()'s 10x10 bitmap, in cells: u right, v
// down, cell (c, r) covers [c, c+1] x [r, r+1]. The black square is [1, 9] x [1, 9], its centre (5,
// 5).
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/gray_image.hpp"

namespace sm7::vision::test_support {

// Maps tag coordinates (u, v) to image pixels.
struct SynthTag {
  int id = 0;
  Eigen::Matrix3d H_image_tag = Eigen::Matrix3d::Identity();
  double black_dn = 20.0;
  double white_dn = 235.0;
};

// A convex quad of uniform grey drawn over the tags (an occluder).
struct SynthQuad {
  std::array<Eigen::Vector2d, 4> corners;
  double dn = 128.0;
};

struct SynthScene {
  int width = 640;
  int height = 480;
  double background_dn = 128.0;
  std::vector<SynthTag> tags;
  std::vector<SynthQuad> occluders;  // drawn after the tags
};

// Exact area-coverage rendering (the limit of infinite supersampling of a box pixel): every pixel
// is the area-weighted mean of the tag cells and background it covers, rounded to 8 bits.
GrayImage render_exact(const SynthScene& scene);

// Point-sampled rendering with samples x samples points per pixel (an independent cross-check).
GrayImage render_supersampled(const SynthScene& scene, int samples);

// The homography taking the four tag points src to the four image points dst (exact, DLT).
Eigen::Matrix3d homography_from_4(const std::array<Eigen::Vector2d, 4>& src,
                                  const std::array<Eigen::Vector2d, 4>& dst);

Eigen::Vector2d apply_h(const Eigen::Matrix3d& H, const Eigen::Vector2d& p);

// Ground truth in image pixels: the black square's corners in apriltag's order (tag-frame
// (-1,+1), (+1,+1), (+1,-1), (-1,-1), i.e. bitmap bottom-left, bottom-right, top-right, top-left)
// and its centre, the projection of (5, 5) = the intersection of the diagonals.
std::array<Eigen::Vector2d, 4> true_corners(const SynthTag& tag);
Eigen::Vector2d true_centre(const SynthTag& tag);

// A reproducible set of varied poses: black-square side 30..120 px, any rotation, sub-pixel
// position, mild perspective (each corner moved by up to perspective_frac * side).
struct PoseSweep {
  int count = 64;
  std::uint64_t seed = 1;
  double min_side_px = 30.0;
  double max_side_px = 120.0;
  double perspective_frac = 0.08;
  int width = 640;
  int height = 480;
};
std::vector<SynthTag> make_poses(const PoseSweep& sweep, int id);

// Running mean / rms of 2-D errors.
struct ErrorStats {
  int n = 0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Vector2d sum_sq = Eigen::Vector2d::Zero();
  double max_norm = 0.0;

  void add(const Eigen::Vector2d& e);
  Eigen::Vector2d mean() const;
  Eigen::Vector2d rms_axis() const;  // per-axis rms
  double rms() const;                // sqrt(mean(ex² + ey²))
};

// Deterministic uniform [0, 1) from a splitmix64 stream (same numbers on every standard library).
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : state_(seed) {}
  double operator()();
  double operator()(double lo, double hi) { return lo + (hi - lo) * (*this)(); }

 private:
  std::uint64_t state_;
};

}  // namespace sm7::vision::test_support
