// A consumer of the installed sm7::sim (with sm7::rig for the scene of a scenario): the installed
// paper scenario's cell, the robot moved through physics to its first step, one camera rendered,
// and the tool's tag in the image.
#include <algorithm>
#include <cstdio>
#include <string>

#include "app/infra/version.hpp"
#include "app/rig/sim_setup.hpp"
#include "app/scenario/scenario.hpp"
#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "sim/world.hpp"
#include "vision/tag_detector.hpp"

int main() {
  using namespace sm7;
  const std::string data = SM7SIM_DATA_DIR;  // sm7sim_DATA_DIR of the CMake package
  const app::Scenario scenario = app::load_scenario(data + "/scenes/paper/no_obstacle.yaml");
  sim::SceneSpec spec = app::scene_spec_for(scenario);
  spec.models_dir = data + "/models";
  sim::World world(spec);
  sim::SimRobot robot(world);
  const sim::MoveResult move = robot.move_to(app::to_sim(scenario.trajectory.at(0)));
  world.forward();
  sim::Renderer renderer(world);
  const GrayImage image = renderer.render(0);
  const auto [lo, hi] = std::minmax_element(image.pixels.begin(), image.pixels.end());
  vision::TagDetector detector;
  const auto tag = vision::unique_detection(detector.detect(image), sim::kToolTagId);
  std::printf("sm7sim %s: %d x %d image, grey %d..%d, robot %s, tool tag %s\n", app::kVersion,
              image.width, image.height, image.empty() ? -1 : *lo, image.empty() ? -1 : *hi,
              move.settled ? "settled" : "NOT settled", tag ? "found" : "NOT found");
  if (tag) std::printf("tool tag centre (%.2f, %.2f) px\n", tag->centre.x(), tag->centre.y());
  return !image.empty() && *hi > *lo + 50 && move.settled && tag ? 0 : 1;
}
