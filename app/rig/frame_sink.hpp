#pragma once
// Where a trial's images may go besides the detector: `run --frames` keeps them to draw what the
// method saw (app/report/run_frames.hpp). The rig hands every frame it makes, after the sensor
// model, with the tag it found in it; a trial without a sink keeps nothing.
#include <optional>

#include "controller/look.hpp"
#include "core/gray_image.hpp"
#include "vision/tag_detector.hpp"

namespace sm7::app {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // One camera's image of a look (controller/look.hpp: the target's, a trajectory step's, a
  // method's calibration or refinement look) and the detection of the tag it looked for.
  virtual void frame(const controller::Look& look, int camera, const GrayImage& image,
                     const std::optional<vision::Detection>& found) = 0;
};

}  // namespace sm7::app
