#include "app/infra/png.hpp"

#include <opencv2/imgcodecs.hpp>

#include "app/infra/errors.hpp"

namespace sm7::app {

std::vector<std::uint8_t> encode_png(const sm7::GrayImage& image) {
  const cv::Mat view(image.height, image.width, CV_8UC1,
                     const_cast<std::uint8_t*>(image.pixels.data()));
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", view, png)) throw std::runtime_error("PNG encoding failed");
  return png;
}

sm7::GrayImage read_png(const std::string& path) {
  const cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw UserError(path + ": missing or not an image (expected an 8-bit PNG)");
  sm7::GrayImage image(m.cols, m.rows);
  for (int y = 0; y < m.rows; ++y)
    std::copy_n(m.ptr<std::uint8_t>(y), m.cols,
                &image.pixels[static_cast<std::size_t>(y) * m.cols]);
  return image;
}

}  // namespace sm7::app
