#pragma once
// Turns a SceneSpec into a complete MJCF scene: models/sm7.xml (the robot and its cell) included by
// a generated scene.xml that adds cameras, obstacle bodies, the target marker and the tag textures.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sim/scene_spec.hpp"

namespace sm7::sim {

// Every file of a scene by name: "scene.xml" (the one to load), "sm7.xml", and the PNG textures.
using SceneFiles = std::map<std::string, std::vector<std::uint8_t>>;

inline constexpr const char* kSceneFile = "scene.xml";
inline constexpr int kTagPixelsPerCell = 24;  // texture resolution: 240 x 240 px for 10 x 10 cells

// Half the side of the tag's texture (the whole 10-cell face) and of its black square, in mm, as the
// model defines them (models/sm7.xml, tool_tag geom). The target marker uses the same size.
inline constexpr double kTagFaceHalfMm = 37.5;
inline constexpr double kTagBlackHalfMm = kTagFaceHalfMm * 8.0 / 10.0;

// Where a parked (out of the way) mocap body sits: below the floor, where no camera sees it.
inline constexpr double kParkedZMm = -5000.0;

// The names (texture, material, file stem) of the domain randomization's textures.
inline constexpr const char* kFloorTexture = "dr_floor";
inline constexpr const char* kBackgroundTexture = "dr_background";

// models/sm7.xml's headlight, which SceneSpec::headlight_scale scales.
inline constexpr double kModelHeadlightAmbient = 0.35;
inline constexpr double kModelHeadlightDiffuse = 0.45;

SceneFiles build_scene_files(const SceneSpec& spec);

// Only what a dataset sample changes in place (World::update): the cameras, the obstacles with their
// materials, the headlight and the floor and background textures, as a scene of its own ("scene.xml"
// and the textures) whose compiled numbers are those of the whole scene's same elements.
SceneFiles build_scene_parts_files(const SceneSpec& spec);

}  // namespace sm7::sim
