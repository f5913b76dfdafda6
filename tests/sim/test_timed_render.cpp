// The instants of a timed frame (sim/timed_render.hpp) against hand computations, and the timed
// ground truth of a point moving at a known image speed: the time it refers to, its projection then
// and the blur extent, in closed form. No rendering: the projection is MuJoCo's camera geometry.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "sim/camera_geometry.hpp"
#include "sim/timed_render.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

using testing::NoMujocoWarnings;

TEST(RowInstants, GlobalShutterExposureIsTheMidpointRule) {
  SensorTiming t;
  t.exposure_ms = 8.0, t.subframes = 4;
  // (j + 0.5) 8 / 4 = 1, 3, 5, 7 ms for every row.
  const std::vector<double> expected{1.0, 3.0, 5.0, 7.0};
  EXPECT_EQ(row_instants_ms(t, 0), expected);
  EXPECT_EQ(row_instants_ms(t, 479), expected);
  EXPECT_EQ(frame_instants_ms(t, 480), expected);
}

TEST(RowInstants, InstantaneousIsOneInstantAtTheTrigger) {
  const SensorTiming t;
  EXPECT_EQ(row_instants_ms(t, 0), std::vector<double>{0.0});
  EXPECT_EQ(row_instants_ms(t, 300), std::vector<double>{0.0});
  EXPECT_EQ(frame_instants_ms(t, 480), std::vector<double>{0.0});
}

TEST(RowInstants, RollingShutterBandsTakeTheirMiddleRowsInstant) {
  SensorTiming t;
  t.line_time_us = 20.0, t.band_rows = 4;
  // Band b covers rows 4b .. 4b + 3, its middle row 4b + 1.5, read at (4b + 1.5) 0.020 ms.
  EXPECT_DOUBLE_EQ(row_instants_ms(t, 0).at(0), 1.5 * 0.020);
  EXPECT_DOUBLE_EQ(row_instants_ms(t, 3).at(0), 1.5 * 0.020);
  EXPECT_DOUBLE_EQ(row_instants_ms(t, 4).at(0), 5.5 * 0.020);
  EXPECT_DOUBLE_EQ(row_instants_ms(t, 11).at(0), 9.5 * 0.020);
  const std::vector<double> frame = frame_instants_ms(t, 12);
  ASSERT_EQ(frame.size(), 3u);
  EXPECT_DOUBLE_EQ(frame[0], 1.5 * 0.020);
  EXPECT_DOUBLE_EQ(frame[1], 5.5 * 0.020);
  EXPECT_DOUBLE_EQ(frame[2], 9.5 * 0.020);
  // With an exposure of 2 ms in 2 sub-frames: each band's start + 0.5 and + 1.5 ms.
  t.exposure_ms = 2.0, t.subframes = 2;
  const std::vector<double> row5 = row_instants_ms(t, 5);
  ASSERT_EQ(row5.size(), 2u);
  EXPECT_DOUBLE_EQ(row5[0], 5.5 * 0.020 + 0.5);
  EXPECT_DOUBLE_EQ(row5[1], 5.5 * 0.020 + 1.5);
  EXPECT_EQ(frame_instants_ms(t, 12).size(), 6u);  // 3 bands x 2 sub-frames, all distinct
  // A one-row band is the row itself.
  t.band_rows = 1;
  EXPECT_DOUBLE_EQ(row_instants_ms(t, 7).at(0), 7 * 0.020 + 0.5);
}

// An image whose height is not a multiple of band_rows: its last band is the rows it has, 10 and 11
// of 12 in bands of 5, read at their middle 10.5 (not at 12, past the last row), and no instant of
// the frame is after the last row's start.
TEST(RowInstants, AShortLastBandTakesItsOwnMiddle) {
  SensorTiming t;
  t.line_time_us = 20.0, t.band_rows = 5;
  EXPECT_DOUBLE_EQ(row_instants_ms(t, 11, 12).at(0), 10.5 * 0.020);
  EXPECT_DOUBLE_EQ(row_instants_ms(t, 9, 12).at(0), 7.0 * 0.020);  // a whole band: unchanged
  EXPECT_DOUBLE_EQ(row_instants_ms(t, 11).at(0), 12.0 * 0.020);    // no height: whole bands
  const std::vector<double> frame = frame_instants_ms(t, 12);
  ASSERT_EQ(frame.size(), 3u);
  EXPECT_DOUBLE_EQ(frame[0], 2.0 * 0.020);
  EXPECT_DOUBLE_EQ(frame[1], 7.0 * 0.020);
  EXPECT_DOUBLE_EQ(frame[2], 10.5 * 0.020);
  EXPECT_LE(frame.back(), t.frame_span_ms(12));
  // An image shorter than one band is one band.
  EXPECT_DOUBLE_EQ(frame_instants_ms(t, 3).at(0), 1.0 * 0.020);
}

