#pragma once
// Where a trial's images may go besides the detector: `run --frames` keeps them to draw what the
// method saw (app/report/run_frames.hpp). The rig hands every frame it makes, after the sensor
// model, with the tag it found in it; a trial without a sink keeps nothing.
#include <optional>

#include "app/rig/camera_poses.hpp"
#include "core/gray_image.hpp"
#include "vision/tag_detector.hpp"

namespace sm7::app {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // One camera's image of a look (Look::kTool at trajectory step `step`, or a method's look past
  // the trajectory; Look::kTarget with step 0) and the detection of the tag it looked for.
  virtual void frame(Look look, int step, int camera, const GrayImage& image,
                     const std::optional<vision::Detection>& found) = 0;
};

}  // namespace sm7::app
