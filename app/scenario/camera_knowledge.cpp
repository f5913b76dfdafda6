#include "app/scenario/camera_knowledge.hpp"

#include "app/scenario/sensor_timing_keys.hpp"

namespace sm7::app {
namespace {

constexpr double kMaxFocalPx = 1e6;
constexpr double kMaxFocalMm = 10000.0;
constexpr double kMaxPixelPitchUm = 1000.0;
constexpr double kMaxDistanceMm = 1e6;

}  // namespace

controller::CameraKnowledge read_camera_knowledge(const YamlValue& v, const sim::CameraSpec& c) {
  controller::CameraKnowledge k;
  k.name = c.name;
  const auto known = v.find("known");
  if (!known) return k;
  if (!known->is_map()) {
    known->fail(
        "a map of what the user states of the camera: {focal_px} or {focal_mm, "
        "pixel_pitch_um}, principal_px, distance_mm, timing (each optional)");
  }
  const auto focal_px = known->find("focal_px");
  const auto focal_mm = known->find("focal_mm");
  const auto pitch = known->find("pixel_pitch_um");
  if (focal_px && (focal_mm || pitch)) {
    focal_px->fail("either focal_px or focal_mm with pixel_pitch_um, not both");
  }
  if (focal_px) k.focal_px = focal_px->number_in(0.0, kMaxFocalPx, true, false, "px");
  if (focal_mm && !pitch) {
    focal_mm->fail("focal_mm together with pixel_pitch_um (the image's pixel size on the sensor)");
  }
  if (pitch && !focal_mm) pitch->fail("pixel_pitch_um together with focal_mm");
  if (focal_mm) {
    const double f_mm = focal_mm->number_in(0.0, kMaxFocalMm, true, false, "mm");
    const double p_um = pitch->number_in(0.0, kMaxPixelPitchUm, true, false, "micrometres");
    k.focal_px = f_mm * 1000.0 / p_um;
  }
  if (const auto p = known->find("principal_px")) {
    if (p->is_sequence()) {
      const auto xy = p->sequence();
      if (xy.size() != 2) p->fail("[x, y] in pixels, or centre");
      // Inside the image (pixel centres at integers: core/gray_image.hpp).
      k.principal_px =
          Eigen::Vector2d(xy[0].number_in(-0.5, c.width_px - 0.5, false, false, "px"),
                          xy[1].number_in(-0.5, c.height_px - 0.5, false, false, "px"));
    } else {
      if (p->is_map() || p->string() != "centre") {
        p->fail("[x, y] in pixels, or centre (the image's centre, stated as the principal point)");
      }
      k.principal_px = Eigen::Vector2d(0.5 * (c.width_px - 1), 0.5 * (c.height_px - 1));
    }
  }
  if (const auto d = known->find("distance_mm")) {
    k.distance_mm = d->number_in(0.0, kMaxDistanceMm, true, false, "mm");
  }
  if (const auto t = known->find("timing")) {
    // Every value stated, none filled in from the camera's own timing (cameras[i].timing, the
    // simulator's): compensation uses these (docs/scenarios.md, "A loop that looks while moving").
    if (!t->is_map()) {
      t->fail(
          "a map of the camera's timing as the user states it: {exposure_ms, line_time_us, "
          "latency_ms}, each given");
    }
    controller::StatedTiming st;
    st.exposure_ms = t->at("exposure_ms").number_in(0.0, kMaxLatencyMs, false, false, "ms");
    st.line_time_us = t->at("line_time_us").number_in(0.0, kMaxLineTimeUs, false, false, "us");
    st.latency_ms = t->at("latency_ms").number_in(0.0, kMaxLatencyMs, false, false, "ms");
    t->expect_no_other_keys();
    k.timing = st;
  }
  known->expect_no_other_keys();
  return k;
}

}  // namespace sm7::app
