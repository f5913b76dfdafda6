#pragma once
// When a camera's pixels see the scene: the sensor's timing (docs/scenarios.md, "Sensor timing").
//
// A frame is triggered at a moment t0 of the trial's clock. Row r of the image (core/gray_image.hpp's
// rows, 0 at the top) is exposed over
//     [t0 + r · line_time, t0 + r · line_time + exposure]
// (a rolling shutter reads row after row; line_time 0 is a global shutter, every row at once;
// exposure 0 is an instant, today's still frame). The frame reaches the host, which stamps it, at
// t0 + latency; the encoder readings the host pairs with the frame were sampled encoder_latency
// before that stamp.
//
// The defaults are an instantaneous global shutter with no latency: a frame is one render of the
// state at t0, exactly the frame drawn before timing existed.
#include <algorithm>
#include <cmath>

namespace sm7::sim {

// Sub-frames averaged over one exposure unless the scenario says otherwise (`subframes`): each row
// is the mean of this many renders at evenly spaced instants inside its exposure (the midpoint rule,
// sim/timed_render.hpp). The error it leaves is measured in docs/scenarios.md ("Sensor timing").
inline constexpr int kDefaultSubframes = 8;
// Rows of a rolling-shutter frame that share one instant (`band_rows`): the frame is drawn once per
// band, the band's rows taken from it.
inline constexpr int kDefaultBandRows = 8;
// The camera's frame rate unless the scenario says otherwise: the period bounds the exposure and the
// rolling-shutter readout.
inline constexpr double kDefaultFrameRateHz = 30.0;

struct SensorTiming {
  double exposure_ms = 0.0;         // how long each row integrates; 0: an instant
  double line_time_us = 0.0;        // the delay from one row's exposure to the next; 0: global
  double latency_ms = 0.0;          // trigger -> the host's timestamp of the frame
  double encoder_latency_ms = 0.0;  // the paired encoder reading's age at that timestamp
  double frame_rate_hz = kDefaultFrameRateHz;
  int subframes = kDefaultSubframes;  // renders averaged per exposure (exposure > 0)
  int band_rows = kDefaultBandRows;   // rows per instant of a rolling shutter (line_time > 0)

  // A frame that is one render of one instant (the still frame).
  bool instantaneous() const { return exposure_ms == 0.0 && line_time_us == 0.0; }
  double period_ms() const { return 1000.0 / frame_rate_hz; }
  // Row r's exposure starts this long after the trigger; r may be fractional (a pixel's y).
  double row_start_ms(double row) const { return std::max(row, 0.0) * line_time_us / 1000.0; }
  // The middle of row r's exposure, after the trigger: the moment a still frame of row r shows.
  double row_mid_ms(double row) const { return row_start_ms(row) + 0.5 * exposure_ms; }
  // From the trigger to the end of the last row's exposure of an image `height` rows tall.
  double frame_span_ms(int height) const { return row_start_ms(height - 1) + exposure_ms; }
};

}  // namespace sm7::sim
