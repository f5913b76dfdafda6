#include "app/cli/cmd_render.hpp"

#include <iostream>
#include <nlohmann/json.hpp>

#include "app/infra/errors.hpp"
#include "app/infra/format.hpp"
#include "app/infra/json_util.hpp"
#include "app/infra/png.hpp"
#include "app/infra/provenance.hpp"
#include "app/infra/staged_output.hpp"
#include "app/report/ground_truth_json.hpp"
#include "app/rig/camera_poses.hpp"
#include "app/rig/scene_keyframes.hpp"
#include "app/rig/sim_setup.hpp"
#include "app/rig/trial.hpp"
#include "app/scenario/joint_fields.hpp"
#include "app/scenario/scenario.hpp"
#include "controller/sm7_kinematics.hpp"
#include "core/gray_image.hpp"
#include "sim/camera_geometry.hpp"
#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "sim/world.hpp"

namespace sm7::app {
int run_render(const std::string& scenario_path, int step, const std::string& out_dir, bool force) {
  claim_output_dir(out_dir, "render", force, {scenario_path});
  const Scenario scenario = load_scenario(scenario_path);
  const int n = static_cast<int>(scenario.trajectory.size());
  if (step < 0 || step >= n) {
    throw UserError("--step: expected a step of " + scenario_path + "'s trajectory, 0.." +
                    std::to_string(n - 1) + ", got " + std::to_string(step));
  }
  add_provenance_seed("scenario", scenario.seed);  // trial 0's camera motion
  sim::World world(scene_spec_for(scenario));
  sim::SimRobot robot(world);
  const sim::MoveResult move = robot.move_to(to_sim(scenario.trajectory[step]));
  // Moving cameras stand where trial 0 has them at this step (app/rig/camera_poses.hpp).
  apply_camera_poses(world, scenario, trial_seed(scenario, 0), controller::Look::trajectory(step));
  world.forward();
  sim::Renderer renderer(world);
  const controller::JointSet encoders = from_sim(move.encoders);

  StagedOutput out(out_dir, "render");
  Json frame;
  frame["scenario"] = scenario_path;
  frame["step"] = step;
  frame["settled"] = move.settled;
  frame["settle_time_s"] = move.sim_time_s;
  frame["commanded_joints"] = joints_json(scenario.trajectory[step]);
  frame["joints"] = joints_json(encoders);
  frame["P_mm"] = to_json_vec(controller::forward_kinematics(encoders));
  frame["P_simulated_mm"] = to_json_vec(world.tool_point_mm());
  frame["pixel_convention"] = kPixelConvention;
  frame["cameras"] = Json::array();
  for (int c = 0; c < world.camera_count(); ++c) {
    const std::string image_name = sim::camera_geometry(world, c).name + ".png";
    out.write_bytes(image_name, encode_png(renderer.render(c)));
    frame["cameras"].push_back(frame_camera_json(world, c, image_name));
  }
  out.write_text("frame.json", frame.dump(2) + "\n");
  stage_provenance(out);
  out.commit();
  std::cout << "rendered step " << step << " of " << scenario_path << " ("
            << counted(world.camera_count(), "camera")
            << (move.settled ? "" : ", robot NOT settled") << "): images and frame.json in "
            << out_dir << "\n";
  return move.settled ? 0 : 1;
}

int run_export_scene(const std::string& scenario_path, const std::string& out_dir, bool force) {
  claim_output_dir(out_dir, "export-scene", force, {scenario_path});
  const Scenario scenario = load_scenario(scenario_path);
  const SceneKeyframes keys = trajectory_keyframes(scenario);
  sim::World world(scene_spec_for(scenario));
  sim::SceneFiles files = world.files();
  add_keyframes(files, keys.xml);
  StagedOutput out(out_dir, "export-scene");
  for (const auto& [name, bytes] : files) out.write_bytes(name, bytes);
  stage_provenance(out);
  out.commit();
  std::cout << "scene written to " << out_dir << "/scene.xml with a keyframe per trajectory step ("
            << keys.P_mm.size() << ", step_00 ..."
            << (keys.unsettled ? ", " + std::to_string(keys.unsettled) + " moves NOT settled" : "")
            << "); view it with: mujoco-simulate " << out_dir << "/scene.xml\n";
  return 0;
}

}  // namespace sm7::app
