// Rendering over time in colour (render_timed_rgb) and of a rectified view: an instantaneous timing is
// the one render, bit for bit; with an exposure and a rolling shutter each row of each channel is the
// rounded mean of that row in renders drawn here at the row's instants (row_instants_ms), of an arm
// put at each instant with SimRobot::set_joint_positions, which puts the joints exactly there.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "sim/timed_render.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

using testing::NoMujocoWarnings;

class TimedRenderViews : public NoMujocoWarnings {};

TEST_F(TimedRenderViews, SetJointPositionsPutsTheJointsThere) {
  World world(testing::two_camera_scene());
  SimRobot robot(world);
  const JointVector q(0.3, -0.9, 120.0, 0.7);
  robot.set_joint_positions(q);
  // rad and mm through MuJoCo's metres: 1e-12 is a few ulps of 120 mm.
  EXPECT_LE((robot.joint_positions() - q).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(TimedRenderViews, ColourRowsAreTheMeansOfTheirInstants) {
  World world(testing::two_camera_scene());
  SimRobot robot(world);
  robot.move_to({-0.05, -1.05, 140.0, 1.1});
  world.forward();
  const JointVector q0 = robot.joint_positions();
  const JointVector v(1.5, -1.0, 200.0, 0.0);  // rad/s, rad/s, mm/s, rad/s: a visible smear
  const StateAt state_at = [&](double t_ms) {
    robot.set_joint_positions(q0 + v * t_ms / 1000.0);
    world.forward();
  };
  Renderer renderer(world);
  const int camera = 0;

  // Instantaneous: the one render.
  const SensorTiming still;
  state_at(0.0);
  const RgbImage one = renderer.render_rgb(camera);
  EXPECT_EQ(render_timed_rgb(renderer, camera, still, state_at).rgb, one.rgb);
  state_at(0.0);
  EXPECT_EQ(render_timed(renderer, camera, still, state_at, LensImage::kRectified).pixels,
            renderer.render(camera, RenderPath::kDirect, LensImage::kRectified).pixels);

  SensorTiming t;
  t.exposure_ms = 12.0;
  t.line_time_us = 20.0;
  t.subframes = 3;
  t.band_rows = 60;
  const RgbImage timed = render_timed_rgb(renderer, camera, t, state_at);
  ASSERT_EQ(timed.width, one.width);
  ASSERT_EQ(timed.height, one.height);
  EXPECT_NE(timed.rgb, one.rgb) << "the arm moves: the frame must differ from the still one";
  // Each row from renders drawn here at its own instants (one per band and instant).
  std::vector<std::uint32_t> sum(timed.rgb.size(), 0), count(timed.height, 0);
  const std::size_t row_bytes = static_cast<std::size_t>(timed.width) * 3;
  for (int band = 0; band < timed.height; band += t.band_rows) {
    for (double instant : row_instants_ms(t, band)) {
      state_at(instant);
      const RgbImage frame = renderer.render_rgb(camera);
      for (int row = band; row < std::min(band + t.band_rows, timed.height); ++row) {
        for (std::size_t x = 0; x < row_bytes; ++x)
          sum[row * row_bytes + x] += frame.rgb[row * row_bytes + x];
        ++count[row];
      }
    }
  }
  long mismatches = 0;
  for (int row = 0; row < timed.height; ++row) {
    ASSERT_EQ(count[row], 3u);
    for (std::size_t x = 0; x < row_bytes; ++x) {
      const std::uint32_t mean = (sum[row * row_bytes + x] + 1) / 3;  // nearest, ties up
      mismatches += timed.rgb[row * row_bytes + x] != mean;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace sm7::sim
