// A spec's points: the grid's product in the spec's order (the first parameter slowest), each with
// every random draw; a draw is the seeded uniform of core/random.hpp, recomputed here.
#include <gtest/gtest.h>

#include "app/sweep/sweep_spec.hpp"
#include "core/random.hpp"
#include "core/seeds.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::ScratchDir;

TEST(SweepPoints, GridIsTheProductFirstParameterSlowest) {
  const ScratchDir dir("sweep_points");
  const auto spec = load_sweep_spec(dir.write("s.yaml", R"(scenario: base.yaml
parameters:
  - {key: method, values: [paper, refine]}
  - {key: 'trajectory.approach_mm[2]', values: [140, 150, 160]}
)").string());
  EXPECT_EQ(spec.scenario_file, (dir / "base.yaml").string());  // relative to the spec
  const auto points = sweep_points(spec);
  ASSERT_EQ(points.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(points[i].index, i);
    EXPECT_EQ(value_text(points[i].values[0]), i < 3 ? "paper" : "refine");
    EXPECT_EQ(value_text(points[i].values[1]), std::to_string(140 + 10 * (i % 3)));
  }
}

TEST(SweepPoints, RandomValuesComeFromTheSpecSeed) {
  const ScratchDir dir("sweep_points");
  const auto spec = load_sweep_spec(dir.write("s.yaml", R"(scenario: base.yaml
seed: 99
random_points: 4
parameters:
  - {key: method, values: [paper, refine]}
  - {key: 'trajectory.approach_mm[2]', range: [135, 175]}
  - {key: 'trajectory.approach_mm[0]', range: [500, 520]}
)").string());
  const auto points = sweep_points(spec);
  ASSERT_EQ(points.size(), 8u);  // 2 grid points x 4 draws
  for (int i = 0; i < 8; ++i) {
    const int draw = i % 4;
    for (int j : {1, 2}) {
      const double lo = j == 1 ? 135 : 500, hi = j == 1 ? 175 : 520;
      CounterRng rng(derive_seed(99, {static_cast<std::uint64_t>(draw), static_cast<std::uint64_t>(j)}));
      const double expected = lo + (hi - lo) * rng.uniform();
      const double got = points[i].values[j].as<double>();
      EXPECT_EQ(got, expected) << "point " << i << " parameter " << j;  // exact: shortest text
      EXPECT_GE(got, lo);
      EXPECT_LE(got, hi);
    }
  }
  // The same draws for both grid points, and again on another call.
  EXPECT_EQ(value_text(points[1].values[1]), value_text(points[5].values[1]));
  EXPECT_EQ(value_text(sweep_points(spec)[3].values[2]), value_text(points[3].values[2]));
  EXPECT_NE(value_text(points[0].values[1]), value_text(points[1].values[1]));
}

}  // namespace
}  // namespace sm7::app
