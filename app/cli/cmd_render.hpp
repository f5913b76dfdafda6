#pragma once
// `sm7sim render SCENARIO --step K -o DIR`: the robot driven through physics to step K of the
// scenario's trajectory, every camera rendered to DIR/<camera>.png (8-bit grey), and DIR/frame.json
// with each camera's intrinsics, pose and the ground-truth pixels of P and the tag corners.
#include <string>

namespace sm7::app {

// force: replace a folder that is not render's output (app/infra/staged_output.hpp).
int run_render(const std::string& scenario_path, int step, const std::string& out_dir,
               bool force);

// `sm7sim export-scene SCENARIO -o DIR`: the complete MJCF scene (scene.xml, sm7.xml and the tag
// textures) for viewing in mujoco-simulate.
int run_export_scene(const std::string& scenario_path, const std::string& out_dir, bool force);

}  // namespace sm7::app
