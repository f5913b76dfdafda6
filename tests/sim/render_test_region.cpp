// A region render (Renderer::render(camera, PixelRect)) gives exactly the full frame's pixels of
// that region: over robot poses, cameras, crop positions and sizes (320 x 320 and crops touching
// every edge of the image among them), not one grey level differs; so too for cameras with
// calibrated square-pixel intrinsics (the frustum of K, principal points off the image's centre).
// Renderer::may_crop says which cameras may be cropped: not one whose image is a remap of an ideal
// render (distortion, non-square pixels); that none is on EGL is tested beside the other EGL
// renders (render_test_gl_backends.cpp: EGL and OSMesa never share a process).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "core/random.hpp"
#include "sim/renderer.hpp"
#include "sim/world.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

using testing::NoMujocoWarnings;

class RegionRender : public NoMujocoWarnings {};

// Every joint of the model at a draw inside its range.
void random_pose(World& world, CounterRng& rng) {
  const mjModel* m = world.model();
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) continue;
    const double lo = m->jnt_range[2 * j], hi = m->jnt_range[2 * j + 1];
    world.data()->qpos[m->jnt_qposadr[j]] = lo + (hi - lo) * rng.uniform();
  }
  world.forward();
}

int differing_pixels(const sm7::GrayImage& full, const sm7::GrayImage& crop, const PixelRect& r) {
  int n = 0;
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) n += full.at(r.x + x, r.y + y) != crop.at(x, y) ? 1 : 0;
  return n;
}

// Over 6 poses, every camera of `spec` (640 x 480 each) and 21 crops per camera: the number of
// pixels whose grey level differs between the crop and the whole frame there (printed too).
long differing_over_poses(const SceneSpec& spec, std::uint64_t seed) {
  World world(spec);
  Renderer renderer(world);
  CounterRng rng(seed);
  long total = 0, differing = 0;
  for (int pose = 0; pose < 6; ++pose) {
    random_pose(world, rng);
    for (int camera = 0; camera < world.camera_count(); ++camera) {
      EXPECT_TRUE(renderer.may_crop(camera)) << spec.cameras[camera].name;
      const sm7::GrayImage full = renderer.render(camera);
      const int W = full.width, H = full.height;
      EXPECT_EQ(W, 640);
      EXPECT_EQ(H, 480);
      std::vector<PixelRect> rects = {{160, 80, 320, 320}, {0, 0, 320, 320},  {320, 160, 320, 320},
                                      {0, 0, W, H},        {0, 200, 64, 280}, {600, 0, 40, 40},
                                      {17, 33, 163, 163},  {0, 479, 640, 1},  {639, 0, 1, 480}};
      for (int k = 0; k < 12; ++k) {
        const int w = 1 + static_cast<int>(rng.uniform() * (W - 1));
        const int h = 1 + static_cast<int>(rng.uniform() * (H - 1));
        rects.push_back({static_cast<int>(rng.uniform() * (W - w + 1)),
                         static_cast<int>(rng.uniform() * (H - h + 1)), w, h});
      }
      for (const PixelRect& r : rects) {
        const sm7::GrayImage crop = renderer.render(camera, r);
        EXPECT_EQ(crop.width, r.width);
        EXPECT_EQ(crop.height, r.height);
        if (crop.width != r.width || crop.height != r.height) return -1;
        const int d = differing_pixels(full, crop, r);
        EXPECT_EQ(d, 0) << "pose " << pose << " camera " << spec.cameras[camera].name << " rect "
                        << r.width << "x" << r.height << " at (" << r.x << ", " << r.y << ")";
        differing += d, total += static_cast<long>(r.width) * r.height;
      }
      // The whole frame shows something (a blank frame would make every crop equal).
      int lo = 255, hi = 0;
      for (std::uint8_t v : full.pixels) lo = std::min<int>(lo, v), hi = std::max<int>(hi, v);
      EXPECT_GT(hi - lo, 50) << spec.cameras[camera].name;
    }
  }
  std::cout << differing << " of " << total << " pixels differ\n";
  return differing;
}

