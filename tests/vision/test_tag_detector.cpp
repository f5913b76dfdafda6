// TagDetector against the exact synthetic renderer's ground truth (support_tag_synth).
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}

#include "support_tag_synth.hpp"
#include "vision/tag_detector.hpp"

namespace sm7::vision {
namespace {

using test_support::ErrorStats;
using test_support::SynthQuad;
using test_support::SynthScene;
using test_support::SynthTag;

constexpr int kTagId = 7;

GrayImage render(const std::vector<SynthTag>& tags, double background_dn = 128.0,
                 const std::vector<SynthQuad>& occluders = {}) {
  SynthScene scene;
  scene.background_dn = background_dn;
  scene.tags = tags;
  scene.occluders = occluders;
  return test_support::render_exact(scene);
}

// libapriltag called directly, without the wrapper's correction or filters (2 bits correctable).
struct RawDetection {
  int id, hamming;
  double margin;
  Eigen::Vector2d centre;
  std::array<Eigen::Vector2d, 4> corners;
};

class RawApriltag {
 public:
  RawApriltag() : fam_(tag36h11_create()), td_(apriltag_detector_create()) {
    apriltag_detector_add_family_bits(td_, fam_, 2);
    td_->nthreads = 1;
    td_->quad_decimate = 1.0f;
    td_->quad_sigma = 0.8f;  // as TagDetectorOptions' default
  }
  ~RawApriltag() {
    apriltag_detector_destroy(td_);
    tag36h11_destroy(fam_);
  }
  apriltag_detector_t* get() { return td_; }

