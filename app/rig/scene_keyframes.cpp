#include "app/rig/scene_keyframes.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "app/rig/sim_rig.hpp"
#include "app/rig/sim_setup.hpp"
#include "sim/robot.hpp"
#include "sim/tag_geometry.hpp"
#include "sim/world.hpp"

namespace sm7::app {
namespace {

// n numbers, space-separated, with 17 significant digits: each reads back as the same double.
std::string numbers(const mjtNum* v, int n) {
  std::string s;
  char buf[32];
  for (int i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof(buf), "%.17g", v[i]);
    if (i > 0) s += ' ';
    s += buf;
  }
  return s;
}

}  // namespace

SceneKeyframes trajectory_keyframes(const Scenario& scenario) {
  sim::World world(scene_spec_for(scenario));
  sim::SimRobot robot(world);
  const mjModel* m = world.model();
  SceneKeyframes out;
  std::ostringstream x;
  x << "  <!-- One key per trajectory step: the robot where the run's move to the step leaves it,\n"
       "       the obstacles where the run places them as it observes the tool there. -->\n"
       "  <keyframe>\n";
  for (std::size_t k = 0; k < scenario.trajectory.size(); ++k) {
    const sim::MoveResult move = robot.move_to(to_sim(scenario.trajectory[k]));
    out.unsettled += move.settled ? 0 : 1;
    world.forward();
    const sim::TagPose tag = sim::tag_pose(world, sim::kToolTagGeom);
    place_scenario_obstacles(world, scenario, controller::Look::trajectory(static_cast<int>(k)),
                             tag.centre_mm);
    world.forward();
    const mjData* d = world.data();
    char name[32];
    std::snprintf(name, sizeof(name), "step_%02zu", k);
    x << "    <key name=\"" << name << "\" qpos=\"" << numbers(d->qpos, m->nq) << "\"";
    if (m->nu > 0) x << " ctrl=\"" << numbers(d->ctrl, m->nu) << "\"";
    if (m->nmocap > 0) {
      x << "\n         mpos=\"" << numbers(d->mocap_pos, 3 * m->nmocap) << "\"\n         mquat=\""
        << numbers(d->mocap_quat, 4 * m->nmocap) << "\"";
    }
    x << "/>\n";
    out.P_mm.push_back(world.tool_point_mm());
    // As the run does after observing: the obstacles out of the way of the next move.
    for (const auto& o : world.spec().obstacles) world.park_mocap(o.name);
    world.forward();
  }
  x << "  </keyframe>\n";
  out.xml = x.str();
  return out;
}

void add_keyframes(sim::SceneFiles& files, const std::string& keyframe_xml) {
  std::vector<std::uint8_t>& scene = files.at(sim::kSceneFile);
  std::string text(scene.begin(), scene.end());
  const auto end = text.rfind("</mujoco>");
  if (end == std::string::npos) throw std::logic_error("scene.xml has no </mujoco>");
  text.insert(end, keyframe_xml);
  scene.assign(text.begin(), text.end());
}

}  // namespace sm7::app
