// export-scene writes a keyframe per trajectory step: loaded by MuJoCo itself (mj_loadXML), each
// key puts the tool point P where equation (1) puts the trajectory's joints, and every obstacle
// where `run` has it at that step: 400 mm in front of the tag on the line of sight of each camera
// its rule hides the tag from at that step, parked below the floor otherwise.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "app/rig/sim_rig.hpp"
#include "app/rig/sim_setup.hpp"
#include "app/scenario/scenario.hpp"
#include "controller/sm7_kinematics.hpp"
#include "sim/scene_builder.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir

// Settling holds every joint within 1e-6 rad and 1e-4 mm of its command (sim/robot.hpp): at the
// arm's 650 mm reach, two revolute joints and the linear axis move P by at most ~0.0015 mm.
constexpr double kToolTolMm = 0.005;
constexpr double kPlacementTolMm = 1e-6;

Eigen::Vector3d mm(const mjtNum* v) {
  return 1000.0 * Eigen::Vector3d(v[0], v[1], v[2]);
}

TEST(ExportScene, AKeyframePerStepAsTheRunSeesIt) {
  const std::string path = std::string(SM7_SOURCE_DIR) + "/scenes/examples/minimal.yaml";
  const Scenario scenario = load_scenario(path);
  const ScratchDir dir("export-keys");
  const auto r = run_cli("export-scene '" + path + "' -o '" + (dir / "scene").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  char error[1000] = "";
  const std::string xml = (dir / "scene" / sim::kSceneFile).string();
  const std::unique_ptr<mjModel, decltype(&mj_deleteModel)> m(
      mj_loadXML(xml.c_str(), nullptr, error, sizeof(error)), &mj_deleteModel);
  ASSERT_TRUE(m) << error;
  const std::unique_ptr<mjData, decltype(&mj_deleteData)> d(mj_makeData(m.get()), &mj_deleteData);
  const int steps = static_cast<int>(scenario.trajectory.size());
  ASSERT_EQ(m->nkey, steps);
  const int site = mj_name2id(m.get(), mjOBJ_SITE, "P");
  const int tag = mj_name2id(m.get(), mjOBJ_GEOM, "tool_tag");
  ASSERT_GE(site, 0);
  ASSERT_GE(tag, 0);
  int placed = 0, parked = 0;
  for (int k = 0; k < steps; ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    char name[16];
    std::snprintf(name, sizeof(name), "step_%02d", k);
    EXPECT_EQ(mj_name2id(m.get(), mjOBJ_KEY, name), k);
    mj_resetDataKeyframe(m.get(), d.get(), k);
    mj_forward(m.get(), d.get());
    const Eigen::Vector3d P = mm(d->site_xpos + 3 * site);
    EXPECT_LT((P - controller::forward_kinematics(scenario.trajectory[k])).norm(), kToolTolMm);
    // The tag face's centre: the plate's centre moved out by its half-thickness along its normal
    // (the geom's z axis), as sim/tag_geometry.cpp defines it.
    const mjtNum* R = d->geom_xmat + 9 * tag;
    const Eigen::Vector3d tag_mm =
        mm(d->geom_xpos + 3 * tag) + 1000.0 * m->geom_size[3 * tag + 2] * Eigen::Vector3d(R[2], R[5], R[8]);
    for (int rule = 0; rule < static_cast<int>(scenario.obstacles.size()); ++rule) {
      const ObstacleRule& o = scenario.obstacles[rule];
      const bool active = std::binary_search(o.steps.begin(), o.steps.end(), k);
      for (int c = 0; c < static_cast<int>(scenario.cameras.size()); ++c) {
        if (!o.hides_from(scenario.cameras[c].name)) continue;
        const int body =
            mj_name2id(m.get(), mjOBJ_BODY, obstacle_body_name(rule, scenario.cameras[c].name).c_str());
        ASSERT_GE(body, 0);
        const Eigen::Vector3d at = mm(d->xpos + 3 * body);
        if (active) {
          const Eigen::Vector3d towards = (mm(d->cam_xpos + 3 * c) - tag_mm).normalized();
          EXPECT_LT((at - (tag_mm + kScreenDistanceMm * towards)).norm(), kPlacementTolMm);
          ++placed;
        } else {
          EXPECT_NEAR(at.z(), sim::kParkedZMm, kPlacementTolMm);
          ++parked;
        }
      }
    }
  }
  EXPECT_GT(placed, 0) << "the scenario has occluded steps";
  EXPECT_GT(parked, 0);
  EXPECT_NE(r.out.find("a keyframe per trajectory step (" + std::to_string(steps)),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace sm7::app
