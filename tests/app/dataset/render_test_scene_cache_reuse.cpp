// A dataset sample made with a worker's scene cache (app/dataset/scene_cache.hpp: a scene of the
// same structure updated in place) is byte for byte the sample made with a scene built for it: over
// random sequences of samples of two specs sharing one cache, whose draws vary every key a dataset
// spec varies per sample (camera poses and fields of view, the headlight, the sensor, the
// obstacles, the floor and background textures, the key light, the tag's size, the robot's pose),
// on cameras with lenses (fovy_deg with a distortion, whose image is a remap of an ideal render;
// non-square intrinsics; a spec keeps their fields of view, which their lens holds for) and without
// (their fields of view drawn), of two camera counts and two resolutions, grey and colour.
// The labels (JSON, every double written exactly) and the PNG bytes of every image are compared.
// The sequences are drawn with core/random.hpp.
#include <gtest/gtest.h>

#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include "app/dataset/sample.hpp"
#include "app/dataset/scene_cache.hpp"
#include "app/scenario/dataset_spec.hpp"
#include "core/random.hpp"
#include "core/seeds.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::ScratchDir;

// Three cameras about 1.15 m from the middle of the poses drawn, 160 x 120 pixels: cam0 with
// fovy_deg and a distortion (the remap's plan is made from both), cam1 a pinhole, cam2 with
// non-square intrinsics.
const char* const kLensScene = R"(name: small_lens
cameras:
  - {name: cam0, position_mm: [1560, -95, 570], look_at_mm: [480, -95, 190], fovy_deg: 20, distortion: {k1: -0.12, k2: 0.02, p1: 0.0004}, resolution_px: [160, 120]}
  - {name: cam1, position_mm: [1361, 566, 520], look_at_mm: [480, -95, 190], fovy_deg: 20, resolution_px: [160, 120]}
  - {name: cam2, position_mm: [1361, -756, 520], look_at_mm: [480, -95, 190], intrinsics: {fx_px: 340, fy_px: 334, cx_px: 81.5, cy_px: 58.0}, resolution_px: [160, 120]}
target:
  position_mm: [512.949, -243.686, 132.3]
trajectory:
  steps: 4
  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}
  approach_mm: [512.949, -243.686, 142.3]
)";

// Two pinhole cameras, 192 x 144.
const char* const kPairScene = R"(name: small_pair
cameras:
  - {name: front, position_mm: [1560, -95, 570], look_at_mm: [480, -95, 190], fovy_deg: 22, resolution_px: [192, 144]}
  - {name: side, position_mm: [1361, 566, 520], look_at_mm: [480, -95, 190], fovy_deg: 22, resolution_px: [192, 144]}
target:
  position_mm: [512.949, -243.686, 132.3]
trajectory:
  steps: 4
  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}
  approach_mm: [512.949, -243.686, 142.3]
)";

// Poses around the scenes' look-at point (θ1 ≈ 19°, θ2 ≈ −85°, d3 ≈ 83 mm puts P there).
const char* const kDraws = R"(
poses:
  mode: joint_limits
  theta1_deg: [10, 30]
  theta2_deg: [-95, -75]
  d3_mm: [60, 110]
  tool_yaw_deg: [-20, 20]
lighting:
  headlight_scale: [0.7, 1.3]
sensor:
  read_noise_dn: [0.5, 2.0]
  shot_noise_gain_dn: [0.005, 0.02]
  blur_sigma_px: [0, 0.8]
obstacles:
  count: [0, 1]
  shapes: [box, sphere, cylinder]
  size_mm: [40, 120]
  distance_mm: [150, 500]
  lateral_offset: [0, 1.0]
  grey: [0.1, 0.6]
  occluded_share: 0.6
)";

const char* const kCameras = R"(cameras:
  position_jitter_mm: 20
  look_at_jitter_mm: 10
)";
const char* const kFieldOfView = "  fovy_scale: [0.9, 1.1]\n";

const char* const kAppearance = R"(appearance:
  floor_textures: [checker, stripes, gradient, noise]
  background_textures: [checker, stripes, gradient, noise]
  texture_period_px: [8, 64]
  tag_side_mm: [55, 100]
  key_light: {azimuth_deg: [-90, 90], elevation_deg: [25, 75], diffuse: [0.1, 0.6]}
  color: rgb
)";

// Everything a sample writes, as bytes.
std::string bytes_of(const SampleFiles& f) {
  std::string out = f.labels.dump();
  for (const auto& [name, png] : f.images) {
    out += '\0' + name + '\0';
    out.append(png.begin(), png.end());
  }
  return out;
}

TEST(SceneCacheReuse, ASampleFromTheCacheIsTheSampleOfANewScene) {
  const ScratchDir dir("scene_cache_reuse");
  dir.write("lens.yaml", kLensScene);
  dir.write("pair.yaml", kPairScene);
  const std::string lens =
      std::string("seed: 11\nsamples: 1000\nscene: lens.yaml\n") + kDraws + kCameras;
  const std::string pair = std::string("seed: 12\nsamples: 1000\nscene: pair.yaml\n") + kDraws +
                           kCameras + kFieldOfView + kAppearance;
  const std::vector<DatasetSpec> specs = {
      load_dataset_spec(dir.write("lens_grey.yaml", lens).string()),
      load_dataset_spec(dir.write("pair_rgb.yaml", pair).string())};
  vision::TagDetector detector = make_dataset_detector();
  constexpr int kSequences = 3, kSamples = 10;
  int tried = 0;
  std::size_t built = 0;
  for (int sequence = 0; sequence < kSequences; ++sequence) {
    CounterRng rng(derive_seed(20261222, {static_cast<std::uint64_t>(sequence)}));
    SceneCache scenes;  // one worker's, over the whole sequence
    for (int k = 0; k < kSamples; ++k) {
      const DatasetSpec& spec = specs[rng.uniform() < 0.5 ? 0 : 1];
      const int index = static_cast<int>(1000 * rng.uniform());
      SCOPED_TRACE(spec.name + " sample " + std::to_string(index));
      const std::string reused = bytes_of(make_sample(spec, index, detector, scenes));
      const std::string fresh = bytes_of(make_sample(spec, index, detector));  // a scene of its own
      EXPECT_TRUE(reused == fresh) << "the sample's files differ";
      ++tried;
    }
    built += scenes.built();
  }
  std::cout << "scene cache reuse: " << tried << " samples, " << tried - static_cast<int>(built)
            << " of them on an updated scene\n";
  // The test means something only if scenes were updated in place: the two specs have four
  // structures (obstacles.count 0 or 1), which the cache holds at once, so at most four samples of
  // a sequence build a scene.
  EXPECT_GE(tried - static_cast<int>(built), tried - 4 * kSequences);
}

}  // namespace
}  // namespace sm7::app
