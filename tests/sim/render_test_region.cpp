// A region render (Renderer::render(camera, PixelRect)) gives exactly the full frame's pixels of
// that region: over robot poses, cameras, crop positions and sizes (320 x 320 and crops touching
// every edge of the image among them), not one grey level differs.
#include <gtest/gtest.h>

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

TEST_F(RegionRender, CropsEqualTheFullFramesRegionExactly) {
  World world(testing::two_camera_scene());
  Renderer renderer(world);
  CounterRng rng(20261213);
  long total = 0, differing = 0;
  for (int pose = 0; pose < 6; ++pose) {
    random_pose(world, rng);
    for (int camera = 0; camera < world.camera_count(); ++camera) {
      const sm7::GrayImage full = renderer.render(camera);
      const int W = full.width, H = full.height;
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
        ASSERT_EQ(crop.width, r.width);
        ASSERT_EQ(crop.height, r.height);
        const int d = differing_pixels(full, crop, r);
        EXPECT_EQ(d, 0) << "pose " << pose << " camera " << camera << " rect " << r.width << "x"
                        << r.height << " at (" << r.x << ", " << r.y << ")";
        differing += d, total += static_cast<long>(r.width) * r.height;
      }
    }
  }
  std::cout << differing << " of " << total << " pixels differ\n";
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
