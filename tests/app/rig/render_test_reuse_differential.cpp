// A reused cell gives exactly what a fresh cell gives, over random sequences of scenes: each
// sequence starts from a small scene (cameras of 160 x 120 pixels, a few steps) and changes a random
// set of the keys a sweep can vary at each next scene (the camera count, a camera's pose, fovy_deg,
// intrinsics, distortion, bump and jitter, the resolution, the obstacles, the target, the
// trajectory, the sensor, the method, and --full-frames beside the scenario). Every scene runs on
// one cell slot through cell_for (taken over when the structure allows, as a sweep's and paper's
// workers do) and on a cell built for it: trial 0 with every frame handed to a sink (the frames
// compared byte for byte), trial 1 without (regions and kept frames, as `run` makes it), both
// trials' results compared bit for bit (their wire lines, app/rig/trial_wire.hpp: every double as
// its bits; the method's wall time, a timing, left out). The draws come from core/random.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/rig/frame_sink.hpp"
#include "app/rig/sim_setup.hpp"
#include "app/rig/trial.hpp"
#include "app/rig/trial_wire.hpp"
#include "app/scenario/scenario.hpp"
#include "core/random.hpp"
#include "core/seeds.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::ScratchDir;

// Every frame a trial makes, with where it was made, as one string of bytes.
class FrameBytes : public FrameSink {
 public:
  void frame(const controller::Look& look, int camera, const GrayImage& image,
             const std::optional<vision::Detection>&) override {
    std::ostringstream head;
    head << controller::to_string(look.kind) << ' ' << look.index << ' ' << camera << ' '
         << image.width << 'x' << image.height << '\n';
    bytes += head.str();
    bytes.append(image.pixels.begin(), image.pixels.end());
    ++frames;
  }
  std::string bytes;
  int frames = 0;
};

// One camera's keys.
struct CameraDraw {
  double dp[3] = {0, 0, 0}, dl[3] = {0, 0, 0};  // position and look-at offsets, mm
  double fovy_deg = 18.0;
  bool intrinsics = false;  // instead of fovy_deg
  double fx_scale = 1.0, fy_scale = 1.0, dcx = 0.0, dcy = 0.0;
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0;
  int bump_step = -1;  // -1: none
  double bump_t[3] = {0, 0, 0}, bump_r[3] = {0, 0, 0};
  double jitter_t = 0, jitter_r = 0;  // 0: none
};

// A scene's keys, written out as a scenario file.
struct SceneDraw {
  int cameras = 3;
  int width = 160;  // height 3/4 of it
  CameraDraw camera[3];
  double target_d[3] = {0, 0, 0};
  bool projection = false;
  int steps = 5;
  double approach_dz = 10.0;
  int obstacles = 0;  // 0 none, 1 region B type 1, 2 steps [1, 2] of camera 1 only
  double read_noise = 1.0, shot_gain = 0.0125, blur = 0.0;
  int method = 0;
  bool full_frames = false;
};

const char* const kMethods[] = {"paper", "weighted", "{name: refine, rounds: 1}", "changepoint"};

// Cameras about 1.15 m from the middle of the motion, which fills 160 x 120 pixels at fovy 18.
const double kPosition[3][3] = {{1560, -95, 570}, {1361, 566, 520}, {1361, -756, 520}};
const double kLookAt[3] = {480, -95, 190};

std::string vec(const double a[3], const double b[3]) {
  std::ostringstream s;
  s.precision(17);
  s << '[' << a[0] + b[0] << ", " << a[1] + b[1] << ", " << a[2] + b[2] << ']';
  return s.str();
}

