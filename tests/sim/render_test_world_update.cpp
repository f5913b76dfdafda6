// World::update against a World built anew: for scenes of one structure that differ in every value
// update changes (camera poses, fields of view and lenses, obstacle shapes, sizes, greys and
// emission, the headlight, the floor and background textures, the key light, the tag's size), the
// updated model equals the compiled one in every array and setting MuJoCo's model holds (mjxmacro.h
// lists them), and a renderer of the updated world, told nothing, draws the same pixels as a
// renderer of the new world, also after another renderer was made and destroyed beside it. A
// scene of another structure is refused.
#include <gtest/gtest.h>

#include <mujoco/mjxmacro.h>

#include <cstring>
#include <string>
#include <vector>

#include "sim/procedural_texture.hpp"
#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "sim/world.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

using testing::NoMujocoWarnings;

// Every array of the model that differs between a and b, by name ("" when they are equal).
std::string differing_fields(const mjModel* a, const mjModel* b) {
  std::string out;
  const mjModel* m = a;
#define X(name) const int name = m->name;
  MJMODEL_INTS
#undef X
#define X(type, name, nr, nc)                                                            \
  if (a->nr != b->nr ||                                                                  \
      std::memcmp(a->name, b->name, sizeof(type) * static_cast<std::size_t>(nr) * (nc))) \
    out += std::string(#name) + " ";
  MJMODEL_POINTERS
#undef X
  if (std::memcmp(&a->opt, &b->opt, sizeof(a->opt))) out += "opt ";
  if (std::memcmp(&a->vis, &b->vis, sizeof(a->vis))) out += "vis ";
  if (std::memcmp(&a->stat, &b->stat, sizeof(a->stat))) out += "stat ";
  return out;
}

SceneSpec base_scene() {
  SceneSpec s = testing::two_camera_scene();
  s.obstacles.push_back({"ob0", ObstacleShape::kBox, {60.0, 40.0, 80.0}, 0.25, false});
  s.obstacles.push_back({"ob1", ObstacleShape::kSphere, {50.0, 50.0, 50.0}, 0.5, false});
  TextureParams floor, background;
  background.kind = TextureKind::kStripes;
  s.appearance.floor_texture_png = procedural_texture_png(floor);
  s.appearance.background_texture_png = procedural_texture_png(background);
  return s;
}

// The k-th variant: every value update changes, changed.
SceneSpec variant(int k) {
  SceneSpec s = base_scene();
  const double t = 0.37 * (k + 1);
  for (auto& c : s.cameras) {
    c.position_mm += Eigen::Vector3d(13.1 * t, -7.3 * t, 5.9 * t);
    c.look_at_mm += Eigen::Vector3d(-3.3 * t, 2.1 * t, 4.4 * t);
    c.fovy_deg *= 1.0 + 0.0123456789 * (k + 1);
  }
  // Lenses: camera 1 keeps one distortion while its field of view changes (its render plan is made
  // from both, sim/render_plan.hpp); camera 0 has non-square intrinsics of its own in odd variants.
  s.cameras[1].distortion = Distortion{-0.12, 0.03, 0.0, 0.0, 0.0};
  if (k % 2 == 1) s.cameras[0].intrinsics = Intrinsics{1500.0 + 10 * k, 1480.0, 322.0, 236.0 + k};
  const ObstacleShape shapes[3] = {ObstacleShape::kCylinder, ObstacleShape::kBox,
                                   ObstacleShape::kSphere};
  s.obstacles[0].shape = shapes[k % 3];
  s.obstacles[0].half_size_mm = Eigen::Vector3d(31.7 + 9 * t, 22.9 + t, 47.3 + 3 * t);
  s.obstacles[0].grey = 0.123456789 * (k + 1);
  s.obstacles[1].shape = shapes[(k + 1) % 3];
  s.obstacles[1].half_size_mm = Eigen::Vector3d(41.3 * t, 17.77 * t, 33.3 + t);
  s.obstacles[1].emissive = k % 2 == 0;
  s.headlight_scale = 0.7 + 0.111111 * k;
  TextureParams floor, background;
  floor.kind = TextureKind::kNoise;
  floor.seed = 100 + k;
  floor.colour_a = Eigen::Vector3d(0.1 * k, 0.3, 0.5);
  background.kind = TextureKind::kGradient;
  background.angle_deg = 17.0 * k;
  s.appearance.floor_texture_png = procedural_texture_png(floor);
  s.appearance.background_texture_png = procedural_texture_png(background);
  if (k % 2 == 1) s.appearance.key_light = KeyLight{{-0.2 * k, 0.5, -0.9}, 0.1 + 0.1 * k};
  s.appearance.tag_scale = 0.8 + 0.15 * k;
  return s;
}

class WorldUpdate : public NoMujocoWarnings {};

TEST_F(WorldUpdate, GivesTheModelAndTheImagesOfANewWorld) {
  World updated(base_scene());
  Renderer updated_renderer(updated);
  ASSERT_NE(differing_fields(updated.model(), World(variant(0)).model()), "")
      << "the variants must differ from the base scene";
  // The key light and the tag's size change and change back: variants 1 and 3 have a key light,
  // 0 and 2 the model's own.
  for (int k = 0; k < 4; ++k) {
    const SceneSpec next = variant(k);
    updated.update(next);
    World fresh(next);
    EXPECT_EQ(differing_fields(updated.model(), fresh.model()), "") << "variant " << k;

    // The same state: the robot moved by physics, obstacles placed in view of the cameras.
    for (World* w : {&updated, &fresh}) {
      SimRobot robot(*w);
      robot.move_to({-0.05 + 0.1 * k, -1.05, 140.0, 1.1});
      w->place_mocap("ob0", w->tool_point_mm() + Eigen::Vector3d(300.0, 40.0, 0.0));
      w->place_mocap("ob1", w->tool_point_mm() + Eigen::Vector3d(200.0, -120.0, 60.0));
      w->forward();
    }
    ASSERT_EQ(
        std::memcmp(updated.data()->qpos, fresh.data()->qpos, sizeof(mjtNum) * updated.model()->nq),
        0)
        << "variant " << k << ": the physics differs";
    Renderer fresh_renderer(fresh);
    {
      // A renderer made and destroyed beside the reused one (a worker keeps several), while the
      // reused one's context is current, leaves it intact.
      Renderer other(updated);
      other.render(0);
      updated_renderer.render(0);
    }
    for (int c = 0; c < fresh.camera_count(); ++c) {
      EXPECT_EQ(updated_renderer.render(c).pixels, fresh_renderer.render(c).pixels)
          << "variant " << k << " camera " << c;
      EXPECT_EQ(updated_renderer.render_rgb(c).rgb, fresh_renderer.render_rgb(c).rgb)
          << "variant " << k << " camera " << c;
      EXPECT_EQ(updated_renderer.render_geom_ids(c), fresh_renderer.render_geom_ids(c))
          << "variant " << k << " camera " << c;
      EXPECT_EQ(updated_renderer.render_depth_mm(c), fresh_renderer.render_depth_mm(c))
          << "variant " << k << " camera " << c;
    }
  }
  // What update would get wrong: another structure, refused.
  SceneSpec fewer = variant(0);
  fewer.obstacles.pop_back();
  SceneSpec bigger = variant(0);
  bigger.cameras[1].width_px = 800;
  SceneSpec untextured = variant(0);
  untextured.appearance.background_texture_png.clear();
  for (const SceneSpec* other : {&fewer, &bigger, &untextured}) {
    EXPECT_FALSE(same_structure(updated.spec(), *other));
    EXPECT_THROW(updated.update(*other), std::invalid_argument);
  }
  EXPECT_TRUE(same_structure(updated.spec(), variant(3)));
}

TEST_F(WorldUpdate, SaysWhetherATexturesPixelsChanged) {
  World updated(variant(0));
  Renderer renderer(updated);
  const auto texture_bytes = [&] {
    const mjModel* m = updated.model();
    return std::vector<mjtByte>(m->tex_rgb, m->tex_rgb + m->ntexdata);
  };
  // Moved cameras and changed obstacles, the same texture pixels: false, and a renderer that did
  // not upload its textures again draws what a new world's renderer draws.
  SceneSpec moved = variant(0);
  for (auto& c : moved.cameras) c.position_mm += Eigen::Vector3d(25.0, -10.0, 5.0);
  moved.obstacles[0].grey = 0.9;
  const std::vector<mjtByte> before = texture_bytes();
  EXPECT_FALSE(updated.update(moved));
  EXPECT_EQ(texture_bytes(), before);
  World fresh(moved);
  Renderer fresh_renderer(fresh);
  for (int c = 0; c < fresh.camera_count(); ++c)
    EXPECT_EQ(renderer.render(c).pixels, fresh_renderer.render(c).pixels) << "camera " << c;
  // Other floor and background textures: true, and the model's texture bytes did change.
  EXPECT_TRUE(updated.update(variant(1)));
  EXPECT_NE(texture_bytes(), before);
  // The tag's size alone: the answer is again whether the model's texture bytes changed.
  SceneSpec tag = variant(1);
  tag.appearance.tag_scale = 1.3;
  const std::vector<mjtByte> textured = texture_bytes();
  EXPECT_EQ(updated.update(tag), texture_bytes() != textured);
}

TEST_F(WorldUpdate, FilesAreThoseOfTheNewScene) {
  World updated(base_scene());
  updated.update(variant(2));
  const SceneFiles expected = build_scene_files(variant(2));
  EXPECT_TRUE(updated.files() == expected);
}

}  // namespace
}  // namespace sm7::sim
