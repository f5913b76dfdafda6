#include "sim/timed_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>

#include "sim/camera_geometry.hpp"

namespace sm7::sim {

namespace {

// Of timed_point_truth's fixed point: enough for a contraction of 1/2 to reach 1e-9 of a frame.
constexpr int kMaxRowIterations = 64;

// The start of the exposure of row's band: the band's middle row's (one band when global), of the
// rows the band has in an image `height` rows tall (the last may be shorter).
double band_start_ms(const SensorTiming& timing, int row, int height) {
  if (timing.line_time_us == 0.0) return 0.0;
  const int first = row / timing.band_rows * timing.band_rows;
  const int last = first + std::max(std::min(timing.band_rows, height - first), 1) - 1;
  return timing.row_start_ms(0.5 * (first + last));
}

}  // namespace

std::vector<double> row_instants_ms(const SensorTiming& timing, int row) {
  return row_instants_ms(timing, row, std::numeric_limits<int>::max());
}

std::vector<double> row_instants_ms(const SensorTiming& timing, int row, int height) {
  const double start = band_start_ms(timing, row, height);
  if (timing.exposure_ms == 0.0) return {start};
  std::vector<double> instants;
  instants.reserve(static_cast<std::size_t>(timing.subframes));
  for (int j = 0; j < timing.subframes; ++j)
    instants.push_back(start + (j + 0.5) * timing.exposure_ms / timing.subframes);
  return instants;
}

std::vector<double> frame_instants_ms(const SensorTiming& timing, int height) {
  std::vector<double> all;
  // Rows of one band share their instants: the first row of each band stands for it.
  const int step = timing.line_time_us == 0.0 ? std::max(height, 1) : timing.band_rows;
  for (int row = 0; row < height; row += step)
    for (double t : row_instants_ms(timing, row, height)) all.push_back(t);
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  return all;
}

namespace {

// An image's pixel bytes, row-major, `channels` bytes a pixel.
std::vector<std::uint8_t>& bytes_of(sm7::GrayImage& image) {
  return image.pixels;
}
std::vector<std::uint8_t>& bytes_of(RgbImage& image) {
  return image.rgb;
}
constexpr int channels_of(const sm7::GrayImage*) {
  return 1;
}
constexpr int channels_of(const RgbImage*) {
  return 3;
}

// The frame over time of render() (grey or colour): each row the mean of its instants' renders.
template <class Image, class Render>
Image timed_frame(const SensorTiming& timing, const StateAt& state_at, const Render& render) {
  if (timing.instantaneous()) {
    state_at(0.0);
    return render();
  }
  if (timing.subframes < 1 || timing.band_rows < 1)
    throw std::invalid_argument("render_timed: subframes and band_rows must be at least 1");
  constexpr int channels = channels_of(static_cast<const Image*>(nullptr));
  // Which rows each instant gives (the instants computed once, the same doubles for every row).
  std::map<double, std::vector<int>> rows_of;
  int height = -1;
  Image out;
  std::vector<std::uint32_t> sum;
  std::vector<std::uint32_t> count;
  auto ensure = [&](Image& image) {
    if (height >= 0) return;
    height = image.height;
    out = image;
    sum.assign(bytes_of(image).size(), 0);
    count.assign(static_cast<std::size_t>(image.height), 0);
    for (int row = 0; row < height; ++row)
      for (double t : row_instants_ms(timing, row, height)) rows_of[t].push_back(row);
  };
  // The frame's height is known after the first render; the first instant of row 0 is always drawn
  // (it does not depend on the height, unless the image is shorter than one band: then the render
  // below at the band's own instant replaces it).
  const double first = row_instants_ms(timing, 0).front();
  state_at(first);
  Image image = render();
  ensure(image);
  const int w = image.width * channels;  // bytes a row
  for (const auto& [t, rows] : rows_of) {
    if (t != first) {
      state_at(t);
      image = render();
    }
    for (int row : rows) {
      const std::uint8_t* src = bytes_of(image).data() + static_cast<std::size_t>(row) * w;
      std::uint32_t* dst = sum.data() + static_cast<std::size_t>(row) * w;
      for (int x = 0; x < w; ++x) dst[x] += src[x];
      ++count[static_cast<std::size_t>(row)];
    }
  }
  std::vector<std::uint8_t>& pixels = bytes_of(out);
  for (int row = 0; row < height; ++row) {
    const std::uint32_t n = count[static_cast<std::size_t>(row)];
    const std::size_t base = static_cast<std::size_t>(row) * w;
    for (int x = 0; x < w; ++x)
      pixels[base + x] = static_cast<std::uint8_t>((sum[base + x] + n / 2) / n);
  }
  return out;
}

}  // namespace

sm7::GrayImage render_timed(Renderer& renderer, int camera, const SensorTiming& timing,
                            const StateAt& state_at, LensImage image) {
  return timed_frame<sm7::GrayImage>(
      timing, state_at, [&] { return renderer.render(camera, RenderPath::kDirect, image); });
}

RgbImage render_timed_rgb(Renderer& renderer, int camera, const SensorTiming& timing,
                          const StateAt& state_at, LensImage image) {
  return timed_frame<RgbImage>(timing, state_at,
                               [&] { return renderer.render_rgb(camera, image); });
}

TimedPointTruth timed_point_truth(World& world, int camera, const SensorTiming& timing,
                                  const StateAt& state_at,
                                  const std::function<Eigen::Vector3d(const World&)>& point_at) {
  auto project_at = [&](double t_ms) {
    state_at(t_ms);
    return camera_geometry(world, camera).project(point_at(world));
  };
  TimedPointTruth truth;
  if (timing.instantaneous()) {
    truth.pixel_px = project_at(0.0);
    return truth;
  }
  const int height = camera_geometry(world, camera).height_px;
  // The row the point is seen on: start from the frame's middle, iterate the row's middle. The
  // map row -> row contracts by the point's rows moved per row read (its image speed times the line
  // time), far below 1 for any point the sensor keeps up with; the projection kept is the one at
  // the row whose time is stated, converged or not.
  double row = 0.5 * (height - 1);
  std::optional<Eigen::Vector2d> px;
  for (int i = 0; i < kMaxRowIterations; ++i) {
    px = project_at(timing.row_mid_ms(row));
    if (!px) break;
    const double next = std::clamp(px->y(), 0.0, static_cast<double>(height - 1));
    if (std::abs(next - row) < 1e-9 || i + 1 == kMaxRowIterations) break;
    row = next;
  }
  truth.time_ms = timing.row_mid_ms(row);
  truth.pixel_px = px;
  if (!px || timing.exposure_ms == 0.0) return truth;
  // The path of the projection over the row's exposure: its two ends and the sub-frame instants.
  const double start = timing.row_start_ms(row);
  std::vector<double> instants{start};
  for (int j = 0; j < timing.subframes; ++j)
    instants.push_back(start + (j + 0.5) * timing.exposure_ms / timing.subframes);
  instants.push_back(start + timing.exposure_ms);
  std::optional<Eigen::Vector2d> last;
  for (double t : instants) {
    const std::optional<Eigen::Vector2d> p = project_at(t);
    if (p && last) truth.blur_px += (*p - *last).norm();
    if (p) last = p;
  }
  return truth;
}

}  // namespace sm7::sim
