#include "support_sim_fixture.hpp"

namespace sm7::sim::testing {

SceneSpec two_camera_scene() {
  SceneSpec s;
  s.cameras.push_back(
      {"front", {2650.0, -50.0, 800.0}, {450.0, -50.0, 200.0}, 18.0, 640, 480, {}, {}});
  s.cameras.push_back(
      {"side", {2300.0, 900.0, 700.0}, {450.0, -50.0, 200.0}, 18.0, 640, 480, {}, {}});
  return s;
}

}  // namespace sm7::sim::testing
