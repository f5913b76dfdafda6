#pragma once
// A dataset spec: how many labelled samples to make and how every sample is drawn (robot pose,
// obstacles, camera jitter, lighting, sensor noise, sensor timing and the arm's motion), loaded strictly from YAML (schema:
// docs/datasets.md). A sample is a pure function of (spec, index): every draw
// comes from derive_seed(spec seed, index, stream).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/scenario/scenario.hpp"
#include "sim/procedural_texture.hpp"
#include "sim/scene_spec.hpp"

namespace sm7::app {

// A closed interval [lo, hi]; a single number in the file is lo == hi.
struct Range {
  double lo = 0.0, hi = 0.0;
};

inline constexpr int kMaxDatasetSamples = 1000000;  // sample folders are named with six digits

// Bounds of the motion keys beyond their physical ones: values past them are configuration errors,
// not an SM7 (whose drives ramp at 3 rad/s, 172°/s, and 800 mm/s: sim/robot.hpp). The timing keys
// have the scenario's camera timing bounds (app/scenario/sensor_timing_keys.hpp); the frame period
// bounds exposure and readout further.
inline constexpr double kMaxDatasetJointSpeedDegPerS = 1000.0;
inline constexpr double kMaxDatasetD3SpeedMmPerS = 5000.0;

enum class PoseMode { kJointLimits, kTrajectory };

// Domain randomization for marker-detector datasets (the spec's `appearance` map). Without the map
// nothing is drawn and the samples are those of a spec without it, byte for byte.
struct AppearanceSpec {
  bool enabled = false;                               // the spec has an `appearance` map
  std::vector<sim::TextureKind> floor_textures;       // empty: the model's plain floor
  std::vector<sim::TextureKind> background_textures;  // empty: the black background
  Range texture_period_px{8, 64};
  bool tag_size = false;  // draw the tool tag's side
  Range tag_side_mm{75, 75};
  bool key_light = false;  // draw the key light (models/sm7.xml's "key"; the headlight stays)
  Range key_light_azimuth_deg{-180, 180}, key_light_elevation_deg{20, 80},
      key_light_diffuse{0.1, 0.6};
  bool rgb = false;  // `color: rgb`: colour images (3 channels), else 8-bit grey
};

// The sensor's timing (the spec's `sensor` timing keys; sim/sensor_timing.hpp's model), drawn per
// sample and shared by its cameras (triggered together). A key absent: each camera's own value from
// the scene. Without any key, and with the scene's cameras instantaneous, the samples are those of a
// spec without timing, byte for byte.
struct TimingSpec {
  std::optional<Range> exposure_ms, line_time_us, latency_ms;
  std::optional<double> frame_rate_hz;
  std::optional<int> subframes, band_rows;
  bool any() const {
    return exposure_ms || line_time_us || latency_ms || frame_rate_hz || subframes || band_rows;
  }
};

// The arm's motion during its frames (the spec's `motion`): joint velocities drawn per sample, the
// arm at the drawn pose at the frames' middle (app/dataset/draws.hpp).
struct ArmVelocitySpec {
  bool enabled = false;  // the spec has a `motion` map
  Range theta1_deg_per_s{0, 0}, theta2_deg_per_s{0, 0}, d3_mm_per_s{0, 0}, theta4_deg_per_s{0, 0};
};

struct DatasetSpec {
  std::string file;
  std::string name;
  std::uint64_t seed = 1;
  int samples = 0;

  // The cell: cameras and sensor defaults from a scenario file (`scene`), optionally resized.
  std::string scene_file;
  Scenario scene;

  // Robot poses.
  PoseMode pose_mode = PoseMode::kJointLimits;
  Range theta1_deg{-110, 110}, theta2_deg{-145, 145}, d3_mm{0, 200};
  Range tool_yaw_deg{-20, 20};                // θ1 + θ2 + θ4: the tag's facing
  std::vector<std::string> trajectory_files;  // kTrajectory: scenarios whose steps are drawn from
  std::vector<Scenario> trajectories;

  // Camera variation (every camera independently).
  double position_jitter_mm = 0.0;  // uniform in ±this per axis
  double look_at_jitter_mm = 0.0;   // uniform in ±this per axis
  Range fovy_scale{1.0, 1.0};       // multiplies each camera's fovy_deg
  Range headlight_scale{1.0, 1.0};  // lighting (sim::SceneSpec::headlight_scale), per sample

  // Sensor noise levels, drawn per sample (vision::SensorModelParams).
  Range read_noise_dn{1.0, 1.0}, shot_noise_gain_dn{0.0125, 0.0125}, blur_sigma_px{0.0, 0.0};

  // Obstacles, drawn per sample.
  int count_min = 0, count_max = 0;
  std::vector<sim::ObstacleShape> shapes{sim::ObstacleShape::kBox};
  Range size_mm{60, 140};       // box edges, sphere diameter, cylinder diameter and length
  Range distance_mm{200, 500};  // from the tag towards the camera it is put in front of
  Range lateral_offset{0.0,
                       1.0};  // 0: on the line of sight; 1: its silhouette just touches the tag's
  Range grey{0.15, 0.6};
  double occluded_share =
      0.0;  // share of samples with an obstacle across some camera's line of sight

  AppearanceSpec appearance;
  TimingSpec timing;
  ArmVelocitySpec motion;
  // Whether samples are drawn over time (timed labels, sim/timed_render.hpp): a timing key, a
  // `motion` map, or a scene camera that is not an instantaneous global shutter without latency.
  bool timed() const;
  // The largest tool tag a sample may draw, times the model's (1 without tag_side_mm).
  double max_tag_scale() const;
};

// Loads and validates; any problem (including an impossible draw that can be seen from the spec
// alone) is a UserError naming the file, the key and what was expected.
DatasetSpec load_dataset_spec(const std::string& path);

// What identifies a spec: its YAML tree without `samples`, and the text of every file it refers to
// (scene, trajectories). A sample depends on the spec and its index alone, never on the count, so
// specs that differ only in `samples` make the same samples; the dataset hashes this text
// (app/dataset) and resumes or grows a folder only under the same identity.
std::string dataset_spec_identity_text(const DatasetSpec& spec);

std::string shape_name(sim::ObstacleShape shape);

}  // namespace sm7::app
