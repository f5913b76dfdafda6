// SensorModel on a region of an image (what a look with a predicted search exposes): the pixels
// of a window come out exactly as in the whole frame when the region is region_for(window), with
// and without blur, whatever the rest of the image holds; and the detector's search window is what
// it reads.
#include <gtest/gtest.h>

#include <vector>

#include "core/random.hpp"
#include "vision/sensor_model.hpp"
#include "vision/tag_detector.hpp"

namespace sm7::vision {
namespace {

// A textured 8-bit frame: smooth gradients plus hard-edged blocks, every grey level present.
GrayImage scene_like(int w, int h, std::uint64_t seed) {
  CounterRng rng(seed);
  GrayImage img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.at(x, y) = static_cast<std::uint8_t>((x * 3 + y * 5) % 256);
  for (int k = 0; k < 40; ++k) {
    const int x0 = static_cast<int>(rng.uniform() * w), y0 = static_cast<int>(rng.uniform() * h);
    const int v = static_cast<int>(rng.uniform() * 256);
    for (int y = y0; y < std::min(h, y0 + 37); ++y)
      for (int x = x0; x < std::min(w, x0 + 29); ++x) img.at(x, y) = static_cast<std::uint8_t>(v);
  }
  return img;
}

std::vector<PixelRect> windows(int w, int h, CounterRng& rng) {
  std::vector<PixelRect> out = {{0, 0, w, h},     {0, 0, 50, 50},     {w - 50, h - 50, 50, 50},
                                {1, 3, 163, 163}, {w - 163, 0, 163, 7}, {5, h - 1, 3, 1}};
  for (int k = 0; k < 30; ++k) {
    const int ww = 1 + static_cast<int>(rng.uniform() * 200);
    const int hh = 1 + static_cast<int>(rng.uniform() * 200);
    out.push_back({static_cast<int>(rng.uniform() * (w - ww + 1)),
                   static_cast<int>(rng.uniform() * (h - hh + 1)), ww, hh});
  }
  return out;
}

void expect_window_matches_whole_frame(const SensorModelParams& params) {
  const SensorModel model(params);
  const int w = 640, h = 480;
  const GrayImage ideal = scene_like(w, h, 7);
  const std::uint64_t seed = 1234;
  const GrayImage whole = model.apply(ideal, seed);
  CounterRng rng(99);
  for (const PixelRect& window : windows(w, h, rng)) {
    const PixelRect region = model.region_for(window, w, h);
    // region holds the window
    ASSERT_LE(region.x, window.x);
    ASSERT_LE(region.y, window.y);
    ASSERT_GE(region.x + region.width, window.x + window.width);
    ASSERT_GE(region.y + region.height, window.y + window.height);
    // Only the region is "rendered": the rest holds something else entirely.
    GrayImage partial(w, h, 77);
    for (int y = region.y; y < region.y + region.height; ++y)
      for (int x = region.x; x < region.x + region.width; ++x) partial.at(x, y) = ideal.at(x, y);
    model.apply_in_place(partial, seed, region);
    int differing = 0;
    for (int y = window.y; y < window.y + window.height; ++y)
      for (int x = window.x; x < window.x + window.width; ++x)
        differing += partial.at(x, y) != whole.at(x, y) ? 1 : 0;
    EXPECT_EQ(differing, 0) << "window " << window.width << "x" << window.height << " at ("
                            << window.x << ", " << window.y << "), blur "
                            << params.defocus_blur_sigma_px;
    // Nothing outside the region was touched.
    int touched = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const bool inside = x >= region.x && x < region.x + region.width && y >= region.y &&
                            y < region.y + region.height;
        touched += !inside && partial.at(x, y) != 77 ? 1 : 0;
      }
    EXPECT_EQ(touched, 0);
  }
}

TEST(SensorModelRegion, WindowEqualsTheWholeFrameWithoutBlur) {
  expect_window_matches_whole_frame({});
}

TEST(SensorModelRegion, WindowEqualsTheWholeFrameWithBlur) {
  for (double sigma : {0.5, 0.8, 1.7}) {
    SensorModelParams p;
    p.defocus_blur_sigma_px = sigma;
    expect_window_matches_whole_frame(p);
  }
}

TEST(SensorModelRegion, RegionIsTheWindowWithoutBlurAndWholeRowsWithIt) {
  const PixelRect window{100, 50, 60, 40};
  EXPECT_EQ(SensorModel().region_for(window, 640, 480), window);
  EXPECT_EQ(SensorModel().region_for({-5, -5, 20, 20}, 640, 480), (PixelRect{0, 0, 15, 15}));
  SensorModelParams p;
  p.defocus_blur_sigma_px = 1.0;  // OpenCV's float kernel: 9 taps, radius 4
  EXPECT_EQ(SensorModel(p).region_for(window, 640, 480), (PixelRect{0, 46, 640, 48}));
  EXPECT_EQ(SensorModel(p).region_for({0, 2, 10, 10}, 640, 480), (PixelRect{0, 0, 640, 16}));
}

TEST(SearchWindow, TheClippedRoiGrownOntoTheFourPixelGrid) {
  EXPECT_EQ(search_window({10, 7, 50, 50}, 640, 480), (Roi{8, 4, 52, 53}));
  EXPECT_EQ(search_window({-10, -7, 50, 50}, 640, 480), (Roi{0, 0, 40, 43}));
  EXPECT_EQ(search_window({630, 470, 50, 50}, 640, 480), (Roi{628, 468, 12, 12}));
  EXPECT_TRUE(search_window({700, 0, 50, 50}, 640, 480).empty());
}

}  // namespace
}  // namespace sm7::vision
