#pragma once
// Images as PNG bytes: the one place the project encodes PNG (OpenCV's codec).
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "core/gray_image.hpp"

namespace sm7::app {

// An 8-bit image of 1 (grey) or 3 (BGR) channels; std::runtime_error when it cannot be encoded.
std::vector<std::uint8_t> encode_png(const cv::Mat& image);
std::vector<std::uint8_t> encode_png(const GrayImage& image);

}  // namespace sm7::app