std::string scenario_yaml(const SceneDraw& d) {
  const int height = d.width * 3 / 4;
  std::ostringstream y;
  y.precision(17);
  y << "name: variation\nseed: 77\ncameras:\n";
  for (int c = 0; c < d.cameras; ++c) {
    const CameraDraw& k = d.camera[c];
    y << "  - name: cam" << c << "\n    position_mm: " << vec(kPosition[c], k.dp)
      << "\n    look_at_mm: " << vec(kLookAt, k.dl) << "\n    resolution_px: [" << d.width << ", "
      << height << "]\n";
    if (k.intrinsics) {
      const double f = 0.5 * height / std::tan(0.5 * k.fovy_deg * M_PI / 180.0);
      y << "    intrinsics: {fx_px: " << f * k.fx_scale << ", fy_px: " << f * k.fy_scale
        << ", cx_px: " << 0.5 * (d.width - 1) + k.dcx << ", cy_px: " << 0.5 * (height - 1) + k.dcy
        << "}\n";
    } else {
      y << "    fovy_deg: " << k.fovy_deg << "\n";
    }
    y << "    distortion: {k1: " << k.k1 << ", k2: " << k.k2 << ", p1: " << k.p1 << ", p2: " << k.p2
      << "}\n";
    if (k.bump_step >= 0) {
      const double zero[3] = {0, 0, 0};
      y << "    bump: {at_step: " << k.bump_step << ", translate_mm: " << vec(k.bump_t, zero)
        << ", rotate_deg: " << vec(k.bump_r, zero) << "}\n";
    }
    if (k.jitter_t > 0)
      y << "    jitter: {translate_mm: " << k.jitter_t << ", rotate_deg: " << k.jitter_r << "}\n";
  }
  const double target[3] = {512.949, -243.686, 132.3};
  y << "target:\n  position_mm: " << vec(target, d.target_d)
    << "\n  pixels: " << (d.projection ? "projection" : "observed") << "\n";
  const double approach[3] = {0, 0, d.approach_dz};
  y << "trajectory:\n  steps: " << d.steps
    << "\n  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}\n"
    << "  approach_mm: " << vec(target, approach) << "\n";
  if (d.obstacles == 1) y << "obstacles:\n  - {region: B, type: 1}\n";
  if (d.obstacles == 2) y << "obstacles:\n  - {steps: [1, 2], cameras: [cam1]}\n";
  y << "sensor: {read_noise_dn: " << d.read_noise << ", shot_noise_gain_dn: " << d.shot_gain
    << ", blur_sigma_px: " << d.blur << "}\n";
  y << "method: " << kMethods[d.method] << "\n";
  return y.str();
}

// Changes a random set of the keys (at least one); each key's new value is drawn in a range the
// scenario loader accepts.
void vary(SceneDraw& d, CounterRng& rng) {
  const auto in = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform(); };
  const auto below = [&](int n) { return std::min(n - 1, static_cast<int>(n * rng.uniform())); };
  bool changed = false;
  while (!changed) {
    for (int key = 0; key < 14; ++key) {
      if (rng.uniform() >= 0.25) continue;
      changed = true;
      CameraDraw& c = d.camera[below(d.cameras)];
      switch (key) {
        case 0:
          d.cameras = 2 + below(2);
          break;
        case 1:
          d.width = d.width == 160 ? 192 : 160;
          break;
        case 2:
          for (int i = 0; i < 3; ++i) c.dp[i] = in(-40, 40), c.dl[i] = in(-20, 20);
          break;
        case 3:
          c.fovy_deg = in(15.0, 21.0);
          break;
        case 4:
          c.intrinsics = !c.intrinsics;
          c.fx_scale = in(0.97, 1.03),
          c.fy_scale = rng.uniform() < 0.5 ? c.fx_scale : in(0.97, 1.03);
          c.dcx = in(-6, 6), c.dcy = in(-4, 4);
          break;
        case 5:
          c.k1 = rng.uniform() < 0.3 ? 0.0 : in(-0.15, 0.1);
          c.k2 = in(-0.03, 0.03), c.p1 = in(-1e-3, 1e-3), c.p2 = in(-1e-3, 1e-3);
          break;
        case 6:
          c.bump_step = rng.uniform() < 0.3 ? -1 : 1 + below(d.steps - 1);
          for (int i = 0; i < 3; ++i) c.bump_t[i] = in(-4, 4), c.bump_r[i] = in(-0.4, 0.4);
          break;
        case 7:
          c.jitter_t = rng.uniform() < 0.4 ? 0.0 : in(0.05, 0.3), c.jitter_r = in(0.0, 0.02);
          break;
        case 8:
          d.obstacles = below(3);
          break;
        case 9:
          for (int i = 0; i < 3; ++i) d.target_d[i] = in(-8, 8);
          d.projection = rng.uniform() < 0.3;
          break;
        case 10:
          d.steps = 4 + below(3);
          d.approach_dz = in(6, 20);
          break;
        case 11:
          d.read_noise = in(0.2, 2.0), d.shot_gain = in(0.0, 0.02);
          d.blur = rng.uniform() < 0.5 ? 0.0 : in(0.2, 0.8);
          break;
        case 12:
          d.method = below(4);
          break;
        case 13:
          d.full_frames = !d.full_frames;
          break;
      }
    }
  }
  // A bump after the last step is refused: keep it inside the trajectory.
  for (CameraDraw& c : d.camera)
    if (c.bump_step >= d.steps) c.bump_step = d.steps - 1;
}