TEST(SensorTiming, RowTimesAndFrameSpan) {
  SensorTiming t;
  t.exposure_ms = 5.0, t.line_time_us = 60.0;
  EXPECT_DOUBLE_EQ(t.row_start_ms(100.0), 6.0);
  EXPECT_DOUBLE_EQ(t.row_mid_ms(100.0), 8.5);
  EXPECT_DOUBLE_EQ(t.frame_span_ms(480), 479 * 0.060 + 5.0);
  EXPECT_DOUBLE_EQ(t.period_ms(), 1000.0 / 30.0);
  EXPECT_FALSE(t.instantaneous());
}

// A point moving at a constant velocity parallel to camera 0's image plane, at depth 2000 mm: its
// image moves at a constant (du, dv) px/ms, so the ground truth is in closed form.
class TimedPointTruthTest : public NoMujocoWarnings {
 protected:
  World world{testing::two_camera_scene()};
  CameraGeometry g = camera_geometry(world, 0);
  Eigen::Vector3d point_mm;  // what state_at moves
  Eigen::Vector2d start_px{250.0, 100.0}, velocity_px_per_ms{3.0, 0.0};

  StateAt state_at() {
    return [this](double t_ms) {
      const Eigen::Vector2d px = start_px + velocity_px_per_ms * t_ms;
      const double z = 2000.0;
      point_mm =
          g.p_WC_mm + g.R_CW.transpose() * Eigen::Vector3d((px.x() - g.cx_px) * z / g.fx_px,
                                                           (px.y() - g.cy_px) * z / g.fy_px, z);
    };
  }
  TimedPointTruth truth(const SensorTiming& t) {
    return timed_point_truth(world, 0, t, state_at(), [this](const World&) { return point_mm; });
  }
};

TEST_F(TimedPointTruthTest, InstantaneousIsTheTriggerAndNoBlur) {
  const TimedPointTruth tr = truth(SensorTiming{});
  EXPECT_EQ(tr.time_ms, 0.0);
  ASSERT_TRUE(tr.pixel_px);
  EXPECT_LE((*tr.pixel_px - start_px).norm(), 1e-9);
  EXPECT_EQ(tr.blur_px, 0.0);
}

TEST_F(TimedPointTruthTest, GlobalExposureIsMidExposureAndTheTravel) {
  SensorTiming t;
  t.exposure_ms = 6.0;
  const TimedPointTruth tr = truth(t);
  EXPECT_DOUBLE_EQ(tr.time_ms, 3.0);
  ASSERT_TRUE(tr.pixel_px);
  EXPECT_LE((*tr.pixel_px - (start_px + 3.0 * velocity_px_per_ms)).norm(), 1e-9);
  EXPECT_NEAR(tr.blur_px, 6.0 * velocity_px_per_ms.norm(), 1e-9);  // 18 px
}

// Moving horizontally the point stays on row 100: read at 100 L, mid-exposure 100 L + E / 2.
TEST_F(TimedPointTruthTest, RollingShutterHorizontalMotionIsItsRowsMiddle) {
  SensorTiming t;
  t.exposure_ms = 2.0, t.line_time_us = 40.0;
  const TimedPointTruth tr = truth(t);
  const double expected_ms = 100.0 * 0.040 + 1.0;
  EXPECT_NEAR(tr.time_ms, expected_ms, 1e-9);
  ASSERT_TRUE(tr.pixel_px);
  EXPECT_LE((*tr.pixel_px - (start_px + expected_ms * velocity_px_per_ms)).norm(), 1e-9);
  EXPECT_NEAR(tr.blur_px, 2.0 * 3.0, 1e-9);
}

// Moving down at w px/ms the point is seen on the row y where y = y0 + w (y L + E / 2), so
// y = (y0 + w E / 2) / (1 − w L). With w L = 0.5 (a point outrunning half the readout) the
// iteration contracts by only 1/2 per step: the projection stated is still the one at the stated
// time, and both are the closed form's.
TEST_F(TimedPointTruthTest, RollingShutterVerticalMotionIsTheFixedPoint) {
  SensorTiming t;
  t.exposure_ms = 1.0, t.line_time_us = 50.0;
  velocity_px_per_ms = {0.0, 10.0};  // w L = 10 x 0.050 = 0.5
  const TimedPointTruth tr = truth(t);
  const double y = (start_px.y() + 10.0 * 0.5) / (1.0 - 0.5);  // 210
  ASSERT_TRUE(tr.pixel_px);
  EXPECT_NEAR(tr.pixel_px->y(), y, 1e-6);
  EXPECT_NEAR(tr.time_ms, y * 0.050 + 0.5, 1e-6 * 0.050);
  // The projection stated is the point's at the time stated (to the projection's rounding).
  state_at()(tr.time_ms);
  EXPECT_LE((*g.project(point_mm) - *tr.pixel_px).norm(), 1e-9);
  EXPECT_NEAR(tr.blur_px, 10.0 * 1.0, 1e-9);
}

}  // namespace
}  // namespace sm7::sim
