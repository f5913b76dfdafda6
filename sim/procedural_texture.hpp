#pragma once
// Floor and background textures for domain randomization, made by the project from a seed (never
// downloaded, no image files in the repository): checker, stripes, gradient and value noise between
// two colours. The same parameters give the same pixels on every platform (core/random.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace sm7::sim {

enum class TextureKind { kChecker, kStripes, kGradient, kNoise };

struct TextureParams {
  TextureKind kind = TextureKind::kChecker;
  Eigen::Vector3d colour_a{0.2, 0.2, 0.2}, colour_b{0.8, 0.8, 0.8};  // RGB in [0, 1]
  double period_px = 32.0;  // checker cell, stripe period, noise lattice spacing
  double angle_deg = 0.0;   // stripes and gradient: direction across the texture
  std::uint64_t seed = 0;   // noise: the lattice's values
};

inline constexpr int kTextureSidePx = 256;

// "checker", "stripes", "gradient", "noise"; the parse returns false for another name.
std::string texture_kind_name(TextureKind kind);
bool parse_texture_kind(const std::string& name, TextureKind& kind);

// The texture as 8-bit RGB, row-major (kTextureSidePx square), and as a PNG file for MuJoCo.
std::vector<std::uint8_t> procedural_texture_rgb(const TextureParams& p);
std::vector<std::uint8_t> procedural_texture_png(const TextureParams& p);

}  // namespace sm7::sim
