#include "sim/tag_texture.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <memory>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace sm7::sim {

cv::Mat tag36h11_image(int id, int pixels_per_cell) {
  if (pixels_per_cell < 1)
    throw std::invalid_argument("tag36h11_image: pixels_per_cell must be >= 1");
  std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> family(tag36h11_create(),
                                                                          tag36h11_destroy);
  if (id < 0 || static_cast<std::uint32_t>(id) >= family->ncodes) {
    throw std::invalid_argument("tag36h11 has ids 0.." + std::to_string(family->ncodes - 1) +
                                ", not " + std::to_string(id));
  }
  image_u8_t* bitmap = apriltag_to_image(family.get(), static_cast<std::uint32_t>(id));
  cv::Mat cells(bitmap->height, bitmap->width, CV_8UC1, bitmap->buf,
                static_cast<std::size_t>(bitmap->stride));
  if (cells.rows != kTagCells || cells.cols != kTagCells) {
    image_u8_destroy(bitmap);
    throw std::runtime_error("libapriltag drew a tag36h11 of " + std::to_string(cells.cols) +
                             " cells, expected " + std::to_string(kTagCells));
  }
  cv::Mat image;
  cv::resize(cells, image, cv::Size(), pixels_per_cell, pixels_per_cell, cv::INTER_NEAREST);
  image_u8_destroy(bitmap);
  return image;
}

std::vector<std::uint8_t> tag36h11_png(int id, int pixels_per_cell) {
  cv::Mat rgb;
  cv::cvtColor(tag36h11_image(id, pixels_per_cell), rgb, cv::COLOR_GRAY2BGR);
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", rgb, png)) throw std::runtime_error("could not encode the tag texture");
  return png;
}

}  // namespace sm7::sim
