#include "app/report/run_frames.hpp"

#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

#include "app/infra/png.hpp"
#include "app/infra/provenance.hpp"
#include "app/report/figures.hpp"
#include "app/report/report.hpp"
#include "app/rig/trial.hpp"

namespace sm7::app {
namespace {

// OpenCV draws at integer pixels (the centre of pixel (0, 0) is (0, 0), as core/gray_image.hpp);
// sub-pixel positions are rounded with cv::Point's own rounding.
cv::Point at(const Eigen::Vector2d& px) {
  return cv::Point(static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y())));
}

void label(cv::Mat& image, const std::string& text, cv::Point where, const cv::Scalar& colour) {
  cv::putText(image, text, where, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3,
              cv::LINE_AA);
  cv::putText(image, text, where, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv::LINE_AA);
}

int digits(int steps) {
  int d = 1;
  for (int last = std::max(steps - 1, 0); last >= 10; last /= 10) ++d;
  return std::max(d, 2);
}

}  // namespace

void FrameRecorder::frame(const controller::Look& look, int camera, const GrayImage& image,
                          const std::optional<vision::Detection>& found) {
  using controller::LookKind;
  // Not a method's calibration or refinement looks.
  if (look.kind != LookKind::kTarget && look.kind != LookKind::kTrajectory) return;
  frames_[{look, camera}] = Frame{image, found};
}

std::string frame_file(const std::string& camera, int step, int steps) {
  std::string k = std::to_string(step);
  k.insert(0, std::max(0, digits(steps) - static_cast<int>(k.size())), '0');
  return "frames/" + camera + "/step_" + k + ".png";
}

std::string frame_video_file(const std::string& camera) {
  return "frames/" + camera + ".avi";
}

cv::Mat draw_frame(const FrameRecorder::Frame& frame, const Scenario& s, const TrialResult& trial,
                   const controller::Look& look, int camera) {
  const GrayImage& g = frame.image;
  const cv::Mat grey(g.height, g.width, CV_8UC1, const_cast<std::uint8_t*>(g.pixels.data()));
  cv::Mat image;
  cv::cvtColor(grey, image, cv::COLOR_GRAY2BGR);
  const TrialCamera& cam = trial.cameras.at(camera);
  const int n = static_cast<int>(s.trajectory.size());

  // Where the camera saw the target: a ring.
  if (cam.target_px) cv::circle(image, at(*cam.target_px), 8, kFrameTargetColour, 1, cv::LINE_AA);
  const bool target = look.kind == controller::LookKind::kTarget;
  const int step = look.index;
  std::string title =
      cam.name +
      (target ? "  target look" : "  step " + std::to_string(step) + "/" + std::to_string(n - 1));
  label(image, title, {8, 18}, cv::Scalar(255, 255, 255));

  if (!target) {
    const StepCamera& sc = trial.steps.at(step).cameras.at(camera);
    // The final model's pixel (3) for this step's F: a ring with a gap at its centre.
    if (sc.model_px) cv::circle(image, at(*sc.model_px), 5, kFrameModelColour, 1, cv::LINE_AA);
    const std::vector<int> hidden = hidden_steps(s, cam.name);
    if (std::binary_search(hidden.begin(), hidden.end(), step)) {
      label(image, "hidden", {8, 38}, kFrameHiddenColour);
    } else if (!frame.found) {
      label(image, "no detection", {8, 38}, kFrameHiddenColour);
    }
  }
  if (frame.found) {
    std::vector<cv::Point> quad;
    for (const auto& c : frame.found->corners) quad.push_back(at(c));
    cv::polylines(image, quad, true, kFrameDetectionColour, 1, cv::LINE_AA);
    cv::circle(image, at(frame.found->centre), kFrameCentreRadiusPx, kFrameDetectionColour,
               cv::FILLED, cv::LINE_8);
  }
  label(image, "green: detection  magenta: model (3)  cyan: target", {8, g.height - 10},
        cv::Scalar(200, 200, 200));
  return image;
}

std::vector<std::string> write_run_frames(StagedOutput& out, const Scenario& s,
                                          const TrialResult& trial, const FrameRecorder& frames) {
  std::vector<std::string> written;
  const int n = static_cast<int>(s.trajectory.size());
  for (int c = 0; c < static_cast<int>(s.cameras.size()); ++c) {
    const std::string& name = s.cameras[c].name;
    const auto target = frames.frames().find({controller::Look::target(), c});
    if (target != frames.frames().end()) {
      const std::string file = "frames/" + name + "/target.png";
      out.write_bytes(
          file, encode_png(draw_frame(target->second, s, trial, controller::Look::target(), c)));
      written.push_back(file);
    }
    const std::string video = frame_video_file(name);
    const std::filesystem::path video_path = out.stage(video);
    std::filesystem::create_directories(video_path.parent_path());
    // FFmpeg's Motion JPEG encoder (libavcodec, which libopencv-videoio406 depends on): OpenCV
    // 4.6's own MJPEG writer (CAP_OPENCV_MJPEG) leaves some frames libjpeg reads as corrupt.
    cv::VideoWriter writer(video_path.string(), cv::CAP_FFMPEG,
                           cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), kFrameVideoFps,
                           cv::Size(s.cameras[c].width_px, s.cameras[c].height_px), true);
    if (!writer.isOpened()) throw std::runtime_error("cannot write the video " + video);
    // The steps trial 0 made (all n unless its loop stopped early).
    for (int k = 0; k < static_cast<int>(trial.steps.size()); ++k) {
      const auto f = frames.frames().find({controller::Look::trajectory(k), c});
      if (f == frames.frames().end()) {
        throw std::logic_error("no image of camera " + name + " at step " + std::to_string(k));
      }
      const cv::Mat image = draw_frame(f->second, s, trial, controller::Look::trajectory(k), c);
      const std::string file = frame_file(name, k, n);
      out.write_bytes(file, encode_png(image));
      written.push_back(file);
      writer.write(image);
    }
    writer.release();
    written.push_back(video);
  }
  return written;
}

std::vector<std::string> write_trial0_frames(StagedOutput& out, const Scenario& scenario,
                                             const TrialResult& trial0) {
  if (trial0.status == controller::LoopStatus::kMethodFailed) return {};
  FrameRecorder recorder;
  Cell cell(scenario);
  const TrialResult again = run_trial(cell, 0, nullptr, &recorder);
  for (std::size_t k = 0; k < trial0.steps.size(); ++k) {
    for (std::size_t c = 0; c < trial0.steps[k].cameras.size(); ++c) {
      if (again.steps.at(k).cameras.at(c).detected_px != trial0.steps[k].cameras[c].detected_px) {
        throw std::logic_error("trial 0 run again for --frames did not see what it saw");
      }
    }
  }
  return write_run_frames(out, scenario, trial0, recorder);
}

void write_run_folder(const std::string& out_dir, const Scenario& scenario,
                      const std::vector<TrialResult>& trials, bool frames,
                      const std::vector<std::string>& figure_formats) {
  StagedOutput out(out_dir, "run");
  const std::vector<std::string> figure_data = write_run_outputs(out, "", scenario, trials);
  if (frames) write_trial0_frames(out, scenario, trials.at(0));
  stage_provenance(out);
  out.commit();
  std::vector<std::filesystem::path> data;
  for (const auto& f : figure_data) data.push_back(std::filesystem::path(out_dir) / f);
  draw_figures(data, figure_formats, out_dir);
}

}  // namespace sm7::app
