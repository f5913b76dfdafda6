#pragma once
// The scenario keys of a camera's sensor timing (docs/scenarios.md, "Sensor timing"):
//   cameras[i].timing: {exposure_ms, line_time_us, latency_ms, encoder_latency_ms, frame_rate_hz,
//                       subframes, band_rows}
// read strictly, every key optional with sim/sensor_timing.hpp's defaults (no block: an
// instantaneous global shutter, the still frame). The frame must fit its period: the exposure, and a
// rolling shutter's readout (sim::SensorTiming::frame_span_ms), last no longer than 1 / frame rate.
#include "app/scenario/yaml_reader.hpp"
#include "sim/sensor_timing.hpp"

namespace sm7::app {

// The bounds of the keys beyond their physical ones (times >= 0, a rate > 0, counts >= 1).
inline constexpr double kMaxFrameRateHz = 10000.0;
// A frame that arrives later, an encoder reading older, or an exposure longer than this (ms) is a
// configuration error, not a sensor.
inline constexpr double kMaxLatencyMs = 10000.0;
// A row read a second after the one above it: far beyond any sensor (the readout check below refuses
// any line time whose frame outlasts its period anyway).
inline constexpr double kMaxLineTimeUs = 1.0e6;
// Each sub-frame is one whole render: 256 is far more than the midpoint rule needs (its error at
// the default is measured in docs/scenarios.md) and keeps a frame's cost bounded.
inline constexpr int kMaxSubframes = 256;

// The timing key of the camera map `camera`, whose image is height_px rows tall (absent: the
// defaults). Leaves the map open for its other keys.
sim::SensorTiming read_sensor_timing(const YamlValue& camera, int height_px);

}  // namespace sm7::app
