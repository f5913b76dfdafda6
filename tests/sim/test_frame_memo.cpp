// FrameMemo's key (sim/frame_memo.hpp) on scenes that mjv_updateScene made of the same world: equal
// for the same state (whatever a struct's padding holds), different when any value the renderer
// reads differs (a geom's position, colour or label, a light, the GL camera's frustum, a rendering
// flag, the model transform, the camera's index, any input of the camera's render plan); and the
// memo finds what was inserted under an equal key only.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "sim/frame_memo.hpp"
#include "sim/world.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

class FrameMemoKey : public testing::NoMujocoWarnings {
 protected:
  void SetUp() override {
    NoMujocoWarnings::SetUp();
    world_ = std::make_unique<World>(testing::two_camera_scene());
    mjv_defaultScene(&scene_);
    mjv_makeScene(world_->model(), &scene_, 2000);
    mjv_defaultOption(&option_);
    mjv_defaultCamera(&camera_);
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = 0;
    plan_ = plan_inputs(world_->spec().cameras[0]);
    update();
  }
  void TearDown() override {
    mjv_freeScene(&scene_);
    NoMujocoWarnings::TearDown();
  }
  void update() {
    mjv_updateScene(world_->model(), world_->data(), &option_, nullptr, &camera_, mjCAT_ALL,
                    &scene_);
  }
  std::unique_ptr<World> world_;
  mjvScene scene_;
  mjvOption option_;
  mjvCamera camera_;
  PlanInputs plan_;
};

TEST_F(FrameMemoKey, EqualForTheSameStateWhateverThePaddingHolds) {
  ASSERT_GT(scene_.ngeom, 3);
  const std::string a = FrameMemo::key(0, plan_, scene_);
  // The same values in geoms whose every byte was set to something else first.
  std::vector<mjvGeom> copy(static_cast<std::size_t>(scene_.ngeom));
  std::memset(copy.data(), 0xA5, copy.size() * sizeof(mjvGeom));
  for (std::size_t i = 0; i < copy.size(); ++i) {
    mjvGeom& g = copy[i];
    const mjvGeom& o = scene_.geoms[i];
    g.type = o.type, g.dataid = o.dataid, g.objtype = o.objtype, g.objid = o.objid;
    g.category = o.category, g.texid = o.texid, g.texuniform = o.texuniform;
    g.texcoord = o.texcoord, g.segid = o.segid;
    std::memcpy(g.texrepeat, o.texrepeat, sizeof g.texrepeat);
    std::memcpy(g.size, o.size, sizeof g.size), std::memcpy(g.pos, o.pos, sizeof g.pos);
    std::memcpy(g.mat, o.mat, sizeof g.mat), std::memcpy(g.rgba, o.rgba, sizeof g.rgba);
    g.emission = o.emission, g.specular = o.specular, g.shininess = o.shininess;
    g.reflectance = o.reflectance;
    std::strncpy(g.label, o.label, sizeof g.label);  // pads with zeros, unlike the original
    g.camdist = o.camdist, g.modelrbound = o.modelrbound, g.transparent = o.transparent;
  }
  mjvGeom* original = scene_.geoms;
  scene_.geoms = copy.data();
  EXPECT_EQ(FrameMemo::key(0, plan_, scene_), a);
  scene_.geoms = original;
  update();  // again, from the same state
  EXPECT_EQ(FrameMemo::key(0, plan_, scene_), a);
}

