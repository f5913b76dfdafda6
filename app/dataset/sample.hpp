#pragma once
// One dataset sample, a pure function of (spec, index): the draws (cameras, lighting, sensor,
// obstacles, robot pose), the robot driven to the pose through physics, every camera rendered with
// the sensor model applied (over its exposure, the arm moving, when the spec is timed), and the
// labels (ground truth from the simulator, segmentation-based visible fraction, ray-cast keypoint
// visibility, the detector's output and its error).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/dataset/scene_cache.hpp"
#include "app/scenario/dataset_spec.hpp"
#include "vision/tag_detector.hpp"

namespace sm7::app {

struct SampleFiles {
  nlohmann::ordered_json labels;  // written as labels.json
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>>
      images;  // "<camera>.png", PNG bytes
};

// A detector configured for the dataset (tool tag id 0); one per worker.
vision::TagDetector make_dataset_detector();

// Throws UserError for an impossible draw (naming the spec key), other exceptions for failures.
// The scene is built for this sample alone, or (a worker's many samples) taken from `scenes`.
SampleFiles make_sample(const DatasetSpec& spec, int index, vision::TagDetector& detector);
SampleFiles make_sample(const DatasetSpec& spec, int index, vision::TagDetector& detector,
                        SceneCache& scenes);

}  // namespace sm7::app
