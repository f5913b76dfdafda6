#pragma once
// `run --frames`: what the method saw, drawn. Every camera's image of every trajectory step of trial
// 0 with its overlays, DIR/frames/<camera>/step_KK.png, the target look DIR/frames/<camera>/target.png,
// and one video per camera of the steps, DIR/frames/<camera>.avi (Motion JPEG in AVI, encoded by the
// FFmpeg library OpenCV's videoio links: no codec for a user to install). Overlays (colours BGR, kFrame* below): the detection's quad and its
// centre, the final model's pixel (3) for the step's F where the camera's fit converged, the pixel
// where the camera saw the target, and a "hidden" label at the steps the scenario's obstacles hide
// (or "no detection" where the detector found nothing at a step that is not hidden).
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "app/infra/staged_output.hpp"
#include "app/rig/frame_sink.hpp"
#include "app/rig/trial_result.hpp"
#include "app/scenario/scenario.hpp"

namespace sm7::app {

// The overlays' colours (B, G, R). The detected centre is a filled dot of kFrameCentreRadiusPx
// drawn last, so the pixel at the detected centre is kFrameDetectionColour.
inline const cv::Scalar kFrameDetectionColour(0, 255, 0);
inline const cv::Scalar kFrameModelColour(255, 0, 255);
inline const cv::Scalar kFrameTargetColour(255, 255, 0);
inline const cv::Scalar kFrameHiddenColour(0, 0, 255);
inline constexpr int kFrameCentreRadiusPx = 2;
inline constexpr double kFrameVideoFps = 2.0;

// Keeps every image of the trajectory's steps and of the target look (a method's calibration and
// refinement looks are not kept).
class FrameRecorder : public FrameSink {
 public:
  void frame(const controller::Look& look, int camera, const GrayImage& image,
             const std::optional<vision::Detection>& found) override;

  struct Frame {
    GrayImage image;
    std::optional<vision::Detection> found;
  };
  // (look, camera) -> frame
  const std::map<std::pair<controller::Look, int>, Frame>& frames() const { return frames_; }

 private:
  std::map<std::pair<controller::Look, int>, Frame> frames_;
};

// The file names of camera `camera`'s frame of step `step` ("frames/cam_left/step_07.png": as many
// digits as the last step needs, at least two) and of its video.
std::string frame_file(const std::string& camera, int step, int steps);
std::string frame_video_file(const std::string& camera);

// The frame of one look with its overlays (8-bit BGR).
cv::Mat draw_frame(const FrameRecorder::Frame& frame, const Scenario& s, const TrialResult& trial,
                   const controller::Look& look, int camera);

// Writes every frame and video of `trial` (the trial the recorder watched) into `out`, and returns
// the files written.
std::vector<std::string> write_run_frames(StagedOutput& out, const Scenario& s,
                                          const TrialResult& trial, const FrameRecorder& frames);

// Trial 0 of `scenario` once more in this process with a FrameRecorder (the trial pool's workers do
// not send images back), checked against `trial0` (a trial depends only on its seed: the same
// detections), and its frames and videos written into `out` (write_run_frames). `run --frames` and
// `sweep --frames` write their frames through it. Nothing when trial0's method failed
// (method_failed: nothing of it was kept, and running it again could end this process).
std::vector<std::string> write_trial0_frames(StagedOutput& out, const Scenario& scenario,
                                             const TrialResult& trial0);

// Everything of `sm7sim run -o DIR` after the trials (one function for the command and the module
// sm7): write_run_outputs, with `frames` trial 0's frames, provenance.json, committed, then the
// figures drawn.
void write_run_folder(const std::string& out_dir, const Scenario& scenario,
                      const std::vector<TrialResult>& trials, bool frames,
                      const std::vector<std::string>& figure_formats);

}  // namespace sm7::app
