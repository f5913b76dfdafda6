// `sm7sim fit-camera`: the JSON it prints is the library's fit, and its exit status says what
// happened (0 converged, 1 not converged, 2 bad input with the line named on stderr).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "app/cli/cmd_fit_camera.hpp"
#include "app/infra/errors.hpp"
#include "app/scenario/samples_csv.hpp"
#include "core/random.hpp"
#include "support_cli.hpp"
#include "vision/parameter_estimator.hpp"

namespace sm7::app {
namespace {

namespace fs = std::filesystem;

// A scratch folder per test, and `sm7sim fit-camera --samples csv` run through the shared helper.
class FitCameraCli : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    return dir_.write(name, text).string();
  }
  static testing::CliResult run_cli(const std::string& csv) {
    return testing::run_cli("fit-camera --samples '" + csv + "'");
  }

  testing::ScratchDir dir_{"fit_camera_cli"};
};

// Noisy samples of a plausible camera, as CSV text (17 significant digits: exact round trip).
std::string noisy_samples_csv(std::uint64_t seed, int n) {
  CounterRng rng(seed);
  vision::CameraParams C;
  C << 0.62, 0.31, -0.45, 0.28, 210.0, 160.0;
  std::ostringstream csv;
  csv.precision(17);
  csv << "detected_x_px,detected_y_px,Fx_mm,Fy_mm,Fz_mm\n";
  for (int i = 0; i < n; ++i) {
    // F uniform in ±150 mm about (450, 0, 200), then noise of 0.4 px per axis, drawn in order.
    Eigen::Vector3d F(450.0, 0.0, 200.0);
    for (int k = 0; k < 3; ++k) F(k) += 150.0 * (2.0 * rng.uniform() - 1.0);
    Eigen::Vector2d p = vision::project(C, F);
    for (int k = 0; k < 2; ++k) p(k) += 0.4 * rng.normal();
    csv << p.x() << ',' << p.y() << ',' << F.x() << ',' << F.y() << ',' << F.z() << '\n';
  }
  return csv.str();
}

TEST_F(FitCameraCli, PrintsTheLibraryFit) {
  const std::string csv = write("good.csv", noisy_samples_csv(7, 21));
  const vision::FitResult fit = vision::fit_camera(read_samples_csv(csv));
  ASSERT_TRUE(fit.converged());

  const testing::CliResult run = run_cli(csv);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const nlohmann::json j = nlohmann::json::parse(run.out);
  // The same code on the same numbers, and JSON doubles that round-trip: equal to the last bit.
  ASSERT_TRUE(j["C"].is_array());
  ASSERT_EQ(j["C"].size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(j["C"][k].get<double>(), fit.C(k)) << "C" << k + 1;
  EXPECT_EQ(j["rms_px"].get<double>(), fit.rms_px);
  EXPECT_EQ(j["iterations"].get<int>(), fit.iterations);
  EXPECT_EQ(j["converged"].get<bool>(), true);
  EXPECT_EQ(j["status"].get<std::string>(), "converged");
  EXPECT_EQ(j["samples_used"].get<int>(), 21);

  // and the command body called in-process prints the very same text.
  std::ostringstream out;
  EXPECT_EQ(run_fit_camera(csv, out), 0);
  EXPECT_EQ(out.str(), run.out);
}

// A file written with the pixel's old names Xc_px, Yc_px prints the same fit, to the byte.
TEST_F(FitCameraCli, OldColumnNamesGiveTheSameFit) {
  std::string text = noisy_samples_csv(7, 21);
  const std::string new_csv = write("new.csv", text);
  const std::string header = "detected_x_px,detected_y_px,";
  ASSERT_EQ(text.rfind(header, 0), 0u);
  text.replace(0, header.size(), "Xc_px,Yc_px,");
  const std::string old_csv = write("old.csv", text);
  const testing::CliResult with_new = run_cli(new_csv), with_old = run_cli(old_csv);
  ASSERT_EQ(with_new.exit_code, 0) << with_new.err;
  ASSERT_EQ(with_old.exit_code, 0) << with_old.err;
  EXPECT_EQ(with_old.err, "");
  EXPECT_EQ(with_old.out, with_new.out);
}

TEST_F(FitCameraCli, MalformedFileExitsTwoNamingTheLine) {
  std::string text = noisy_samples_csv(8, 5);
  text += "451.0,12.5,oops,3.0,4.0\n";  // line 7: header + 5 rows + this one
  const std::string csv = write("bad.csv", text);
  const testing::CliResult run = run_cli(csv);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.out, "");  // nothing on stdout for bad input
  EXPECT_NE(run.err.find(csv + ":7:"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("oops"), std::string::npos) << run.err;
  EXPECT_THROW(
      {
        std::ostringstream out;
        run_fit_camera(csv, out);
      },
      UserError);
}

TEST_F(FitCameraCli, MissingFileExitsTwo) {
  const std::string csv = (dir_ / "absent.csv").string();
  const testing::CliResult run = run_cli(csv);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(csv), std::string::npos) << run.err;
}

// A folder given as the samples file is named as a folder (it used to read as an empty file).
TEST_F(FitCameraCli, AFolderIsNotASamplesFile) {
  const std::string folder = (dir_ / "samples_dir").string();
  std::filesystem::create_directories(folder);
  const testing::CliResult run = run_cli(folder);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(folder + ": a directory"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("empty file"), std::string::npos) << run.err;
}

TEST_F(FitCameraCli, FailedFitExitsOneWithStatusAndNullC) {
  // collinear tool points: a well-formed file, but no camera can be fitted to it.
  std::string text = "Fx_mm,Fy_mm,Fz_mm,Xc_px,Yc_px\n";
  for (int i = 0; i < 6; ++i) {
    text += std::to_string(400 + 10 * i) + ",0,200," + std::to_string(300 + 8 * i) + ",240\n";
  }
  const std::string csv = write("line.csv", text);
  std::ostringstream out;
  EXPECT_EQ(run_fit_camera(csv, out), 1);
  const nlohmann::json j = nlohmann::json::parse(out.str());
  EXPECT_TRUE(j["C"].is_null());
  EXPECT_TRUE(j["rms_px"].is_null());
  EXPECT_EQ(j["converged"].get<bool>(), false);
  EXPECT_EQ(j["status"].get<std::string>(), "degenerate_samples");
  EXPECT_EQ(out.str().find("nan"), std::string::npos);
  EXPECT_EQ(out.str().find("NaN"), std::string::npos);

  const testing::CliResult run = run_cli(csv);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.out, out.str());
}

}  // namespace
}  // namespace sm7::app
