#pragma once
// 8-bit grey images to and from PNG files (OpenCV's codec).
#include <cstdint>
#include <string>
#include <vector>

#include "core/gray_image.hpp"

namespace sm7::app {

std::vector<std::uint8_t> encode_png(const sm7::GrayImage& image);
sm7::GrayImage read_png(const std::string& path);  // UserError if missing or not an image

}  // namespace sm7::app
