#pragma once
// A scenario camera's `known` block (docs/scenarios.md, "What the user knows"): what the user states
// of the camera without calibrating it, apart from the simulated camera (fovy_deg, intrinsics,
// distortion), which only the simulator reads. Every key is optional and nothing is filled in:
//   focal_px                     the lens's focal length in pixels, or
//   focal_mm + pixel_pitch_um    the lens's focal length (a datasheet's, or a zoom ring's scale) and
//                                the image's pixel pitch on the sensor: f = focal_mm / pitch px
//   principal_px: [x, y] | centre  the principal point; `centre` states the image's centre,
//                                ((width − 1) / 2, (height − 1) / 2) in core/gray_image.hpp's pixels
//   distance_mm                  from the camera to the target, as measured (a tape)
//   timing: {exposure_ms, line_time_us, latency_ms}  the camera's timing as the user knows it (its
//                                settings and a measured latency), each given: what a loop that
//                                compensates for motion computes each sample's exposure time from
#include "app/scenario/yaml_reader.hpp"
#include "controller/estimation_method.hpp"
#include "sim/scene_spec.hpp"

namespace sm7::app {

// The camera map v's `known` block (none: nothing stated) for camera c, whose resolution is read.
controller::CameraKnowledge read_camera_knowledge(const YamlValue& v, const sim::CameraSpec& c);

}  // namespace sm7::app
