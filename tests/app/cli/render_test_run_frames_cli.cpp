// `run --frames` through the CLI: every camera's image of every step of trial 0 and one video per
// camera (it opens with cv::VideoCapture, with a frame per step of the images' size); the drawn
// detection stands where steps.csv says; the hidden steps are labelled. And a camera that moves:
// jittered results are the seed's (--jobs 1 and 2 write the same files).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "support_cli.hpp"
#include "support_csv.hpp"

namespace sm7::app {
namespace {

using namespace testing;
namespace fs = std::filesystem;

const std::string kMinimal = std::string(SM7_SOURCE_DIR) + "/scenes/examples/minimal.yaml";

// Red in the label band (rows 24-44, the left 120 columns) where "hidden" is written: the label is
// drawn anti-aliased in (0, 0, 255) over a black outline, so some of its pixels are strongly red.
int red_label_pixels(const cv::Mat& image) {
  int n = 0;
  for (int y = 24; y <= 44; ++y) {
    for (int x = 0; x < 120; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      n += p[2] >= 200 && p[1] <= 60 && p[0] <= 60;
    }
  }
  return n;
}

TEST(RunFramesCli, ImagesVideosAndOverlays) {
  const ScratchDir dir("frames");
  const fs::path out = dir / "out";
  const auto r = run_cli("run '" + kMinimal + "' --trials 2 --frames --figures none -o '" +
                         out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<CsvRow> rows = read_csv(out / "steps.csv");
  const int steps = 21;  // minimal.yaml's trajectory
  // Its obstacles: region B type 2 (steps 19, 20) from every camera, steps 3 and 4 from `side`.
  auto hidden = [](const std::string& camera, int step) {
    return step >= 19 || (camera == "side" && (step == 3 || step == 4));
  };
  int centres = 0;
  for (const std::string camera : {"front", "side"}) {
    for (int k = 0; k < steps; ++k) {
      const fs::path png =
          out / "frames" / camera / ((k < 10 ? "step_0" : "step_") + std::to_string(k) + ".png");
      ASSERT_TRUE(fs::exists(png)) << png;
      const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
      ASSERT_EQ(image.cols, 640);
      ASSERT_EQ(image.rows, 480);
      // steps.csv's row of trial 0, this step and camera.
      const auto row = std::find_if(rows.begin(), rows.end(), [&](const CsvRow& candidate) {
        return candidate.at("trial") == "0" && candidate.at("step") == std::to_string(k) &&
               candidate.at("camera") == camera;
      });
      ASSERT_NE(row, rows.end());
      const double x = csv_number(row->at("detected_x_px")),
                   y = csv_number(row->at("detected_y_px"));
      if (!std::isnan(x)) {
        const cv::Vec3b p =
            image.at<cv::Vec3b>(static_cast<int>(std::lround(y)), static_cast<int>(std::lround(x)));
        EXPECT_EQ(p, cv::Vec3b(0, 255, 0)) << camera << " step " << k << " at " << x << ", " << y;
        ++centres;
      }
      if (hidden(camera, k)) {
        EXPECT_GE(red_label_pixels(image), 20) << camera << " step " << k << ": no 'hidden' label";
      } else if (!std::isnan(x)) {
        EXPECT_EQ(red_label_pixels(image), 0) << camera << " step " << k << ": a label";
      }
    }
    EXPECT_FALSE(fs::exists(out / "frames" / camera / "step_21.png"));
    EXPECT_TRUE(fs::exists(out / "frames" / camera / "target.png"));
    // The video: one frame per step, the images' size.
    cv::VideoCapture video((out / "frames" / (camera + ".avi")).string(), cv::CAP_OPENCV_MJPEG);
    ASSERT_TRUE(video.isOpened()) << camera;
    int frames = 0;
    cv::Mat frame;
    while (video.read(frame)) {
      EXPECT_EQ(frame.cols, 640);
      EXPECT_EQ(frame.rows, 480);
      ++frames;
    }
    EXPECT_EQ(frames, steps) << camera;
  }
  EXPECT_GE(centres, 2 * 17) << "most steps should have a detection to check";
  // No leftovers of the staging beside the output.
  for (const auto& e : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().filename(), "out") << e.path();
  }
}

// The results do not depend on --frames: result.json and steps.csv are the same without it.
TEST(RunFramesCli, FramesChangeNoResult) {
  const ScratchDir dir("frames");
  ASSERT_EQ(
      run_cli("run '" + kMinimal + "' --frames --figures none -o '" + (dir / "a").string() + "'")
          .exit_code,
      0);
  ASSERT_EQ(
      run_cli("run '" + kMinimal + "' --figures none -o '" + (dir / "b").string() + "'").exit_code,
      0);
  EXPECT_EQ(read_text(dir / "a/result.json"), read_text(dir / "b/result.json"));
  EXPECT_EQ(read_text(dir / "a/steps.csv"), read_text(dir / "b/steps.csv"));
  EXPECT_FALSE(fs::exists(dir / "b/frames"));
}

// A jittered and bumped camera: the same files for --jobs 1 and --jobs 2, and other truth pixels
// than the still cameras'.
TEST(RunFramesCli, MovingCamerasAreTheSeeds) {
  const ScratchDir dir("jitter");
  std::string yaml = read_text(kMinimal);
  const std::string side = "resolution_px: [640, 480],";  // the last camera's, the side camera
  const auto at = yaml.rfind(side);
  ASSERT_NE(at, std::string::npos);
  // The flow-style camera map gets the keys after its resolution.
  yaml.replace(at, side.size(),
               "resolution_px: [640, 480], jitter: {translate_mm: 0.3, rotate_deg: 0.03}, bump: "
               "{at_step: 10, translate_mm: [10, 0, 0], rotate_deg: [0, 1, 0]},");
  const fs::path file = dir.write("moving.yaml", yaml);
  for (const char* jobs : {"1", "2"}) {
    const auto r = run_cli("run '" + file.string() + "' --trials 2 --figures none --jobs " + jobs +
                           " -o '" + (dir / jobs).string() + "'");
    ASSERT_LE(r.exit_code, 1) << r.err;
  }
  EXPECT_EQ(read_text(dir / "1/result.json"), read_text(dir / "2/result.json"));
  EXPECT_EQ(read_text(dir / "1/steps.csv"), read_text(dir / "2/steps.csv"));
  ASSERT_EQ(run_cli("run '" + kMinimal + "' --trials 2 --figures none -o '" +
                    (dir / "still").string() + "'")
                .exit_code,
            0);
  EXPECT_NE(read_text(dir / "1/steps.csv"), read_text(dir / "still/steps.csv"));
}

}  // namespace
}  // namespace sm7::app
