#include "bench/micro/bench_fixture.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "app/rig/sim_setup.hpp"
#include "app/scenario/paper_conditions.hpp"

namespace sm7::bench {
namespace {

void settle_mid(BenchCell& b) {
  b.robot = std::make_unique<sim::SimRobot>(b.cell->world());
  b.robot->move_to(app::to_sim(b.scenario.trajectory.at(kMidStep)));
  b.cell->world().forward();
}

std::string models_without_quality() {
  const std::string src = sim::resolve_models_dir("") + "/sm7.xml";
  std::ifstream in(src);
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const std::string quality = "<quality shadowsize=\"0\" offsamples=\"0\"/>";
  const auto at = xml.find(quality);
  if (at == std::string::npos)
    throw std::runtime_error(src + ": no <quality> override found to remove");
  xml.erase(at, quality.size());
  const auto dir = std::filesystem::temp_directory_path() / "sm7bench_mujoco_defaults";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "sm7.xml") << xml;
  return dir.string();
}

}  // namespace

BenchCell& default_cell() {
  static BenchCell* b = [] {
    auto* c = new BenchCell;
    c->scenario = app::load_scenario(app::default_paper_scenario());
    // Every render draws (no kept frames): the benchmarks measure the drawing; the loop step of a
    // later trial, with its frames kept, is BM_LoopStep_ThreeCamerasKeptFrames.
    c->cell = std::make_unique<app::Cell>(c->scenario, app::RunOptions{.full_frames = true});
    settle_mid(*c);
    return c;
  }();
  return *b;
}

BenchCell& mujoco_defaults_cell() {
  static BenchCell* b = [] {
    auto* c = new BenchCell;
    c->scenario = app::load_scenario(app::default_paper_scenario());
    ::setenv("SM7_MODELS_DIR", models_without_quality().c_str(), 1);
    c->cell = std::make_unique<app::Cell>(c->scenario);
    ::unsetenv("SM7_MODELS_DIR");
    settle_mid(*c);
    return c;
  }();
  return *b;
}

}  // namespace sm7::bench
