#pragma once
// Rendering over time: a camera's frame of a scene that moves during the frame, exposed as
// sim/sensor_timing.hpp says. Each row is the mean of renders of the scene at instants inside that
// row's exposure (sub-frames: the midpoint rule, `subframes` instants evenly spaced over the
// exposure); a rolling shutter's rows are taken in bands of `band_rows` rows, each band from the
// instants of its middle row. Every distinct instant is drawn once, whole, and gives its rows.
//
// The scene at an instant is the caller's: state_at(t_ms) puts the world in its state t_ms after the
// trigger (physics states recorded while the robot moved, a mocap body's motion, a drawn velocity)
// and calls World::forward(). An instantaneous timing draws once, at t = 0: the same pixels as
// Renderer::render after state_at(0), bit for bit.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/gray_image.hpp"
#include "sim/renderer.hpp"
#include "sim/sensor_timing.hpp"
#include "sim/world.hpp"

namespace sm7::sim {

using StateAt = std::function<void(double t_ms)>;

// The instants (ms after the trigger) whose renders row `row` averages, ascending: one instant for
// an exposure of 0 (its band's start), else `subframes` instants at
//     band_start + (j + 0.5) · exposure / subframes,  j = 0 .. subframes − 1,
// band_start = row_start_ms of the middle row of the row's band (one band per frame: global).
std::vector<double> row_instants_ms(const SensorTiming& timing, int row);
// The same in an image `height` rows tall, whose last band may be shorter: its middle is that of the
// rows it has (so no instant falls after the last row's), as render_timed draws.
std::vector<double> row_instants_ms(const SensorTiming& timing, int row, int height);

// Every distinct instant a frame `height` rows tall is drawn at, ascending.
std::vector<double> frame_instants_ms(const SensorTiming& timing, int height);

// The camera's frame over time (the pixel means rounded to the nearest grey level, ties up). Leaves
// the world in its state at the last instant drawn: the caller restores its own. `image`: the
// sensor's image or the rectified one (Renderer::render); a rectified image's rows are not the
// sensor's, so it is the sensor's frame over time only for a global shutter.
sm7::GrayImage render_timed(Renderer& renderer, int camera, const SensorTiming& timing,
                            const StateAt& state_at, LensImage image = LensImage::kSensor);
// The same in colour (Renderer::render_rgb), each channel's means rounded as the grey's.
RgbImage render_timed_rgb(Renderer& renderer, int camera, const SensorTiming& timing,
                          const StateAt& state_at, LensImage image = LensImage::kSensor);

// The ground truth of a point seen over a frame (the tool tag's centre, the target's): the moment
// it refers to, the middle of the exposure of the row the point is seen on (an instantaneous global
// shutter: 0), its projection then, and how far its projection travels over that row's exposure
// (the blur extent: the length of the path through the row's sub-frame instants and both ends of
// the exposure, px; 0 for an exposure of 0).
struct TimedPointTruth {
  double time_ms = 0.0;                     // after the trigger
  std::optional<Eigen::Vector2d> pixel_px;  // at time_ms; nullopt: behind the camera
  double blur_px = 0.0;
};

// point_at(world) reads the point (mm) from the world's current state. The row is found by fixed
// point: the projection's row at the frame's global middle, then the projection at that row's
// middle, until the row stays (a few iterations at any speed the readout keeps up with, at most 64);
// the projection stated is the one at the time stated. Leaves the world at its last state asked.
TimedPointTruth timed_point_truth(World& world, int camera, const SensorTiming& timing,
                                  const StateAt& state_at,
                                  const std::function<Eigen::Vector3d(const World&)>& point_at);

}  // namespace sm7::sim
