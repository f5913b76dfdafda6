#include "vision/tag_detector.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}

namespace sm7::vision {
namespace {

// THE convention correction, added to every coordinate libapriltag 3.3 returns (centre and
// corners). Measured against the exact synthetic renderer (tests/vision/support_tag_synth.*, 96
// poses, side 30-120 px, any rotation, mild perspective, grey and white backgrounds): raw centre
// error mean (+0.502, +0.501) px, rms 0.71 px; the four corners alike (+0.49..+0.50 per axis), i.e.
// libapriltag puts pixel centres at half-integers. After -0.5: centre mean (+0.002, +0.001) px,
// rms 0.034 px; corner means <= 0.007 px (no corner bias worth correcting; radial bias ~0.001 px).
// Guarded by test RawLibapriltagIsOffsetByHalfPixel.
constexpr double kApriltagToImagePx = -0.5;

// libapriltag 3.3's threshold tile (apriltag_quad_thresh.c, threshold(): tilesz = 4).
constexpr int kThresholdTilePx = 4;

// The narrowest search window that can hold a tag: tag36h11's black square alone is 8 cells
// across, and decoding needs at least a pixel a cell. Smaller windows find nothing without asking
// libapriltag 3.3, which crashes on images 1 or 2 px high (measured) and never returns on 2 x 2.
constexpr int kMinWindowPx = 8;

[[noreturn]] void bad_option(const std::string& name, double value, const std::string& expected) {
  std::ostringstream msg;
  msg << "TagDetectorOptions." << name << " = " << value << ": expected " << expected;
  throw std::invalid_argument(msg.str());
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Strictly convex with a consistent winding, and every side at least min_side long.
bool plausible_quad(const std::array<Eigen::Vector2d, 4>& p, double min_side) {
  int sign = 0;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d e0 = p[(k + 1) % 4] - p[k];
    const Eigen::Vector2d e1 = p[(k + 2) % 4] - p[(k + 1) % 4];
    if (!(e0.norm() >= min_side)) return false;
    const double c = cross(e0, e1);
    const int s = c > 0 ? 1 : (c < 0 ? -1 : 0);
    if (s == 0 || (sign != 0 && s != sign)) return false;
    sign = s;
  }
  return true;
}

}  // namespace

void TagDetectorOptions::validate() const {
  if (!(quad_decimate >= 1.0)) bad_option("quad_decimate", quad_decimate, ">= 1");
  if (!(quad_sigma >= 0.0)) bad_option("quad_sigma", quad_sigma, ">= 0");
  if (!(decode_sharpening >= 0.0)) bad_option("decode_sharpening", decode_sharpening, ">= 0");
  if (nthreads < 1) bad_option("nthreads", nthreads, ">= 1");
  if (max_hamming < 0 || max_hamming > 1) bad_option("max_hamming", max_hamming, "0 or 1");
  if (!(min_decision_margin >= 0.0)) bad_option("min_decision_margin", min_decision_margin, ">= 0");
  if (!(border_margin_px >= 0.0)) bad_option("border_margin_px", border_margin_px, ">= 0");
  if (!(min_side_px >= 0.0)) bad_option("min_side_px", min_side_px, ">= 0");
  if (expected_id && (*expected_id < 0 || *expected_id >= 587))
    bad_option("expected_id", *expected_id, "a tag36h11 id in [0, 586]");
}

// The family must outlive the detector (the detector frees its decode table on destruction).
struct TagDetector::Impl {
  TagDetectorOptions options;
  apriltag_family_t* family = nullptr;
  apriltag_detector_t* detector = nullptr;
  std::vector<std::uint8_t> window;  // scratch copy of an ROI window

