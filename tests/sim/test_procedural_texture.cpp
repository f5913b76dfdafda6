// The procedural textures of domain randomization against their definitions, pixel by pixel:
// checker and stripes alternate the two colours with the period, a gradient runs from one colour to
// the other, value noise stays between them, depends on its seed alone and tiles; the PNG holds the
// same pixels.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "sim/procedural_texture.hpp"

namespace sm7::sim {
namespace {

constexpr int n = kTextureSidePx;

std::array<int, 3> at(const std::vector<std::uint8_t>& rgb, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * n + x) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}
std::array<int, 3> bytes(const Eigen::Vector3d& c) {
  return {static_cast<int>(std::lround(255 * c[0])), static_cast<int>(std::lround(255 * c[1])),
          static_cast<int>(std::lround(255 * c[2]))};
}

TextureParams params(TextureKind kind) {
  TextureParams p;
  p.kind = kind;
  p.colour_a = {0.1, 0.5, 0.9};
  p.colour_b = {0.8, 0.2, 0.4};
  p.period_px = 16;
  p.seed = 7;
  return p;
}

TEST(ProceduralTexture, CheckerAndStripesAlternateWithThePeriod) {
  const TextureParams p = params(TextureKind::kChecker);
  const auto checker = procedural_texture_rgb(p);
  ASSERT_EQ(checker.size(), static_cast<std::size_t>(n) * n * 3);
  for (int y = 0; y < n; y += 5)
    for (int x = 0; x < n; x += 3)
      EXPECT_EQ(at(checker, x, y), bytes((x / 16 + y / 16) % 2 ? p.colour_b : p.colour_a))
          << x << "," << y;
  TextureParams s = params(TextureKind::kStripes);  // angle 0: across x
  const auto stripes = procedural_texture_rgb(s);
  for (int y = 0; y < n; y += 7)
    for (int x = 0; x < n; ++x)
      EXPECT_EQ(at(stripes, x, y), bytes((x / 16) % 2 ? s.colour_b : s.colour_a)) << x;
  s.angle_deg = 90;  // across y
  const auto turned = procedural_texture_rgb(s);
  for (int y = 0; y < n; ++y) EXPECT_EQ(at(turned, 3, y), at(stripes, y, 3)) << y;
}

TEST(ProceduralTexture, GradientRunsFromOneColourToTheOther) {
  const TextureParams p = params(TextureKind::kGradient);
  const auto g = procedural_texture_rgb(p);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(at(g, 0, 10)[c], 255 * p.colour_a[c], 2);
    EXPECT_NEAR(at(g, n - 1, 10)[c], 255 * p.colour_b[c], 2);
  }
  for (int x = 1; x < n; ++x) {
    EXPECT_EQ(at(g, x, 0), at(g, x, n - 1));  // constant across the direction
    // Monotonic from a towards b in every channel.
    for (int c = 0; c < 3; ++c)
      EXPECT_GE((at(g, x, 0)[c] - at(g, x - 1, 0)[c]) * (p.colour_b[c] - p.colour_a[c]), 0);
  }
}

TEST(ProceduralTexture, NoiseStaysBetweenTheColoursDependsOnItsSeedAndTiles) {
  TextureParams p = params(TextureKind::kNoise);
  const auto a = procedural_texture_rgb(p);
  EXPECT_EQ(a, procedural_texture_rgb(p));
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_GE(at(a, x, y)[c], std::min(bytes(p.colour_a)[c], bytes(p.colour_b)[c]));
        EXPECT_LE(at(a, x, y)[c], std::max(bytes(p.colour_a)[c], bytes(p.colour_b)[c]));
      }
    }
  }
  // Tiles: the last column continues into the first no less smoothly than neighbours inside do.
  int inside = 0, across = 0;
  for (int y = 0; y < n; ++y) {
    for (int x = 1; x < n; ++x) inside = std::max(inside, std::abs(at(a, x, y)[0] - at(a, x - 1, y)[0]));
    across = std::max(across, std::abs(at(a, n - 1, y)[0] - at(a, 0, y)[0]));
  }
  EXPECT_LE(across, inside + 1);
  p.seed = 8;
  EXPECT_NE(a, procedural_texture_rgb(p));
  // Not flat: the lattice's values spread over most of the range between the colours.
  int lo = 255, hi = 0;
  for (std::size_t i = 0; i < a.size(); i += 3) lo = std::min<int>(lo, a[i]), hi = std::max<int>(hi, a[i]);
  EXPECT_GT(hi - lo, 0.5 * std::abs(bytes(p.colour_a)[0] - bytes(p.colour_b)[0]));
}

TEST(ProceduralTexture, PngHoldsTheSamePixelsAndNamesParse) {
  for (TextureKind kind :
       {TextureKind::kChecker, TextureKind::kStripes, TextureKind::kGradient, TextureKind::kNoise}) {
    const TextureParams p = params(kind);
    const auto png = procedural_texture_png(p);
    const cv::Mat bgr = cv::imdecode(png, cv::IMREAD_COLOR);
    ASSERT_EQ(bgr.rows, n);
    ASSERT_EQ(bgr.cols, n);
    const auto rgb = procedural_texture_rgb(p);
    for (int y = 0; y < n; y += 11)
      for (int x = 0; x < n; x += 13) {
        const cv::Vec3b v = bgr.at<cv::Vec3b>(y, x);
        EXPECT_EQ(at(rgb, x, y), (std::array<int, 3>{v[2], v[1], v[0]}));
      }
    TextureKind back;
    ASSERT_TRUE(parse_texture_kind(texture_kind_name(kind), back));
    EXPECT_EQ(back, kind);
  }
  TextureKind k;
  EXPECT_FALSE(parse_texture_kind("marble", k));
}

}  // namespace
}  // namespace sm7::sim