// Trial 0 with its frames, and trial 1; results as wire lines without the method's wall time.
struct Outcome {
  std::string frames, results;
  int frame_count = 0, placed = 0;
};
Outcome run(Cell& cell) {
  Outcome r;
  FrameBytes sink;
  for (int k = 0; k < 2; ++k) {
    TrialResult t = run_trial(cell, k, nullptr, k == 0 ? &sink : nullptr);
    t.method_wall_s = 0.0;
    r.results += to_wire(t) + "\n";
    r.placed += t.placement ? 1 : 0;
  }
  r.frames = std::move(sink.bytes);
  r.frame_count = sink.frames;
  return r;
}

TEST(ReuseDifferential, AReusedCellGivesWhatAFreshCellGives) {
  constexpr int kSequences = 10, kScenes = 6;
  const ScratchDir dir("reuse_differential");
  int tried = 0, taken = 0, placed = 0;
  for (int sequence = 0; sequence < kSequences; ++sequence) {
    CounterRng rng(derive_seed(20261221, {static_cast<std::uint64_t>(sequence)}));
    SceneDraw draw;
    std::unique_ptr<Cell> slot;
    // The scenarios must outlive the cell that runs them (Cell keeps a reference).
    std::vector<std::unique_ptr<Scenario>> scenarios;
    for (int scene = 0; scene < kScenes; ++scene) {
      if (scene > 0) vary(draw, rng);
      const std::string text = scenario_yaml(draw);
      const std::string name = "s" + std::to_string(sequence) + "_" + std::to_string(scene);
      scenarios.push_back(
          std::make_unique<Scenario>(load_scenario(dir.write(name + ".yaml", text).string())));
      const Scenario& s = *scenarios.back();
      const RunOptions options{draw.full_frames};
      // Whether cell_for takes the cell over (counted only: a cell at the same address may be new).
      const bool takes = slot && slot->options() == options &&
                         sim::same_structure(slot->world().spec(), scene_spec_for(s));
      taken += takes ? 1 : 0;
      Cell& reused = cell_for(slot, s, options);
      const Outcome a = run(reused);
      Cell fresh(s, options);
      const Outcome b = run(fresh);
      ++tried;
      SCOPED_TRACE("sequence " + std::to_string(sequence) + " scene " + std::to_string(scene) +
                   ":\n" + text);
      ASSERT_GT(a.frame_count, 0);
      EXPECT_EQ(a.frame_count, b.frame_count);
      EXPECT_TRUE(a.frames == b.frames) << "the frames differ";
      EXPECT_EQ(a.results, b.results);
      placed += a.placed;
    }
  }
  std::cout << "reuse differential: " << tried << " scene variations, " << taken
            << " of them on a taken cell; " << placed << " of " << 2 * tried << " trials placed\n";
  // The test means something only if cells were taken over, and trials got as far as placing.
  EXPECT_GE(taken, tried / 3);
  EXPECT_GT(placed, 0);
}

}  // namespace
}  // namespace sm7::app