 private:
  apriltag_family_t* fam_;
  apriltag_detector_t* td_;
};

std::vector<RawDetection> raw_apriltag(const GrayImage& img) {
  static RawApriltag td;  // the 2-bit decode table is costly to build
  image_u8_t view{img.width, img.height, img.width, const_cast<std::uint8_t*>(img.pixels.data())};
  std::unique_ptr<zarray_t, void (*)(zarray_t*)> dets(apriltag_detector_detect(td.get(), &view),
                                                      apriltag_detections_destroy);
  std::vector<RawDetection> out;
  for (int k = 0; k < zarray_size(dets.get()); ++k) {
    apriltag_detection_t* d = nullptr;
    zarray_get(dets.get(), k, &d);
    RawDetection r{d->id, d->hamming, d->decision_margin, {d->c[0], d->c[1]}, {}};
    for (int q = 0; q < 4; ++q) r.corners[q] = {d->p[q][0], d->p[q][1]};
    out.push_back(r);
  }
  return out;
}

struct Accuracy {
  ErrorStats centre;
  std::array<ErrorStats, 4> corners;
  int detected = 0;
  int total = 0;
  double min_margin = 1e300;
};

void add(Accuracy& a, const SynthTag& t, const Eigen::Vector2d& centre,
         const std::array<Eigen::Vector2d, 4>& corners, double margin) {
  ++a.detected;
  a.centre.add(centre - test_support::true_centre(t));
  const auto truth = test_support::true_corners(t);
  for (int q = 0; q < 4; ++q) a.corners[q].add(corners[q] - truth[q]);
  a.min_margin = std::min(a.min_margin, margin);
}

void print(const std::string& name, const Accuracy& a) {
  std::cout << std::fixed << std::setprecision(4) << "[" << name << "] detected " << a.detected
            << "/" << a.total << ", centre mean (" << a.centre.mean().x() << ", "
            << a.centre.mean().y() << ") rms/axis (" << a.centre.rms_axis().x() << ", "
            << a.centre.rms_axis().y() << ") rms " << a.centre.rms() << " max " << a.centre.max_norm
            << " px, min margin " << a.min_margin << "\n";
  for (int q = 0; q < 4; ++q)
    std::cout << "    corner " << q << " mean (" << a.corners[q].mean().x() << ", "
              << a.corners[q].mean().y() << ") rms " << a.corners[q].rms() << " max "
              << a.corners[q].max_norm << " px\n";
}

Eigen::Vector2d diagonal_intersection(const std::array<Eigen::Vector2d, 4>& p) {
  Eigen::Matrix2d A;
  A.col(0) = p[2] - p[0];
  A.col(1) = p[1] - p[3];
  const Eigen::Vector2d t = A.partialPivLu().solve(p[1] - p[0]);
  return p[0] + t(0) * (p[2] - p[0]);
}

// 64 grey-background and 32 white-background poses: side 30..120 px, any rotation, sub-pixel
// position, mild perspective.
std::vector<std::pair<SynthTag, double>> acceptance_poses() {
  std::vector<std::pair<SynthTag, double>> out;
  for (const auto& t : test_support::make_poses({.count = 64, .seed = 11}, kTagId))
    out.emplace_back(t, 128.0);
  for (const auto& t : test_support::make_poses({.count = 32, .seed = 12}, kTagId))
    out.emplace_back(t, 255.0);
  return out;
}

// The renderer itself: exact area coverage agrees with 64x64 point supersampling to within the
// sampling error (edge quantised to 1/64 px: <= 215/128 DN, plus 1 DN of rounding).
TEST(SynthRenderer, ExactCoverageMatchesSupersampling) {
  const auto poses = test_support::make_poses({.count = 2, .seed = 5, .max_side_px = 40}, kTagId);
  for (const SynthTag& t : poses) {
    SynthScene scene;
    scene.tags = {t};
    const GrayImage exact = test_support::render_exact(scene);
    const GrayImage sampled = test_support::render_supersampled(scene, 64);
    int max_diff = 0;
    double sum = 0;
    for (std::size_t k = 0; k < exact.pixels.size(); ++k) {
      const int d = int(exact.pixels[k]) - int(sampled.pixels[k]);
      max_diff = std::max(max_diff, std::abs(d));
      sum += d;
    }
    std::cout << "[renderer] exact vs 64x64 supersampled: max |diff| " << max_diff
              << " DN, mean diff " << sum / double(exact.pixels.size()) << " DN\n";
    EXPECT_LE(max_diff, 3);
    EXPECT_LT(std::abs(sum / double(exact.pixels.size())), 0.01);
  }
}

TEST(SynthRenderer, TrueCentreIsDiagonalIntersection) {
  for (const SynthTag& t : test_support::make_poses({.count = 20, .seed = 3}, kTagId)) {
    const Eigen::Vector2d c = diagonal_intersection(test_support::true_corners(t));
    EXPECT_LT((c - test_support::true_centre(t)).norm(), 1e-9);
  }
}

// The measurement behind the correction in tag_detector.cpp: raw libapriltag 3.3 coordinates are
// (+0.5, +0.5) px from the project's convention (it puts pixel centres at half-integers). If this
// fails, libapriltag changed and kApriltagToImagePx must be measured again.
TEST(TagDetector, RawLibapriltagIsOffsetByHalfPixel) {
  Accuracy raw;
  for (const auto& [t, bg] : acceptance_poses()) {
    ++raw.total;
    const auto dets = raw_apriltag(render({t}, bg));
    if (dets.size() == 1) add(raw, t, dets[0].centre, dets[0].corners, dets[0].margin);
  }
  print("raw libapriltag, before correction", raw);
  ASSERT_EQ(raw.detected, raw.total);
  // 0.03 px: > 10 standard errors of the mean (rms 0.04 px / sqrt(96)), << the 0.5 px effect.
  EXPECT_NEAR(raw.centre.mean().x(), 0.5, 0.03);
  EXPECT_NEAR(raw.centre.mean().y(), 0.5, 0.03);
}

// The project's acceptance criterion on clean images: centre rms <= 0.15 px, |mean| <= 0.05 px per
// axis over >= 60 varied poses.
TEST(TagDetector, CentreAccuracyOnCleanImages) {
  TagDetector detector;
  Accuracy acc;
  for (const auto& [t, bg] : acceptance_poses()) {
    ++acc.total;
    const auto dets = detector.detect(render({t}, bg));
    ASSERT_EQ(dets.size(), 1u) << "pose " << acc.total;
    EXPECT_EQ(dets[0].id, kTagId);
    EXPECT_EQ(dets[0].hamming, 0);
    // det->c is the homography's image of the tag centre = the diagonals' intersection.
    EXPECT_LT((diagonal_intersection(dets[0].corners) - dets[0].centre).norm(), 1e-6);
    add(acc, t, dets[0].centre, dets[0].corners, dets[0].decision_margin);
  }
  print("TagDetector, clean, after correction", acc);
  ASSERT_GE(acc.total, 60);
  EXPECT_LE(acc.centre.rms(), 0.15);
  EXPECT_LE(std::abs(acc.centre.mean().x()), 0.05);
  EXPECT_LE(std::abs(acc.centre.mean().y()), 0.05);
  // Corners: measured 2026-12-21 rms 0.048-0.053 px, |mean| up to 0.0066 px; held to 0.06 px rms
  // (+14 %) and 0.01 px |mean| (+50 %, a bias this small is within the sample's own error), to catch
  // an order or offset slip.
  for (int q = 0; q < 4; ++q) {
    EXPECT_LE(acc.corners[q].rms(), 0.06) << "corner " << q;
    EXPECT_LE(acc.corners[q].mean().norm(), 0.01) << "corner " << q;
  }
}

// Half the tag (white border included) hidden by a rectangle: no detection, whatever libapriltag
// itself would decode.
TEST(TagDetector, HalfHiddenTagGivesNoDetection) {
  TagDetector detector;
  int raw_decodes = 0, cases = 0;
  const auto poses = test_support::make_poses({.count = 8, .seed = 21}, kTagId);
  for (const SynthTag& t : poses) {
    // Halves in tag coordinates (the tag spans [0, 10]²), a little beyond the outer border.
    const std::array<std::array<Eigen::Vector2d, 2>, 4> halves = {{{{{-1, -1}, {11, 5}}},
                                                                   {{{-1, 5}, {11, 11}}},
                                                                   {{{-1, -1}, {5, 11}}},
                                                                   {{{5, -1}, {11, 11}}}}};
    for (const auto& h : halves) {
      for (double dn : {20.0, 128.0, 235.0}) {
        SynthQuad occ;
        occ.dn = dn;
        const Eigen::Vector2d a = h[0], b = h[1];
        const std::array<Eigen::Vector2d, 4> q = {a, Eigen::Vector2d(b.x(), a.y()), b,
                                                  Eigen::Vector2d(a.x(), b.y())};
        for (int k = 0; k < 4; ++k) occ.corners[k] = test_support::apply_h(t.H_image_tag, q[k]);
        const GrayImage img = render({t}, 128.0, {occ});
        ++cases;
        raw_decodes += int(raw_apriltag(img).size());
        EXPECT_TRUE(detector.detect(img).empty()) << "occluder dn " << dn;
      }
    }
  }
  std::cout << "[half hidden] " << cases << " cases, raw libapriltag decodes (<= 2 bits) "
            << raw_decodes << ", TagDetector detections 0 expected\n";
}

// libapriltag 3.3 is translation-covariant only to float precision: the same tag moved by whole
// pixels gives coordinates that differ by ~1e-5 px (its quad fitting uses float). The measurement
// behind the ROI tolerance below.
TEST(TagDetector, IntegerShiftMovesDetectionByTheShift) {
  TagDetector detector;
  double max_diff = 0;
  for (const SynthTag& t0 : test_support::make_poses({.count = 8, .seed = 31}, kTagId)) {
    for (int s : {1, 3, 4, 16, 37}) {
      // Towards the image centre, so the tag stays inside.
      const Eigen::Vector2d c = test_support::true_centre(t0);
      const Eigen::Vector2d shift(c.x() < 320 ? s : -s, c.y() < 240 ? s : -s);
      SynthTag t = t0;
      Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
      T.topRightCorner<2, 1>() = shift;
      t.H_image_tag = T * t0.H_image_tag;
      const auto a = detector.detect(render({t0}));
      const auto b = detector.detect(render({t}));
      ASSERT_EQ(a.size(), 1u);
      ASSERT_EQ(b.size(), 1u);
      max_diff = std::max(max_diff, (b[0].centre - shift - a[0].centre).norm());
    }
  }
  std::cout << "[shift] max |detect(shifted) - shift - detect| " << std::scientific << max_diff
            << std::defaultfloat << " px\n";
  EXPECT_LE(max_diff, 1e-4);
}

// libapriltag 3.3 with quad_decimate 1 and quad_sigma > 0 blurs the image it is given in place:
// the reason TagDetector hands it a copy.
TEST(TagDetector, LibapriltagBlursItsInputInPlaceButDetectDoesNot) {
  const auto t = test_support::make_poses({.count = 1, .seed = 51}, kTagId)[0];
  GrayImage img = render({t});
  const GrayImage before = img;
  std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> fam(tag36h11_create(),
                                                                       tag36h11_destroy);
  std::unique_ptr<apriltag_detector_t, void (*)(apriltag_detector_t*)> td(
      apriltag_detector_create(), apriltag_detector_destroy);
  apriltag_detector_add_family_bits(td.get(), fam.get(), 0);
  td->nthreads = 1;
  td->quad_decimate = 1.0f;
  td->quad_sigma = 0.8f;
  image_u8_t view{img.width, img.height, img.width, img.pixels.data()};
  apriltag_detections_destroy(apriltag_detector_detect(td.get(), &view));
  EXPECT_NE(img.pixels, before.pixels) << "libapriltag no longer writes to its input";

  GrayImage img2 = before;
  EXPECT_EQ(TagDetector().detect(img2).size(), 1u);
  EXPECT_EQ(img2.pixels, before.pixels);
}

// With an ROI that contains the tag (any offset, not aligned to anything), the same coordinates
// to libapriltag's float precision (1e-4 px, see IntegerShiftMovesDetectionByTheShift).
TEST(TagDetector, RoiMatchesFullFrame) {
  TagDetector detector;
  test_support::Uniform rnd(99);
  double max_diff = 0;
  for (const SynthTag& t : test_support::make_poses({.count = 20, .seed = 31}, kTagId)) {
    const GrayImage img = render({t});
    const auto full = detector.detect(img);
    ASSERT_EQ(full.size(), 1u);
    Eigen::Vector2d lo = full[0].corners[0], hi = full[0].corners[0];
    for (const auto& p : full[0].corners) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    // The whole tag (white border: 1/8 of the black side beyond it) plus 0..20 px.
    const double border = (hi - lo).maxCoeff() / 8.0 + 1.0;
    const int x0 = std::max(0, int(std::floor(lo.x() - border - rnd(0, 20))));
    const int y0 = std::max(0, int(std::floor(lo.y() - border - rnd(0, 20))));
    const int x1 = std::min(img.width, int(std::ceil(hi.x() + border + rnd(0, 20))));
    const int y1 = std::min(img.height, int(std::ceil(hi.y() + border + rnd(0, 20))));
    const auto sub = detector.detect(img, Roi{x0, y0, x1 - x0, y1 - y0});
    ASSERT_EQ(sub.size(), 1u) << "roi " << x0 << "," << y0 << " " << x1 - x0 << "x" << y1 - y0;
    max_diff = std::max(max_diff, (sub[0].centre - full[0].centre).norm());
    for (int q = 0; q < 4; ++q)
      max_diff = std::max(max_diff, (sub[0].corners[q] - full[0].corners[q]).norm());
  }
  std::cout << "[roi] max |roi - full| over centres and corners: " << std::scientific << max_diff
            << std::defaultfloat << " px\n";
  EXPECT_LE(max_diff, 1e-4);
}

TEST(TagDetector, RoiExcludingOrCuttingTheTagFindsNothing) {
  TagDetector detector;
  for (const SynthTag& t : test_support::make_poses({.count = 10, .seed = 41}, kTagId)) {
    const GrayImage img = render({t});
    const Eigen::Vector2d c = test_support::true_centre(t);
    const int cx = int(c.x()), cy = int(c.y());
    // Beside the tag, left or right of it.
    const auto corners = test_support::true_corners(t);
    double xmin = 1e9, xmax = -1e9;
    for (const auto& p : corners) {
      xmin = std::min(xmin, p.x());
      xmax = std::max(xmax, p.x());
    }
    EXPECT_TRUE(detector.detect(img, Roi{0, 0, int(xmin) - 2, img.height}).empty());
    EXPECT_TRUE(detector.detect(img, Roi{int(xmax) + 2, 0, img.width, img.height}).empty());
    // Through the tag's centre: at most half the tag inside.
    EXPECT_TRUE(detector.detect(img, Roi{0, 0, cx, img.height}).empty());
    EXPECT_TRUE(detector.detect(img, Roi{0, cy, img.width, img.height - cy}).empty());
    // Outside the image altogether, and empty.
    EXPECT_TRUE(detector.detect(img, Roi{img.width, 0, 50, 50}).empty());
    EXPECT_TRUE(detector.detect(img, Roi{10, 10, 0, 0}).empty());
  }
}

// Images and windows too small for a tag find nothing (libapriltag itself would crash or hang on
// some of them).
TEST(TagDetector, TinyImagesAndWindowsFindNothing) {
  TagDetector detector;
  for (const auto& [w, h] : {std::pair{1, 1}, {2, 2}, {2, 3}, {100, 1}, {100, 2}, {1, 100}, {7, 7}})
    EXPECT_TRUE(detector.detect(GrayImage(w, h, 200)).empty()) << w << " x " << h;
  const auto t = test_support::make_poses({.count = 1, .seed = 61}, kTagId)[0];
  const GrayImage img = render({t});
  EXPECT_TRUE(detector.detect(img, Roi{img.width - 2, img.height - 2, 10, 10}).empty());
  EXPECT_TRUE(detector.detect(img, Roi{0, 0, img.width, 2}).empty());
  EXPECT_EQ(detector.detect(img).size(), 1u);  // the same detector still finds the tag
}

TEST(TagDetector, ExpectedIdFilter) {
  const auto t = test_support::make_poses({.count = 1, .seed = 51}, kTagId)[0];
  const GrayImage img = render({t});
  TagDetectorOptions wrong;
  wrong.expected_id = kTagId + 1;
  EXPECT_TRUE(TagDetector(wrong).detect(img).empty());
  TagDetectorOptions right;
  right.expected_id = kTagId;
  const auto dets = TagDetector(right).detect(img);
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_EQ(dets[0].id, kTagId);
}

TEST(TagDetector, TwoTagsBothFound) {
  auto a =
      test_support::make_poses({.count = 1, .seed = 61, .max_side_px = 60, .width = 300}, 3)[0];
  auto b =
      test_support::make_poses({.count = 1, .seed = 62, .max_side_px = 60, .width = 300}, 42)[0];
  Eigen::Matrix3d shift = Eigen::Matrix3d::Identity();
  shift(0, 2) = 330;
  b.H_image_tag = shift * b.H_image_tag;
  const auto dets = TagDetector().detect(render({a, b}));
  ASSERT_EQ(dets.size(), 2u);
  for (const auto& d : dets) {
    const SynthTag& t = d.id == 3 ? a : b;
    EXPECT_TRUE(d.id == 3 || d.id == 42);
    EXPECT_LT((d.centre - test_support::true_centre(t)).norm(), 0.3);
  }
}

// The decision margin follows the tag's contrast (~0.85 x white-black): the measurement behind
// min_decision_margin's default of 30, i.e. tags of >= ~40 DN contrast are accepted.
TEST(TagDetector, DecisionMarginFollowsContrast) {
  TagDetectorOptions all;
  all.min_decision_margin = 0;
  TagDetector detector(all);
  const auto poses = test_support::make_poses({.count = 16, .seed = 71}, kTagId);
  for (double contrast : {215.0, 100.0, 50.0, 40.0, 25.0}) {
    double min_margin = 1e300, max_margin = 0;
    int found = 0;
    for (SynthTag t : poses) {
      t.black_dn = 128.0 - contrast / 2;
      t.white_dn = 128.0 + contrast / 2;
      const auto dets = detector.detect(render({t}));
      if (dets.size() != 1) continue;
      ++found;
      min_margin = std::min(min_margin, dets[0].decision_margin);
      max_margin = std::max(max_margin, dets[0].decision_margin);
    }
    std::cout << "[margin] contrast " << contrast << " DN: found " << found << "/" << poses.size()
              << ", margin " << min_margin << " .. " << max_margin << "\n";
    if (contrast >= 40) {
      EXPECT_EQ(found, int(poses.size()));
      EXPECT_GE(min_margin, TagDetectorOptions{}.min_decision_margin);
    }
  }
}

TEST(TagDetector, OptionsAreValidated) {
  TagDetectorOptions o;
  o.max_hamming = 2;
  EXPECT_THROW(TagDetector{o}, std::invalid_argument);
  o = {};
  o.quad_decimate = 0.5;
  EXPECT_THROW(TagDetector{o}, std::invalid_argument);
  o = {};
  o.expected_id = 587;
  EXPECT_THROW(TagDetector{o}, std::invalid_argument);
  EXPECT_THROW(TagDetector().detect(GrayImage{}), std::invalid_argument);
}

TEST(TagDetector, MovedDetectorStillDetects) {
  const auto t = test_support::make_poses({.count = 1, .seed = 81}, kTagId)[0];
  const GrayImage img = render({t});
  TagDetector a;
  TagDetector b(std::move(a));
  TagDetector c;
  c = std::move(b);
  EXPECT_EQ(c.detect(img).size(), 1u);
}

}  // namespace
}  // namespace sm7::vision