TEST_F(FrameMemoKey, DiffersWhenAnyValueTheRendererReadsDiffers) {
  const std::string a = FrameMemo::key(0, plan_, scene_);
  EXPECT_NE(FrameMemo::key(1, plan_, scene_), a);
  // change() alters one value; undo() puts it back where mjv_updateScene does not (the flags and
  // the transform are the caller's settings).
  const auto differs_after = [&](auto change, auto undo, const char* what) {
    change();
    EXPECT_NE(FrameMemo::key(0, plan_, scene_), a) << what;
    undo();
    update();
    ASSERT_EQ(FrameMemo::key(0, plan_, scene_), a) << what << ": not restored";
  };
  const auto nothing = [] {};
  const int last = scene_.ngeom - 1;
  differs_after(
      [&] { scene_.geoms[last].pos[0] = std::nextafter(scene_.geoms[last].pos[0], 1e9f); }, nothing,
      "a geom's position by one float step");
  differs_after([&] { scene_.geoms[0].rgba[2] += 0.25f; }, nothing, "a geom's colour");
  differs_after([&] { std::strcpy(scene_.geoms[0].label, "x"); }, nothing, "a geom's label");
  differs_after([&] { scene_.lights[0].diffuse[1] *= 0.5f; }, nothing, "a light");
  differs_after([&] { scene_.camera[0].frustum_top *= 1.01f; }, nothing, "the GL camera's frustum");
  differs_after([&] { scene_.flags[mjRND_SKYBOX] ^= 1; }, [&] { scene_.flags[mjRND_SKYBOX] ^= 1; },
                "a rendering flag");
  differs_after([&] { scene_.scale *= 2.0f; }, [&] { scene_.scale /= 2.0f; }, "the model's scale");
  differs_after([&] { scene_.ngeom -= 1; }, nothing, "one geom fewer");
}

// A lens camera's image is a remap the scene does not hold (sim/render_plan.hpp): the key holds the
// plan's inputs, each of which changes it.
TEST_F(FrameMemoKey, DiffersWhenAnyInputOfThePlanDiffers) {
  const std::string a = FrameMemo::key(0, plan_, scene_);
  const auto differs = [&](auto change, const char* what) {
    PlanInputs p = plan_;
    change(p);
    EXPECT_NE(FrameMemo::key(0, p, scene_), a) << what;
  };
  differs([](PlanInputs& p) { p.width_px += 1; }, "the width");
  differs([](PlanInputs& p) { p.height_px += 1; }, "the height");
  differs([](PlanInputs& p) { p.fovy_deg = std::nextafter(p.fovy_deg, 90.0); }, "fovy_deg");
  differs([](PlanInputs& p) { p.intrinsics = Intrinsics{800, 800, 319.5, 239.5}; }, "intrinsics");
  PlanInputs calibrated = plan_;
  calibrated.intrinsics = Intrinsics{800, 800, 319.5, 239.5};
  const std::string k = FrameMemo::key(0, calibrated, scene_);
  for (double Intrinsics::*f :
       {&Intrinsics::fx_px, &Intrinsics::fy_px, &Intrinsics::cx_px, &Intrinsics::cy_px}) {
    PlanInputs p = calibrated;
    (*p.intrinsics).*f += 0.5;
    EXPECT_NE(FrameMemo::key(0, p, scene_), k) << "an intrinsic";
  }
  for (double Distortion::*f :
       {&Distortion::k1, &Distortion::k2, &Distortion::p1, &Distortion::p2, &Distortion::k3}) {
    PlanInputs p = plan_;
    p.distortion.*f = 1e-3;
    EXPECT_NE(FrameMemo::key(0, p, scene_), a) << "a distortion coefficient";
  }
  differs([](PlanInputs& p) { p.image = LensImage::kRectified; }, "the image asked for");
}

TEST_F(FrameMemoKey, FindsOnlyWhatWasInsertedUnderAnEqualKey) {
  FrameMemo memo(std::size_t{1} << 20);
  GrayImage frame(4, 3);
  frame.pixels[5] = 77;
  memo.insert(FrameMemo::key(0, plan_, scene_), frame);
  EXPECT_EQ(memo.find(FrameMemo::key(1, plan_, scene_)), nullptr);
  const GrayImage* found = memo.find(FrameMemo::key(0, plan_, scene_));
  ASSERT_NE(found, nullptr);
  EXPECT_EQ(found->pixels, frame.pixels);
  EXPECT_EQ(memo.hits(), 1);
  EXPECT_EQ(memo.misses(), 1);
}

}  // namespace
}  // namespace sm7::sim
