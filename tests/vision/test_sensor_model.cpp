// SensorModel: determinism, noise statistics against the model's predicted sigma, quantisation,
// blur, and the tag detector's accuracy on noisy images (reported).
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <stdexcept>

#include <Eigen/Core>

#include "support_tag_synth.hpp"
#include "vision/sensor_model.hpp"
#include "vision/tag_detector.hpp"

namespace sm7::vision {
namespace {

struct Moments {
  double mean = 0, sd = 0;
};

Moments moments(const GrayImage& img) {
  double s = 0, s2 = 0;
  for (std::uint8_t v : img.pixels) {
    s += v;
    s2 += double(v) * v;
  }
  const double n = double(img.pixels.size());
  return {s / n, std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)))};
}

TEST(SensorModel, SameSeedSameBytesDifferentSeedDifferentNoise) {
  const GrayImage flat(640, 480, 128);
  const SensorModel model;
  const GrayImage a = model.apply(flat, 42);
  const GrayImage b = model.apply(flat, 42);
  const GrayImage c = model.apply(flat, 43);
  EXPECT_EQ(a.pixels, b.pixels);
  int differ = 0;
  for (std::size_t k = 0; k < a.pixels.size(); ++k) differ += a.pixels[k] != c.pixels[k];
  // sigma ~1.6 DN: two independent draws round to different levels most of the time.
  EXPECT_GT(differ, int(a.pixels.size() / 2));
  GrayImage d = flat;
  model.apply_in_place(d, 42);
  EXPECT_EQ(d.pixels, a.pixels);
}

// A flat image's measured std vs the model: quantisation adds 1/12 DN² of variance (sigma >~ 1 DN
// dithers it), and 307 200 samples give a relative std error of sigma of 1/sqrt(2n) = 0.13 %; hold
// 3 % (quantisation makes the 1/12 term only approximate for sigma ~1).
TEST(SensorModel, FlatImageNoiseMatchesPredictedSigma) {
  for (const SensorModelParams& p :
       {SensorModelParams{}, SensorModelParams{2.0, 0.0, 0.0}, SensorModelParams{0.5, 0.05, 0.0},
        SensorModelParams{1.0, 0.0125, 1.5}}) {
    const SensorModel model(p);
    for (std::uint8_t level : {std::uint8_t(30), std::uint8_t(128), std::uint8_t(220)}) {
      const Moments m = moments(model.apply(GrayImage(640, 480, level), 7));
      const double predicted = std::sqrt(std::pow(model.predicted_sigma_dn(level), 2) + 1.0 / 12);
      std::cout << std::fixed << std::setprecision(3) << "[noise] read " << p.read_noise_sigma_dn
                << " gain " << p.shot_noise_gain_dn << " blur " << p.defocus_blur_sigma_px
                << " level " << int(level) << ": mean " << m.mean << ", std " << m.sd << " (model "
                << predicted << ")\n";
      EXPECT_NEAR(m.sd, predicted, 0.03 * predicted);
      EXPECT_NEAR(m.mean, level, 0.02);  // zero-mean noise: 5 standard errors
    }
  }
}

TEST(SensorModel, NoNoiseIsIdentity) {
  GrayImage img(64, 48);
  for (std::size_t k = 0; k < img.pixels.size(); ++k) img.pixels[k] = std::uint8_t(k * 37 % 256);
  EXPECT_EQ(SensorModel({0.0, 0.0, 0.0}).apply(img, 1).pixels, img.pixels);
}

// Output stays in [0, 255] and saturates at the ends: a black pixel with noise sigma 20 DN
// is clipped at 0 about half the time, and never wraps around to bright values.
TEST(SensorModel, QuantisationClipsToEightBits) {
  const SensorModel model({20.0, 0.0, 0.0});
  for (std::uint8_t level : {std::uint8_t(0), std::uint8_t(255)}) {
    const GrayImage out = model.apply(GrayImage(640, 480, level), 3);
    int at_end = 0, far = 0;
    for (std::uint8_t v : out.pixels) {
      at_end += v == level;
      far += std::abs(int(v) - int(level)) > 120;  // > 6 sigma: a wrap-around
    }
    const double frac = double(at_end) / double(out.pixels.size());
    std::cout << "[clip] level " << int(level) << ": fraction at the end " << frac << "\n";
    EXPECT_NEAR(frac, 0.51, 0.02);  // P(z < 0.025) for the rounding at the boundary
    EXPECT_EQ(far, 0);
  }
}

