// Dataset specs over a scene with lens cameras (scenes/examples/lens.yaml): the spec may not change
// such a camera's resolution or field of view. Nothing here renders: each case fails before the
// first sample is made. (Every format, bop too, is made for such cameras: BOP's files of a
// distorted camera are its rectified view, tests/app/dataset/render_test_dataset_bop_lens_cli.cpp.)
#include <gtest/gtest.h>

#include <filesystem>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::run_cli;
using testing::ScratchDir;
namespace fs = std::filesystem;

const std::string kScene = std::string(SM7_SOURCE_DIR) + "/scenes/examples/lens.yaml";

std::string spec(const std::string& extra = "") {
  return "name: t\nseed: 3\nsamples: 2\nscene: " + kScene +
         "\nposes: {mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, 0], d3_mm: [0, "
         "150]}\n" +
         extra;
}

TEST(DatasetLens, SpecKeepsACalibratedCameraAsGiven) {
  const ScratchDir dir("dataset-lens-keys");
  for (const auto& [extra, key] :
       {std::pair<std::string, std::string>{"cameras: {resolution_px: [320, 240]}\n",
                                            "cameras.resolution_px"},
        {"cameras: {fovy_scale: [0.9, 1.1]}\n", "cameras.fovy_scale"}}) {
    const fs::path file = dir.write("spec.yaml", spec(extra));
    const fs::path out = dir / "out";
    const auto r =
        run_cli("dataset '" + file.string() + "' --format native,coco -o '" + out.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(key), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("camera 'cam_left' has calibrated intrinsics or distortion"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace
}  // namespace sm7::app
