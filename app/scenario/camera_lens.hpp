#pragma once
// A scenario camera's lens keys (docs/scenarios.md): exactly one of `fovy_deg` and
// `intrinsics: {fx_px, fy_px, cx_px, cy_px}`, and an optional `distortion: {k1, k2, p1, p2, k3}`
// (each coefficient optional, default 0), refused when the distortion folds the image
// (sim::lens_problem).
#include "app/scenario/yaml_reader.hpp"
#include "sim/scene_spec.hpp"

namespace sm7::app {

// Reads the lens keys of the camera map v into c, whose resolution is already read.
void read_camera_lens(const YamlValue& v, sim::CameraSpec& c);

}  // namespace sm7::app