// Blur conserves the image's mean (reflecting borders, round-to-nearest): within 0.05 DN.
TEST(SensorModel, BlurPreservesMean) {
  const auto poses = test_support::make_poses({.count = 3, .seed = 9}, 7);
  test_support::SynthScene scene;
  scene.tags = poses;
  scene.background_dn = 100;
  const GrayImage ideal = test_support::render_exact(scene);
  for (double sigma : {0.7, 1.5, 3.0}) {
    const GrayImage out = SensorModel({0.0, 0.0, sigma}).apply(ideal, 1);
    const double before = moments(ideal).mean, after = moments(out).mean;
    std::cout << "[blur] sigma " << sigma << ": mean " << before << " -> " << after << ", std "
              << moments(ideal).sd << " -> " << moments(out).sd << "\n";
    EXPECT_NEAR(after, before, 0.05);
    EXPECT_LT(moments(out).sd, moments(ideal).sd);  // and it does blur
  }
}

TEST(SensorModel, ParamsAreValidated) {
  EXPECT_THROW(SensorModel({-1.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(SensorModel({1.0, -0.1, 0.0}), std::invalid_argument);
  EXPECT_THROW(SensorModel({1.0, 0.0, NAN}), std::invalid_argument);
}

// The detector on images with the default noise: accuracy reported; detection must succeed on
// most poses (>= 95 %).
TEST(SensorModel, DetectorAccuracyWithDefaultNoise) {
  struct Case {
    const char* name;
    SensorModelParams params;
  };
  for (const Case& c :
       {Case{"default noise", {}}, Case{"default noise + blur 1.0", {1.0, 0.0125, 1.0}},
        Case{"3x read noise", {3.0, 0.0125, 0.0}}}) {
    const SensorModel model(c.params);
    TagDetector detector;
    test_support::ErrorStats err;
    int total = 0, found = 0;
    double min_margin = 1e300;
    for (const auto& t : test_support::make_poses({.count = 64, .seed = 11}, 7)) {
      test_support::SynthScene scene;
      scene.tags = {t};
      const GrayImage img = model.apply(test_support::render_exact(scene), std::uint64_t(total));
      ++total;
      const auto dets = detector.detect(img);
      if (dets.size() != 1) continue;
      ++found;
      min_margin = std::min(min_margin, dets[0].decision_margin);
      err.add(dets[0].centre - test_support::true_centre(t));
    }
    std::cout << std::fixed << std::setprecision(4) << "[" << c.name << "] detected " << found
              << "/" << total << ", centre mean (" << err.mean().x() << ", " << err.mean().y()
              << ") rms " << err.rms() << " max " << err.max_norm << " px, min margin "
              << min_margin << "\n";
    EXPECT_GE(found, total * 95 / 100);
  }
}

// ROI and full-frame detection agree on noisy images too (where libapriltag's local threshold
// matters): to 1e-4 px, its float precision (see test_tag_detector.cpp).
TEST(SensorModel, DetectorRoiMatchesFullFrameOnNoisyImages) {
  const SensorModel model({3.0, 0.0125, 0.0});
  TagDetector detector;
  test_support::Uniform rnd(5);
  double max_diff = 0;
  int k = 0;
  for (const auto& t : test_support::make_poses({.count = 20, .seed = 13}, 7)) {
    test_support::SynthScene scene;
    scene.tags = {t};
    const GrayImage img = model.apply(test_support::render_exact(scene), std::uint64_t(++k));
    const auto full = detector.detect(img);
    ASSERT_EQ(full.size(), 1u);
    Eigen::Vector2d lo = full[0].corners[0], hi = lo;
    for (const auto& p : full[0].corners) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const double border = (hi - lo).maxCoeff() / 8.0 + 1.0;
    const int x0 = std::max(0, int(std::floor(lo.x() - border - rnd(0, 12))));
    const int y0 = std::max(0, int(std::floor(lo.y() - border - rnd(0, 12))));
    const int x1 = std::min(img.width, int(std::ceil(hi.x() + border + rnd(0, 12))));
    const int y1 = std::min(img.height, int(std::ceil(hi.y() + border + rnd(0, 12))));
    const auto sub = detector.detect(img, Roi{x0, y0, x1 - x0, y1 - y0});
    ASSERT_EQ(sub.size(), 1u);
    max_diff = std::max(max_diff, (sub[0].centre - full[0].centre).norm());
  }
  std::cout << "[roi, noisy] max |roi - full| centre " << std::scientific << max_diff
            << std::defaultfloat << " px\n";
  EXPECT_LE(max_diff, 1e-4);
}

}  // namespace
}  // namespace sm7::vision
