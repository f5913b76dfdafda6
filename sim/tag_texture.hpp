#pragma once
// AprilTag textures made by the project from libapriltag's tag36h11 family (never downloaded).
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace sm7::sim {

// tag36h11 is 10 x 10 cells including its one-cell white border; the black square is the inner 8 x 8.
inline constexpr int kTagCells = 10;
inline constexpr int kTagBlackCells = 8;

// The tag's bitmap from apriltag_to_image, each cell enlarged to pixels_per_cell (nearest), as an
// 8-bit single-channel image. Row 0 is the tag's top row as libapriltag draws it.
cv::Mat tag36h11_image(int id, int pixels_per_cell);

// The same, encoded as an RGB PNG file in memory (what MuJoCo's texture loader reads).
std::vector<std::uint8_t> tag36h11_png(int id, int pixels_per_cell);

}  // namespace sm7::sim
