#pragma once
// What sim/ needs to know to build a scene: plain data in the project's units (mm, degrees).
// app/ fills it from a scenario file; sim/ validates nothing a user wrote (app/ did) but checks
// its own invariants.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/lens_spec.hpp"

namespace sm7::sim {

struct CameraSpec {
  std::string name;
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d look_at_mm = Eigen::Vector3d::Zero();
  double fovy_deg = 18.0;  // vertical field of view; square pixels (with intrinsics: fy's)
  int width_px = 640;
  int height_px = 480;
  std::optional<Intrinsics> intrinsics;  // calibrated K instead of fovy_deg (sim/render_plan.hpp)
  Distortion distortion;                 // none by default
};

// An opaque body moved in and out of lines of sight (a mocap body: no contact with the robot),
// parked below the floor until placed.
enum class ObstacleShape { kBox, kSphere, kCylinder };
struct ObstacleSpec {
  std::string name;
  ObstacleShape shape = ObstacleShape::kBox;
  // Box: half-lengths along the body's x, y, z. Sphere: x is the radius. Cylinder: x radius, z half
  // length (along the body's z).
  Eigen::Vector3d half_size_mm{60.0, 60.0, 60.0};
  double grey = 0.25;     // albedo, 0 black .. 1 white
  bool emissive = false;  // lit by itself: drawn in its own grey whatever the lighting (markers)
};

// The pixel budget of one camera's image. A render holds several buffers of the image's size (the
// off-screen framebuffer with depth, the RGB read-back, the grey image, segmentation ids, the
// detector's copy: about 20 bytes per pixel, ~340 MB at the limit), and libOSMesa crashes instead
// of failing when an allocation does not succeed, so the budget is enforced when a file is loaded.
inline constexpr int kMaxImageSidePx = 8192;
inline constexpr long kMaxImagePixels = 4096L * 4096L;

// The tag36h11 ids the scene puts on the tool and on the target marker, one home for both.
inline constexpr int kToolTagId = 0;
inline constexpr int kTargetTagId = 1;

// The scene's look, drawn per dataset sample (domain randomization). The defaults keep the model's
// own look and write the same scene.xml as before these options existed.
struct KeyLight {
  Eigen::Vector3d direction{-0.6, 0.0, -0.8};  // where the light travels, world frame
  double diffuse = 0.35;                       // grey level of its diffuse colour
};
struct Appearance {
  std::vector<std::uint8_t> floor_texture_png;       // empty: the model's plain floor
  std::vector<std::uint8_t> background_texture_png;  // empty: no skybox (a black background)
  std::optional<KeyLight> key_light;                 // nullopt: models/sm7.xml's key light
  double tag_scale = 1.0;  // the tool tag's side, times the model's (kTagFaceHalfMm)
};

struct SceneSpec {
  std::vector<CameraSpec> cameras;
  std::vector<ObstacleSpec> obstacles;
  int tool_tag_id = kToolTagId;      // tag36h11 id on the tool (the model's tool_tag geom)
  int target_tag_id = kTargetTagId;  // tag36h11 id of the visual-only target marker
  bool target_marker = true;
  // Lighting: scales the headlight's ambient and diffuse light (models/sm7.xml: 0.35 and 0.45); 1
  // keeps the model's own lighting and writes the same scene.xml as before the option existed.
  double headlight_scale = 1.0;
  Appearance appearance;
  std::string models_dir;  // folder holding sm7.xml; empty: core/data_dir.hpp's models_dir()
};

// The rotation R_CW (world into the OpenCV-style camera frame: x right, y down, z forward) of a
// camera at position_mm looking at look_at_mm with the world's +z up in its image (+y when it looks
// straight up or down). The scene's MuJoCo camera is built from it.
Eigen::Matrix3d camera_rotation_CW(const CameraSpec& camera);

// The folder holding sm7.xml: spec.models_dir, else models_dir() ($SM7_MODELS_DIR, else the data
// folder's models/: core/data_dir.hpp).
std::string resolve_models_dir(const std::string& models_dir);

}  // namespace sm7::sim
