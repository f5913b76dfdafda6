// The study specs shipped in scenes/studies/ load; those of keys this build knows make only valid
// points (the scenario loader accepts every one).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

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

TEST(ShippedStudies, CameraApproachAndKnowledgeStudiesHaveOnlyValidPoints) {
  const std::map<std::string, std::size_t> points = {
      {"cameras.yaml", 75}, {"approach.yaml", 25}, {"knowledge.yaml", 24}};
  for (const auto& [name, count] : points) {
    SCOPED_TRACE(name);
    const SweepSpec spec = load_sweep_spec((kStudies / name).string());
    const SweepBase base = load_sweep_base(spec);
    const auto values = sweep_points(spec);
    EXPECT_EQ(values.size(), count);
    for (const auto& v : values) {
      const SweepPoint p = make_point(spec, base, v);
      EXPECT_TRUE(p.scenario) << "point " << p.index << ": " << p.message;
    }
  }
}

// The arrangement's cameras state the reference camera's `known` block with its distance and focal
// length scaled by distance / reference distance (docs/sweeps.md), computed here from the base's
// own statements and the arrangement's distances; the principal point is kept.
TEST(ShippedStudies, ArrangedCamerasStateTheReferencesValuesScaled) {
  const SweepSpec spec = load_sweep_spec((kStudies / "cameras.yaml").string());
  const SweepBase base = load_sweep_base(spec);
  const sim::CameraSpec& ref = base.scenario.cameras.front();
  const double ref_distance = (ref.position_mm - ref.look_at_mm).norm();
  const controller::CameraKnowledge stated = camera_knowledge(base.scenario).front();
  ASSERT_TRUE(stated.distance_mm && stated.focal_px && stated.principal_px);
  int checked = 0;
  for (const auto& v : sweep_points(spec)) {
    const SweepPoint p = make_point(spec, base, v);
    ASSERT_TRUE(p.scenario) << p.message;
    const double factor = v.values[2].as<double>() / ref_distance;  // cameras.distance_mm
    for (const auto& k : camera_knowledge(*p.scenario)) {
      ASSERT_TRUE(k.distance_mm && k.focal_px && k.principal_px) << k.name;
      // exact() writes the shortest text that reads back to the same double.
      EXPECT_DOUBLE_EQ(*k.distance_mm, *stated.distance_mm * factor) << k.name;
      EXPECT_DOUBLE_EQ(*k.focal_px, *stated.focal_px * factor) << k.name;
      EXPECT_EQ(*k.principal_px, *stated.principal_px) << k.name;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3 * (2 + 3 + 4 + 5 + 6) * 5);  // distances x counts' cameras x methods
}

}  // namespace
}  // namespace sm7::app
