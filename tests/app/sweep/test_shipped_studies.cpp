// The study specs shipped in scenes/studies/ load; those of keys this build knows make only valid
// points (the scenario loader accepts every one).
#include <gtest/gtest.h>

#include <filesystem>

#include "app/sweep/sweep_point.hpp"
#include "app/sweep/sweep_spec.hpp"

namespace sm7::app {
namespace {

namespace fs = std::filesystem;
const fs::path kStudies = fs::path(SM7_SOURCE_DIR) / "scenes/studies";

TEST(ShippedStudies, EverySpecLoads) {
  int loaded = 0;
  for (const auto& entry : fs::directory_iterator(kStudies)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const SweepSpec spec = load_sweep_spec(entry.path().string());
    EXPECT_FALSE(sweep_points(spec).empty());
    ++loaded;
  }
  EXPECT_GE(loaded, 4);
}

TEST(ShippedStudies, CameraAndApproachStudiesHaveOnlyValidPoints) {
  for (const char* name : {"cameras.yaml", "approach.yaml"}) {
    SCOPED_TRACE(name);
    const SweepSpec spec = load_sweep_spec((kStudies / name).string());
    const SweepBase base = load_sweep_base(spec);
    const auto values = sweep_points(spec);
    EXPECT_EQ(values.size(), std::string(name) == "cameras.yaml" ? 75u : 25u);
    for (const auto& v : values) {
      const SweepPoint p = make_point(spec, base, v);
      EXPECT_TRUE(p.scenario) << "point " << p.index << ": " << p.message;
    }
  }
}

}  // namespace
}  // namespace sm7::app
