#include "app/scenario/sensor_timing_keys.hpp"

#include <sstream>

#include "sim/scene_spec.hpp"

namespace sm7::app {

sim::SensorTiming read_sensor_timing(const YamlValue& camera, int height_px) {
  sim::SensorTiming t;
  const auto v = camera.find("timing");
  if (!v) return t;
  if (!v->is_map())
    v->fail(
        "a map {exposure_ms, line_time_us, latency_ms, encoder_latency_ms, frame_rate_hz, "
        "subframes, band_rows}");
  if (const auto k = v->find("frame_rate_hz"))
    t.frame_rate_hz = k->number_in(0.0, kMaxFrameRateHz, true, false, "Hz");
  const double period_ms = t.period_ms();
  if (const auto k = v->find("exposure_ms")) {
    t.exposure_ms = k->number_in(0.0, kMaxLatencyMs, false, false, "ms");
    if (t.exposure_ms > period_ms) {
      std::ostringstream s;
      s << "an exposure no longer than the frame period, 1000 / frame_rate_hz = " << period_ms
        << " ms";
      k->fail(s.str());
    }
  }
  if (const auto k = v->find("line_time_us"))
    t.line_time_us = k->number_in(0.0, kMaxLineTimeUs, false, false, "us");
  if (const auto k = v->find("latency_ms"))
    t.latency_ms = k->number_in(0.0, kMaxLatencyMs, false, false, "ms");
  if (const auto k = v->find("encoder_latency_ms"))
    t.encoder_latency_ms = k->number_in(0.0, kMaxLatencyMs, false, false, "ms");
  if (const auto k = v->find("subframes"))
    t.subframes = static_cast<int>(k->integer_in(1, kMaxSubframes));
  if (const auto k = v->find("band_rows"))
    t.band_rows = static_cast<int>(k->integer_in(1, sim::kMaxImageSidePx));
  v->expect_no_other_keys();
  // The last row's exposure ends within the period (the exposure alone was checked above).
  const double span_ms = t.frame_span_ms(height_px);
  if (t.line_time_us > 0.0 && span_ms > period_ms) {
    std::ostringstream s;
    s << "a line time whose readout fits the frame period: (" << height_px
      << " - 1) rows x line_time_us + exposure_ms = " << span_ms << " ms, longer than 1000 / "
      << "frame_rate_hz = " << period_ms << " ms";
    v->at("line_time_us").fail(s.str());
  }
  return t;
}

}  // namespace sm7::app
