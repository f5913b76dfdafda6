// The six-parameter model (3) fitted by (4)-(5) to samples made by projecting the paper's 21-step
// trajectory through the real, perspective, default cameras (their ground-truth pinhole geometry read
// back from MuJoCo); and the same samples through `sm7sim fit-camera` give the library's numbers.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "app/rig/sim_setup.hpp"
#include "app/scenario/scenario.hpp"
#include "controller/sm7_kinematics.hpp"
#include "sim/camera_geometry.hpp"
#include "sim/world.hpp"
#include "vision/parameter_estimator.hpp"

namespace sm7 {
namespace {

TEST(FitDefaultCameras, ConvergesOnThePapersTrajectoryAndMatchesTheCli) {
  const app::Scenario s =
      app::load_scenario(std::string(SM7_SOURCE_DIR) + "/scenes/paper/no_obstacle.yaml");
  sim::World world(app::scene_spec_for(s));
  for (int c = 0; c < world.camera_count(); ++c) {
    const sim::CameraGeometry g = sim::camera_geometry(world, c);
    std::vector<vision::Sample> samples;
    for (const auto& q : s.trajectory) {
      const Eigen::Vector3d F = controller::forward_kinematics(q);
      samples.push_back({F, *g.project(F), 1.0});
    }
    const vision::FitResult fit = vision::fit_camera(samples);
    ASSERT_TRUE(fit.converged()) << g.name << ": " << vision::to_string(fit.status);
    // The orthographic model cannot follow perspective exactly: what is left is the model's error,
    // reported here (paper: 0.001-1.134 px with real cameras). Measured 2026-12-21: 0.198 (left),
    // 0.187 (centre), 0.121 (right) px, exact projections; held to 0.22 px (+11 %).
    std::cout << g.name << ": fit rms (8) on exact perspective projections " << fit.rms_px
              << " px in " << fit.iterations << " iterations\n";
    EXPECT_LT(fit.rms_px, 0.22);
    // What the fit knows (vision/parameter_estimator.hpp): C1..C4 uncertain by far less than the
    // 10 % that would make it ill-conditioned: measured 0.0036, 0.0041, 0.0020 (2026-12-21); held
    // to 0.005 (+21 %).
    std::cout << g.name << ": relative standard deviation of C1..C4 " << fit.relative_std << "\n";
    EXPECT_LT(fit.relative_std, 0.005);

    // The same samples through the CLI, written with round-trip precision.
    const std::string csv = ::testing::TempDir() + "fit_" + g.name + ".csv";
    {
      std::ofstream out(csv);
      out.precision(17);
      out << "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px\n";
      for (const auto& smp : samples) {
        out << smp.F_mm.x() << ',' << smp.F_mm.y() << ',' << smp.F_mm.z() << ',' << smp.pixel_px.x()
            << ',' << smp.pixel_px.y() << '\n';
      }
    }
    const std::string command = std::string("'") + SM7_CLI + "' fit-camera --samples '" + csv + "'";
    FILE* pipe = ::popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string text;
    char buffer[4096];
    while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) text += buffer;
    ASSERT_EQ(::pclose(pipe), 0) << text;
    const auto j = nlohmann::json::parse(text);
    EXPECT_TRUE(j["converged"].get<bool>());
    for (int k = 0; k < 6; ++k) EXPECT_EQ(j["C"][k].get<double>(), fit.C[k]) << "C" << k + 1;
    EXPECT_EQ(j["rms_px"].get<double>(), fit.rms_px);
    EXPECT_EQ(j["iterations"].get<int>(), fit.iterations);
    std::remove(csv.c_str());
  }
}

}  // namespace
}  // namespace sm7
