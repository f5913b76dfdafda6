#include "vision/sensor_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/random.hpp"
#include "core/seeds.hpp"

namespace sm7::vision {
namespace {

[[noreturn]] void bad_param(const std::string& name, double value, const std::string& expected) {
  std::ostringstream msg;
  msg << "SensorModelParams." << name << " = " << value << ": expected " << expected;
  throw std::invalid_argument(msg.str());
}

// A fast standard normal: 16 random bits index the normal's quantiles at (k + 0.5) / 2^16, scaled
// to unit variance (tails cut at 4.3 sigma: irrelevant for 8-bit sensor noise).
constexpr int kNormalBits = 16;
using NormalTable = std::array<float, 1u << kNormalBits>;

const NormalTable& normal_table() {
  static const NormalTable table = [] {
    NormalTable t{};
    std::vector<double> q(t.size());
    double sum_sq = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      q[k] = inverse_normal_cdf((static_cast<double>(k) + 0.5) / static_cast<double>(t.size()));
      sum_sq += q[k] * q[k];
    }
    const double scale = 1.0 / std::sqrt(sum_sq / static_cast<double>(t.size()));
    for (std::size_t k = 0; k < t.size(); ++k) t[k] = static_cast<float>(q[k] * scale);
    return t;
  }();
  return table;
}

std::uint8_t quantise(double v) {
  return static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0) + 0.5);
}

// Pixel k's noise: counter-based, four 16-bit draws per 64-bit hash of (seed, k / 4); draw k & 3
// of that hash. Any order of k gives each pixel the same draw.
struct NoiseStream {
  std::uint64_t key;
  const NormalTable& table = normal_table();
  std::uint64_t block = ~std::uint64_t{0};
  std::uint64_t bits = 0;

  float z(std::size_t k) {
    const std::uint64_t b = static_cast<std::uint64_t>(k) >> 2;
    if (b != block) block = b, bits = mix64(key ^ b * 0xd1b54a32d192ed03ULL);
    return table[(bits >> (kNormalBits * (k & 3u))) & 0xffffu];
  }
};

// OpenCV's kernel size for a float image's Gaussian of sigma (cv::getGaussianKernel through
// cv::GaussianBlur with Size(0, 0): cvRound(sigma * 4 * 2 + 1) | 1): the blur reads this many
// pixels each side.
int blur_radius_px(double sigma) {
  return sigma > 0.0 ? (cvRound(sigma * 4 * 2 + 1) | 1) / 2 : 0;
}

}  // namespace

void SensorModelParams::validate() const {
  if (!(read_noise_sigma_dn >= 0.0 && std::isfinite(read_noise_sigma_dn)))
    bad_param("read_noise_sigma_dn", read_noise_sigma_dn, "a finite value >= 0");
  if (!(shot_noise_gain_dn >= 0.0 && std::isfinite(shot_noise_gain_dn)))
    bad_param("shot_noise_gain_dn", shot_noise_gain_dn, "a finite value >= 0");
  if (!(defocus_blur_sigma_px >= 0.0 && defocus_blur_sigma_px <= 20.0))
    bad_param("defocus_blur_sigma_px", defocus_blur_sigma_px, "in [0, 20]");
}

SensorModel::SensorModel(const SensorModelParams& params) : params_(params) {
  params_.validate();
}

double SensorModel::predicted_sigma_dn(double signal_dn) const {
  return std::sqrt(params_.read_noise_sigma_dn * params_.read_noise_sigma_dn +
                   params_.shot_noise_gain_dn * std::max(signal_dn, 0.0));
}

GrayImage SensorModel::apply(const GrayImage& ideal, std::uint64_t seed) const {
  GrayImage out = ideal;
  apply_in_place(out, seed);
  return out;
}

void SensorModel::apply_in_place(GrayImage& image, std::uint64_t seed) const {
  apply_in_place(image, seed, PixelRect{0, 0, image.width, image.height});
}

PixelRect SensorModel::region_for(const PixelRect& window, int width, int height) const {
  const int r = blur_radius_px(params_.defocus_blur_sigma_px);
  if (r == 0) return clip(window, width, height);
  return clip({0, window.y - r, width, window.height + 2 * r}, width, height);
}

void SensorModel::apply_in_place(GrayImage& image, std::uint64_t seed,
                                 const PixelRect& region) const {
  if (image.pixels.size() != static_cast<std::size_t>(image.width) * image.height) {
    std::ostringstream msg;
    msg << "SensorModel::apply: image " << image.width << "x" << image.height << " with "
        << image.pixels.size() << " pixels";
    throw std::invalid_argument(msg.str());
  }
  const PixelRect r = clip(region, image.width, image.height);
  if (r.empty()) return;
  NoiseStream noise{mix64(seed)};
  const std::size_t W = static_cast<std::size_t>(image.width);

  if (params_.defocus_blur_sigma_px <= 0.0) {
    // Integer signal: the noise sigma of each grey level from a table.
    std::array<float, 256> sigma{};
    for (int s = 0; s < 256; ++s) sigma[s] = static_cast<float>(predicted_sigma_dn(s));
    for (int y = r.y; y < r.y + r.height; ++y) {
      std::uint8_t* px = image.pixels.data() + y * W;
      for (std::size_t k = y * W + r.x, e = k + r.width; k < e; ++k) {
        std::uint8_t& p = px[k - y * W];
        p = quantise(p + sigma[p] * noise.z(k));
      }
    }
    return;
  }
  // The optics blur the ideal irradiance before the sensor's noise is added.
  cv::Mat src(r.height, r.width, CV_8UC1, image.pixels.data() + r.y * W + r.x, W);
  cv::Mat blurred;
  src.convertTo(blurred, CV_32F);
  cv::GaussianBlur(blurred, blurred, cv::Size(0, 0), params_.defocus_blur_sigma_px, 0.0,
                   cv::BORDER_REFLECT_101);
  const float read_var =
      static_cast<float>(params_.read_noise_sigma_dn * params_.read_noise_sigma_dn);
  const float gain = static_cast<float>(params_.shot_noise_gain_dn);
  for (int y = 0; y < r.height; ++y) {
    const float* s = blurred.ptr<float>(y);
    std::uint8_t* px = src.ptr<std::uint8_t>(y);
    const std::size_t k0 = (r.y + y) * W + r.x;
    for (int x = 0; x < r.width; ++x)
      px[x] = quantise(s[x] + std::sqrt(read_var + gain * std::max(s[x], 0.0f)) * noise.z(k0 + x));
  }
}

}  // namespace sm7::vision
