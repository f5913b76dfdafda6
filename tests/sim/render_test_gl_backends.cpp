// The two GL back ends (sim/gl_backend.hpp) against each other. Each renders in a process of its own
// (a forked child: the two libraries never share a process), the same scene with textures, an
// obstacle, the target marker and three cameras of two sizes, in eight robot poses; the parent
// compares every grey image, colour image, segmentation and depth image of the two. Here both run
// Mesa's llvmpipe (OSMesa, and EGL's software device), the same rasterizer on the same commands, so
// the tolerance is zero: any difference is a difference of what the renderer asks for (a default
// framebuffer against MuJoCo's framebuffer object, a row order, a channel). The child also reports
// its /proc/self/maps: the back end it used is mapped, the other one's library is not.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <iterator>
#include <string>
#include <vector>

#include "sim/gl_backend.hpp"
#include "sim/procedural_texture.hpp"
#include "sim/renderer.hpp"
#include "sim/world.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

SceneSpec textured_scene() {
  SceneSpec s = testing::two_camera_scene();
  s.cameras.push_back({"top", {900.0, -400.0, 2200.0}, {450.0, -50.0, 150.0}, 30.0, 320, 240, {}, {}});
  s.obstacles.push_back({"box", ObstacleShape::kBox, {60.0, 40.0, 80.0}, 0.25, false});
  s.headlight_scale = 0.8;
  TextureParams floor;
  floor.kind = TextureKind::kChecker;
  TextureParams background;
  background.kind = TextureKind::kNoise;
  background.seed = 7;
  s.appearance.floor_texture_png = procedural_texture_png(floor);
  s.appearance.background_texture_png = procedural_texture_png(background);
  s.appearance.key_light = KeyLight{{-0.3, 0.4, -0.9}, 0.5};
  return s;
}

// Eight joint sets (θ1, θ2 rad, d3 mm, θ4 rad) across the workspace, set straight into qpos: the
// images are compared, not the servo.
const double kPoses[8][4] = {{0.0, 0.0, 0.0, 0.0},      {-0.05, -1.05, 140.0, 1.1},
                             {0.6, -0.8, 60.0, -0.4},   {-0.9, 1.2, 180.0, 2.0},
                             {1.3, -0.3, 20.0, 0.7},    {-1.5, 0.9, 100.0, -1.9},
                             {0.3, 2.0, 150.0, 3.0},    {-0.4, -2.2, 5.0, -2.8}};

void set_pose(World& world, const double pose[4]) {
  const char* joints[4] = {"theta1", "theta2", "d3", "theta4"};
  for (int k = 0; k < 4; ++k) {
    const int j = mj_name2id(world.model(), mjOBJ_JOINT, joints[k]);
    world.data()->qpos[world.model()->jnt_qposadr[j]] = k == 2 ? pose[k] / 1000.0 : pose[k];
  }
}

template <typename T>
void put(std::ofstream& out, const std::vector<T>& v) {
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}

// Runs in the child: every image of every pose and camera into `path`, then the back end's name
// and which GL libraries the process maps into `path`.maps.
void render_all(GlBackend backend, const std::string& path) {
  select_gl_backend(backend);
  World world(textured_scene());
  Renderer renderer(world);
  std::ofstream out(path, std::ios::binary);
  for (int p = 0; p < 8; ++p) {
    set_pose(world, kPoses[p]);
    // The obstacle in front of the tool in odd poses, parked in even ones.
    if (p % 2 == 1)
      world.place_mocap("box", world.tool_point_mm() + Eigen::Vector3d(250.0, 0.0, 40.0));
    else
      world.park_mocap("box");
    world.forward();
    for (int c = 0; c < world.camera_count(); ++c) {
      put(out, renderer.render(c).pixels);
      put(out, renderer.render_rgb(c).rgb);
      put(out, renderer.render_geom_ids(c));
      put(out, renderer.render_depth_mm(c));
    }
  }
  std::ifstream maps_in("/proc/self/maps");
  const std::string maps{std::istreambuf_iterator<char>(maps_in), {}};
  std::ofstream(path + ".maps") << maps;
}

struct Rendered {
  std::vector<char> bytes;
  std::string maps;
};

Rendered render_in_child(GlBackend backend) {
  const std::string path =
      ::testing::TempDir() + "gl_" + gl_backend_name(backend) + "_" + std::to_string(getpid());
  const pid_t pid = fork();
  if (pid == 0) {
    int code = 0;
    try {
      render_all(backend, path);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s child: %s\n", gl_backend_name(backend), e.what());
      code = 1;
    }
    std::fflush(nullptr);
    _exit(code);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << gl_backend_name(backend) << " child failed (status " << status << ")";
  Rendered r;
  std::ifstream in(path, std::ios::binary);
  r.bytes.assign(std::istreambuf_iterator<char>(in), {});
  std::ifstream maps(path + ".maps");
  r.maps.assign(std::istreambuf_iterator<char>(maps), {});
  std::remove(path.c_str());
  std::remove((path + ".maps").c_str());
  return r;
}

TEST(GlBackends, EglRendersTheSameImagesAsOsmesaAndNeitherLoadsTheOther) {
  const Rendered osmesa = render_in_child(GlBackend::kOsmesa);
  const Rendered egl = render_in_child(GlBackend::kEgl);

  // Per (pose, camera): grey W*H bytes, RGB 3*W*H, ids 4*W*H, depth 8*W*H: 16 bytes per pixel.
  const std::size_t per_pose = 16u * (640 * 480 * 2 + 320 * 240);
  ASSERT_EQ(osmesa.bytes.size(), 8 * per_pose);
  ASSERT_EQ(egl.bytes.size(), osmesa.bytes.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < osmesa.bytes.size(); ++i) differing += osmesa.bytes[i] != egl.bytes[i];
  EXPECT_EQ(differing, 0u) << "bytes of the images that differ between the back ends";

  // The images show something: the grey images are not uniform (a blank frame on both would pass).
  const std::size_t grey0 = 640 * 480;
  int lo = 255, hi = 0;
  for (std::size_t i = 0; i < grey0; ++i) {
    lo = std::min(lo, static_cast<int>(static_cast<unsigned char>(osmesa.bytes[i])));
    hi = std::max(hi, static_cast<int>(static_cast<unsigned char>(osmesa.bytes[i])));
  }
  EXPECT_GT(hi - lo, 100);

  EXPECT_NE(osmesa.maps.find("libOSMesa"), std::string::npos);
  EXPECT_EQ(osmesa.maps.find("libEGL"), std::string::npos) << "the OSMesa process mapped libEGL";
  EXPECT_NE(egl.maps.find("libEGL"), std::string::npos);
  EXPECT_EQ(egl.maps.find("libOSMesa"), std::string::npos) << "the EGL process mapped libOSMesa";
}

}  // namespace
}  // namespace sm7::sim