  explicit Impl(const TagDetectorOptions& opts) : options(opts) {
    options.validate();
    family = tag36h11_create();
    detector = apriltag_detector_create();
    if (!family || !detector) {
      release();
      throw std::runtime_error("libapriltag: cannot create the tag36h11 detector");
    }
    // Only max_hamming bits are correctable, so libapriltag never returns more.
    apriltag_detector_add_family_bits(detector, family, options.max_hamming);
    detector->quad_decimate = static_cast<float>(options.quad_decimate);
    detector->quad_sigma = static_cast<float>(options.quad_sigma);
    detector->refine_edges = options.refine_edges;
    detector->decode_sharpening = options.decode_sharpening;
    detector->nthreads = options.nthreads;
  }
  ~Impl() { release(); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void release() {
    if (detector) apriltag_detector_destroy(detector);
    if (family) tag36h11_destroy(family);
    detector = nullptr;
    family = nullptr;
  }
};

TagDetector::TagDetector(const TagDetectorOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}
TagDetector::~TagDetector() = default;
TagDetector::TagDetector(TagDetector&&) noexcept = default;
TagDetector& TagDetector::operator=(TagDetector&&) noexcept = default;

const TagDetectorOptions& TagDetector::options() const {
  if (!impl_) throw std::logic_error("TagDetector::options on a moved-from detector");
  return impl_->options;
}

std::vector<Detection> TagDetector::detect(const GrayImage& image, const std::optional<Roi>& roi) {
  if (!impl_) throw std::logic_error("TagDetector::detect on a moved-from detector");
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height) {
    std::ostringstream msg;
    msg << "TagDetector::detect: image " << image.width << "x" << image.height << " with "
        << image.pixels.size() << " pixels";
    throw std::invalid_argument(msg.str());
  }
  // The search window, clipped to the image.
  Roi r{0, 0, image.width, image.height};
  if (roi) {
    r = clip(*roi, image.width, image.height);
    if (r.empty()) return {};
  }
  if (r.width < kMinWindowPx || r.height < kMinWindowPx) return {};
  const Roi window = search_window(r, image.width, image.height);
  const int wx = window.x, wy = window.y, ww = window.width, wh = window.height;
  // libapriltag 3.3 gets a copy: with quad_decimate == 1 and quad_sigma > 0 it blurs its input
  // image IN PLACE (measured; it then decodes and refines on the blurred image). Copying the window
  // costs ~0.1 ms for a full frame, against ~3-5 ms for the detection itself.
  impl_->window.resize(static_cast<std::size_t>(ww) * wh);
  for (int y = 0; y < wh; ++y)
    std::copy_n(image.pixels.data() + static_cast<std::size_t>(wy + y) * image.width + wx, ww,
                impl_->window.data() + static_cast<std::size_t>(y) * ww);
  image_u8_t view{ww, wh, ww, impl_->window.data()};
  std::unique_ptr<zarray_t, void (*)(zarray_t*)> raw(
      apriltag_detector_detect(impl_->detector, &view), apriltag_detections_destroy);
  if (!raw) throw std::runtime_error("libapriltag: apriltag_detector_detect failed");

  const TagDetectorOptions& o = impl_->options;
  const double m = o.border_margin_px;
  const Eigen::Vector2d lo(r.x - 0.5 + m, r.y - 0.5 + m);
  const Eigen::Vector2d hi(r.x + r.width - 0.5 - m, r.y + r.height - 0.5 - m);
  const Eigen::Vector2d shift(wx + kApriltagToImagePx, wy + kApriltagToImagePx);

  std::vector<Detection> out;
  for (int k = 0; k < zarray_size(raw.get()); ++k) {
    apriltag_detection_t* det = nullptr;
    zarray_get(raw.get(), k, &det);
    Detection d;
    d.id = det->id;
    d.hamming = det->hamming;
    d.decision_margin = det->decision_margin;
    d.centre = Eigen::Vector2d(det->c[0], det->c[1]) + shift;
    bool inside = true;
    for (int q = 0; q < 4; ++q) {
      d.corners[q] = Eigen::Vector2d(det->p[q][0], det->p[q][1]) + shift;
      inside = inside && (d.corners[q].array() >= lo.array()).all() &&
               (d.corners[q].array() <= hi.array()).all();
    }
    if (d.hamming > o.max_hamming || d.decision_margin < o.min_decision_margin) continue;
    if (o.expected_id && d.id != *o.expected_id) continue;
    if (!inside || !d.centre.allFinite() || !plausible_quad(d.corners, o.min_side_px)) continue;
    out.push_back(d);
  }
  return out;
}

Roi search_window(const Roi& roi, int width, int height) {
  const Roi r = clip(roi, width, height);
  if (r.empty()) return {};
  // libapriltag thresholds in 4x4-px tiles counted from its image's origin: with the window's
  // origin on that grid of the full image, an ROI gives the full frame's coordinates (measured on
  // noisy images: 0.03 px apart otherwise, ~2e-5 px, i.e. float rounding, with the alignment).
  // The window so grows by <= 3 px up and left; detections are held to the ROI in detect().
  const int wx = r.x / kThresholdTilePx * kThresholdTilePx;
  const int wy = r.y / kThresholdTilePx * kThresholdTilePx;
  return {wx, wy, r.x + r.width - wx, r.y + r.height - wy};
}

std::optional<Detection> unique_detection(const std::vector<Detection>& detections, int id) {
  std::optional<Detection> found;
  for (const Detection& d : detections) {
    if (d.id != id) continue;
    if (found) return std::nullopt;
    found = d;
  }
  return found;
}

}  // namespace sm7::vision
