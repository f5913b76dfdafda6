#pragma once
// AprilTag (tag36h11) detection over libapriltag 3.3, in the pixel convention of core/gray_image.hpp.
//
// libapriltag's own coordinates are shifted by a measured +0.5 px from that convention; the
// correction is made in one place in tag_detector.cpp. libapriltag is given a copy of the image (it
// writes to its input), so detect() never modifies the caller's image. A detection that is not
// plausible (low decision margin, corrected bits, a corner near or outside the image/ROI border, a
// non-convex or tiny quad) is dropped: for the vision loop a missing sample is cheap, a wrong
// centre is not.
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/gray_image.hpp"
#include "core/pixel_rect.hpp"

namespace sm7::vision {

struct TagDetectorOptions {
  // Full-resolution quad search: decimation trades corner accuracy for speed.
  double quad_decimate = 1.0;
  // Gaussian blur (px) before quad search. NB: at quad_decimate 1, libapriltag 3.3 blurs the very
  // image it then refines edges and decodes on (not only the segmentation copy its header implies).
  // Measured (synthetic tags, 64-96 poses): centre rms 0.034 px with 0.8 against 0.056 px with 0,
  // clean or with the default sensor noise; all detected in both cases.
  double quad_sigma = 0.8;
  bool refine_edges = true;
  // libapriltag's default sharpening of the sampled bits.
  double decode_sharpening = 0.25;
  // One thread: the result is deterministic and the app parallelises across processes.
  int nthreads = 1;
  // Bits corrected, 0 or 1. 0: a corrected bit on a simulated tag means occlusion or damage, and
  // the paper's method tolerates missing samples but not wrong ones.
  int max_hamming = 0;
  // Minimum libapriltag decision margin (grey levels). Measured: the margin is ~0.87 x the tag's
  // white-black contrast (215 DN -> 186, 100 -> 86, 40 -> 36), ~150 with 1 px defocus blur and
  // unchanged by the default sensor noise. 30 accepts any tag of >= ~35 DN contrast and rejects
  // faint, marginal decodes.
  double min_decision_margin = 30.0;
  // Every corner must be at least this far inside the image (or ROI) edge: the tag's white border
  // must be visible, so a corner on the edge is a clipped tag.
  double border_margin_px = 1.0;
  // The shortest quad side accepted (px); tag36h11 has 8 cells across the black square.
  double min_side_px = 12.0;
  // If set, detections of other ids are dropped.
  std::optional<int> expected_id;

  // Throws std::invalid_argument naming the field and its value.
  void validate() const;
};

// A sub-image in full-image pixels: columns [x, x + width), rows [y, y + height).
using Roi = sm7::PixelRect;

struct Detection {
  int id = -1;
  // The tag centre: the projection of the tag's centre = the intersection of the black square's
  // diagonals.
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  // The black square's corners, in the tag's own frame (x right, y down as in the printed tag, the
  // black square spanning [-1, 1]²): (-1, +1), (+1, +1), (+1, -1), (-1, -1), i.e. bottom-left,
  // bottom-right, top-right, top-left of the upright tag. libapriltag's order.
  std::array<Eigen::Vector2d, 4> corners;
  double decision_margin = 0.0;
  int hamming = 0;
};

class TagDetector {
 public:
  explicit TagDetector(const TagDetectorOptions& options = {});
  ~TagDetector();
  TagDetector(TagDetector&&) noexcept;
  TagDetector& operator=(TagDetector&&) noexcept;
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  const TagDetectorOptions& options() const;

  // Detects tags in `image`, or only inside `roi` (clipped to the image; empty, or under 8 px
  // either way, => nothing found; every corner must lie inside it). Coordinates are full-image pixels in every case, and an ROI
  // containing a tag gives the full frame's coordinates (to ~1e-4 px, libapriltag's float
  // precision). Detections come in libapriltag's order; the
  // same id may appear more than once (e.g. two tags), the caller decides.
  std::vector<Detection> detect(const GrayImage& image, const std::optional<Roi>& roi = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The pixels detect(image, roi) reads for a width x height image: roi clipped to the image and
// grown up and left onto libapriltag's 4-px threshold grid (empty when the clipped roi is).
Roi search_window(const Roi& roi, int width, int height);

// The rule for "the tag was seen": the one detection of tag `id`; none when it is missing or
// ambiguous (found twice in one image).
std::optional<Detection> unique_detection(const std::vector<Detection>& detections, int id);

}  // namespace sm7::vision
