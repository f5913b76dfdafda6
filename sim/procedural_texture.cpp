#include "sim/procedural_texture.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/random.hpp"

namespace sm7::sim {
namespace {

constexpr struct {
  TextureKind kind;
  const char* name;
} kKinds[] = {{TextureKind::kChecker, "checker"},
              {TextureKind::kStripes, "stripes"},
              {TextureKind::kGradient, "gradient"},
              {TextureKind::kNoise, "noise"}};

double smooth(double t) {
  return t * t * (3.0 - 2.0 * t);
}

// Value noise: random values on a lattice `period` px apart (wrapping, so the texture tiles),
// interpolated with a smoothstep; in [0, 1].
class ValueNoise {
 public:
  ValueNoise(std::uint64_t seed, double period_px)
      : cells_(std::max(1, static_cast<int>(std::lround(kTextureSidePx / period_px)))) {
    CounterRng rng(seed);
    values_.resize(static_cast<std::size_t>(cells_) * cells_);
    for (double& v : values_) v = rng.uniform();
  }
  double at(double x, double y) const {
    const double u = x * cells_ / kTextureSidePx, v = y * cells_ / kTextureSidePx;
    const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
    const double fu = smooth(u - i), fv = smooth(v - j);
    const double a = value(i, j), b = value(i + 1, j), c = value(i, j + 1), d = value(i + 1, j + 1);
    return (a * (1 - fu) + b * fu) * (1 - fv) + (c * (1 - fu) + d * fu) * fv;
  }

 private:
  double value(int i, int j) const {
    i = ((i % cells_) + cells_) % cells_, j = ((j % cells_) + cells_) % cells_;
    return values_[static_cast<std::size_t>(j) * cells_ + i];
  }
  int cells_;
  std::vector<double> values_;
};

}  // namespace

std::string texture_kind_name(TextureKind kind) {
  for (const auto& k : kKinds)
    if (k.kind == kind) return k.name;
  return "checker";
}

bool parse_texture_kind(const std::string& name, TextureKind& kind) {
  for (const auto& k : kKinds) {
    if (name == k.name) {
      kind = k.kind;
      return true;
    }
  }
  return false;
}

std::vector<std::uint8_t> procedural_texture_rgb(const TextureParams& p) {
  if (!(p.period_px >= 1.0)) throw std::invalid_argument("a texture period of at least 1 px");
  const int n = kTextureSidePx;
  const double angle = p.angle_deg * std::numbers::pi / 180.0;
  const double cx = std::cos(angle), cy = std::sin(angle);
  const ValueNoise noise(p.seed, p.period_px);
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(n) * n * 3);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double px = x + 0.5, py = y + 0.5;  // pixel centres
      double t = 0.0;                           // 0: colour a, 1: colour b
      switch (p.kind) {
        case TextureKind::kChecker:
          t = static_cast<double>((static_cast<long>(std::floor(px / p.period_px)) +
                                   static_cast<long>(std::floor(py / p.period_px))) &
                                  1);
          break;
        case TextureKind::kStripes:
          t = static_cast<double>(
              static_cast<long>(std::floor((px * cx + py * cy) / p.period_px)) & 1);
          break;
        case TextureKind::kGradient: {
          // Across the texture along the direction, from one corner's projection to the other's.
          const double lo = std::min({0.0, n * cx, n * cy, n * (cx + cy)});
          const double hi = std::max({0.0, n * cx, n * cy, n * (cx + cy)});
          t = ((px * cx + py * cy) - lo) / (hi - lo);
          break;
        }
        case TextureKind::kNoise:
          t = noise.at(px, py);
          break;
      }
      for (int ch = 0; ch < 3; ++ch) {
        const double v = p.colour_a[ch] + (p.colour_b[ch] - p.colour_a[ch]) * t;
        rgb[(static_cast<std::size_t>(y) * n + x) * 3 + ch] =
            static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
      }
    }
  }
  return rgb;
}

std::vector<std::uint8_t> procedural_texture_png(const TextureParams& p) {
  std::vector<std::uint8_t> rgb = procedural_texture_rgb(p);
  const cv::Mat view(kTextureSidePx, kTextureSidePx, CV_8UC3, rgb.data());
  cv::Mat bgr;
  cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", bgr, png)) throw std::runtime_error("texture PNG encoding failed");
  return png;
}

}  // namespace sm7::sim