TEST_F(RegionRender, CropsEqualTheFullFramesRegionExactly) {
  EXPECT_EQ(differing_over_poses(testing::two_camera_scene(), 20261213), 0);
}

// fovy_deg of a camera whose vertical focal length is fy_px (what the scenario loader gives MuJoCo).
double fovy_of(const CameraSpec& c) {
  return 2.0 * std::atan(0.5 * c.height_px / c.intrinsics->fy_px) * 180.0 / M_PI;
}

TEST_F(RegionRender, CropsOfSquarePixelIntrinsicsEqualTheFullFramesRegionExactly) {
  SceneSpec spec = testing::two_camera_scene();
  spec.cameras[0].name = "front_k", spec.cameras[1].name = "side_k";
  spec.cameras[0].intrinsics = Intrinsics{1515.3, 1515.3, 301.7, 252.4};
  spec.cameras[1].intrinsics = Intrinsics{1490.0, 1490.0, 350.9, 210.2};
  for (auto& c : spec.cameras) c.fovy_deg = fovy_of(c);
  EXPECT_EQ(differing_over_poses(spec, 20261214), 0);
}

// One camera of each kind the render plan knows (sim/render_plan.hpp), and whether it may be cropped.
struct CameraKind {
  CameraSpec camera;
  bool may_crop;
};
std::vector<CameraKind> camera_kinds() {
  const CameraSpec base = testing::two_camera_scene().cameras[0];
  std::vector<CameraKind> kinds(5, {base, false});
  kinds[0] = {base, true};  // fovy_deg: MuJoCo's frustum
  kinds[1].camera.name = "square_k", kinds[1].may_crop = true;  // the frustum of K, no remap
  kinds[1].camera.intrinsics = Intrinsics{1515.3, 1515.3, 301.7, 252.4};
  kinds[2].camera.name = "nonsquare_k";  // remapped to the aspect
  kinds[2].camera.intrinsics = Intrinsics{1530.0, 1510.0, 326.4, 233.1};
  kinds[3].camera.name = "distorted";  // fovy_deg with a distortion: remapped
  kinds[3].camera.distortion = Distortion{0.15, 0.0, 0.0, 0.0, 0.0};
  kinds[4].camera.name = "square_k_distorted";
  kinds[4].camera.intrinsics = Intrinsics{1515.3, 1515.3, 301.7, 252.4};
  kinds[4].camera.distortion = Distortion{-0.25, 0.1, 0.0005, -0.0004, 0.0};
  for (auto& k : kinds)
    if (k.camera.intrinsics) k.camera.fovy_deg = fovy_of(k.camera);
  return kinds;
}

TEST_F(RegionRender, MayCropOnlyCamerasDrawnWithoutARemap) {
  SceneSpec spec;
  const std::vector<CameraKind> kinds = camera_kinds();
  for (const auto& k : kinds) spec.cameras.push_back(k.camera);
  World world(spec);
  Renderer renderer(world);
  for (int c = 0; c < world.camera_count(); ++c) {
    EXPECT_EQ(renderer.may_crop(c), kinds[c].may_crop) << kinds[c].camera.name;
    if (!kinds[c].may_crop) {
      EXPECT_THROW(renderer.render(c, PixelRect{100, 100, 50, 50}), std::invalid_argument)
          << kinds[c].camera.name;
    }
  }
  EXPECT_FALSE(renderer.may_crop(-1));
  EXPECT_FALSE(renderer.may_crop(world.camera_count()));
}

TEST_F(RegionRender, RefusesARegionOutsideTheImage) {
  World world(testing::two_camera_scene());
  Renderer renderer(world);
  EXPECT_THROW(renderer.render(0, PixelRect{600, 0, 41, 10}), std::invalid_argument);
  EXPECT_THROW(renderer.render(0, PixelRect{-1, 0, 10, 10}), std::invalid_argument);
  EXPECT_THROW(renderer.render(0, PixelRect{0, 0, 0, 10}), std::invalid_argument);
  EXPECT_THROW(renderer.render(2, PixelRect{0, 0, 10, 10}), std::invalid_argument);
}

}  // namespace
}  // namespace sm7::sim
