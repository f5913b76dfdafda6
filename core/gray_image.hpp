#pragma once
// An 8-bit monochrome image, the one image type shared by sim/, vision/ and app/ (it lives in core/,
// below both sim/ and vision/, so neither depends on the other).
//
// Pixel convention (the only place it is written down): the image's row 0 is the top row, x runs right
// and y runs down, and the CENTRE of pixel (0, 0) is at (0.0, 0.0). Pixel (i, j) covers
// [i - 0.5, i + 0.5] x [j - 0.5, j + 0.5]; the image spans [-0.5, width - 0.5] x [-0.5, height - 0.5].
// This is OpenCV's convention. Ground truth, detector output, model pixels and plots all use it.
#include <cstdint>
#include <vector>

namespace sm7 {

// The convention above, as written into every output file ("pixel_convention").
inline constexpr const char* kPixelConvention =
    "centre of pixel (0, 0) at (0.0, 0.0); x right, y down; row 0 is the top of the image";

struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // row-major, width * height, row 0 at the top

  GrayImage() = default;
  GrayImage(int w, int h, std::uint8_t fill = 0)
      : width(w),
        height(h),
        pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), fill) {}

  std::uint8_t& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
  std::uint8_t at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
  bool empty() const { return pixels.empty(); }
};

}  // namespace sm7
