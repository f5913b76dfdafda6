#include "app/infra/png.hpp"

#include <opencv2/imgcodecs.hpp>

namespace sm7::app {

std::vector<std::uint8_t> encode_png(const cv::Mat& image) {
  std::vector<std::uint8_t> png;
  if (image.empty() || !cv::imencode(".png", image, png))
    throw std::runtime_error("PNG encoding failed");
  return png;
}

std::vector<std::uint8_t> encode_png(const GrayImage& image) {
  const cv::Mat view(image.height, image.width, CV_8UC1,
                     const_cast<std::uint8_t*>(image.pixels.data()));
  return encode_png(view);
}

}  // namespace sm7::app
