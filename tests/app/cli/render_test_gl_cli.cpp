// The GL back end through the real CLI (sim/gl_backend.hpp): `--gl` and MUJOCO_GL choose it, an
// unknown name or an EGL that cannot start is bad input (exit 2, the message names MUJOCO_GL or
// --gl, nothing written), and `render` and `run` give the same files with EGL as with OSMesa (both
// Mesa's llvmpipe here: the same pixels, hence the same detections and the same numbers).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text, kPaperScene
namespace fs = std::filesystem;

const std::string kMinimal = std::string(SM7_SOURCE_DIR) + "/scenes/examples/minimal.yaml";

TEST(GlCli, AnUnknownBackEndIsRefusedByNameAndNothingIsWritten) {
  const ScratchDir dir("gl-unknown");
  const std::string out = (dir / "out").string();
  const auto by_option = run_cli("--gl vulkan render '" + kPaperScene + "' -o '" + out + "'");
  EXPECT_EQ(by_option.exit_code, 2) << by_option.err;
  EXPECT_NE(by_option.err.find("--gl 'vulkan'"), std::string::npos) << by_option.err;
  EXPECT_NE(by_option.err.find("'egl'"), std::string::npos) << by_option.err;
  const auto by_variable =
      run_cli("render '" + kPaperScene + "' -o '" + out + "'", "MUJOCO_GL=glfw");
  EXPECT_EQ(by_variable.exit_code, 2) << by_variable.err;
  EXPECT_NE(by_variable.err.find("MUJOCO_GL='glfw'"), std::string::npos) << by_variable.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(GlCli, AnEglThatCannotStartIsBadInputNamingMujocoGl) {
  // libglvnd's EGL with no vendor library: no display can be initialized.
  const ScratchDir dir("gl-noegl");
  const std::string out = (dir / "out").string();
  for (const std::string& how : {std::string("MUJOCO_GL=egl"), std::string("")}) {
    const auto r = run_cli((how.empty() ? "--gl egl " : "") + std::string("render '") +
                               kPaperScene + "' -o '" + out + "'",
                           how + " __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/vendor.json");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("MUJOCO_GL=egl"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(GlCli, RenderWritesTheSameImagesWithEglAsWithOsmesa) {
  const ScratchDir dir("gl-render");
  for (const char* backend : {"osmesa", "egl"}) {
    const auto r = run_cli(std::string("--gl ") + backend + " render '" + kPaperScene +
                           "' --step 20 -o '" + (dir / backend).string() + "'");
    ASSERT_EQ(r.exit_code, 0) << backend << ": " << r.err;
  }
  int images = 0;
  for (const auto& e : fs::directory_iterator(dir / "osmesa")) {
    if (e.path().extension() != ".png") continue;
    ++images;
    EXPECT_EQ(read_text(e.path()), read_text(dir / "egl" / e.path().filename()))
        << e.path().filename();
  }
  EXPECT_EQ(images, 3);
  EXPECT_EQ(read_text(dir / "osmesa/frame.json"), read_text(dir / "egl/frame.json"));
}

// With one process and with worker processes: the parent checks EGL in a child of its own and
// loads no GL library, so the workers it forks start EGL themselves (an EGL loaded in the parent
// before the fork hung every worker at 0 % CPU). `timeout` turns a hang into exit 124.
TEST(GlCli, RunGivesTheSameResultsWithEglAsWithOsmesaWithAndWithoutWorkers) {
  const ScratchDir dir("gl-run");
  for (const char* jobs : {"1", "2"}) {
    SCOPED_TRACE(std::string("--jobs ") + jobs);
    const std::string osmesa_dir = (dir / (std::string("osmesa") + jobs)).string();
    const std::string egl_dir = (dir / (std::string("egl") + jobs)).string();
    for (const auto& [backend, out] : {std::pair{"osmesa", osmesa_dir}, std::pair{"egl", egl_dir}}) {
      const auto r = run_cli("run '" + kMinimal + "' --trials 2 --figures none --jobs " + jobs +
                                 " -o '" + out + "'",
                             std::string("MUJOCO_GL=") + backend + " timeout 300");
      ASSERT_EQ(r.exit_code, 0) << backend << " (124: it hung): " << r.err;
    }
    const auto osmesa = nlohmann::json::parse(read_text(osmesa_dir + "/result.json"));
    const auto egl = nlohmann::json::parse(read_text(egl_dir + "/result.json"));
    ASSERT_EQ(osmesa["trials"].size(), 2u);
    ASSERT_EQ(egl["trials"].size(), 2u);
    for (int t = 0; t < 2; ++t) {
      EXPECT_EQ(osmesa["trials"][t]["placement_error_rms_mm"].get<double>(),
                egl["trials"][t]["placement_error_rms_mm"].get<double>())
          << "trial " << t;
    }
    EXPECT_EQ(read_text(osmesa_dir + "/steps.csv"), read_text(egl_dir + "/steps.csv"));
  }
}

// A dataset made by two workers with EGL is the one OSMesa makes, file for file.
TEST(GlCli, ADatasetOfTwoWorkersIsTheSameWithEglAsWithOsmesa) {
  const ScratchDir dir("gl-dataset");
  const std::string spec = std::string(SM7_SOURCE_DIR) + "/scenes/datasets/occlusion.yaml";
  for (const char* backend : {"osmesa", "egl"}) {
    const auto r = run_cli("dataset '" + spec + "' --samples 2 --jobs 2 --figures none -o '" +
                               (dir / backend).string() + "'",
                           std::string("MUJOCO_GL=") + backend + " timeout 300");
    ASSERT_EQ(r.exit_code, 0) << backend << " (124: it hung): " << r.err;
  }
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "osmesa")) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), dir / "osmesa");
    if (rel == "provenance.json") continue;  // names the renderer and the times: differs
    ASSERT_TRUE(fs::exists(dir / "egl" / rel)) << rel;
    EXPECT_EQ(read_text(e.path()), read_text(dir / "egl" / rel)) << rel;
    ++files;
  }
  EXPECT_GT(files, 10);
}

}  // namespace
}  // namespace sm7::app
