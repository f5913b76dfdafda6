// A cell taken over by another paper condition of the same scene structure (app::Cell::take: World
// updated in place, its kept frames carried over, its kept moves forgotten) gives every trial's
// result exactly as a cell built for that condition: the trials' wire lines (exact to the bit; the
// method's wall time left out) are equal. A condition of another structure is refused and leaves
// the cell as it was. A lens camera whose field of view changes between two scenes of one cell is
// drawn with its new lens (its render plan is made again): the frames and results of a cell built
// for the second scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "app/rig/frame_sink.hpp"
#include "app/rig/trial.hpp"
#include "app/rig/trial_wire.hpp"
#include "app/scenario/paper_conditions.hpp"
#include "app/scenario/scenario.hpp"

namespace sm7::app {
namespace {

const PaperCondition& named(const std::vector<PaperCondition>& all, const std::string& name) {
  const auto it =
      std::find_if(all.begin(), all.end(), [&](const PaperCondition& c) { return c.name == name; });
  if (it == all.end()) throw std::logic_error("no paper condition " + name);
  return *it;
}

// The trials' wire lines, without the method's wall time (a timing, not a result).
std::vector<std::string> trials(Cell& cell, int n) {
  std::vector<std::string> lines;
  for (int k = 0; k < n; ++k) {
    TrialResult r = run_trial(cell, k);
    r.method_wall_s = 0.0;
    lines.push_back(to_wire(r));
  }
  return lines;
}

TEST(CellTake, ATakenCellGivesTheResultsOfANewOne) {
  const std::vector<PaperCondition> all = paper_conditions(load_scenario(default_paper_scenario()));
  // Region A types 3 and 7 (the same obstacle bodies, other hidden steps), then region B type 2.
  Cell cell(named(all, "A_type_3").scenario);
  const std::vector<std::string> a3 = trials(cell, 2);
  for (const char* next : {"A_type_7", "A_type_11"}) {
    const Scenario& s = named(all, next).scenario;
    ASSERT_TRUE(cell.take(s)) << next;
    EXPECT_EQ(&cell.scenario(), &s);
    Cell fresh(s);
    const std::vector<std::string> taken = trials(cell, 2);
    EXPECT_EQ(taken, trials(fresh, 2)) << next;
    EXPECT_NE(taken, a3) << next << ": the conditions must differ for the test to mean anything";
  }
  // The kept frames were found across conditions (steps no obstacle hides are the same images).
  EXPECT_GT(cell.renderer().frame_memo()->hits(), 0);

  const Scenario& other = named(all, "no_obstacle").scenario;  // no obstacle bodies at all
  const Scenario* before = &cell.scenario();
  EXPECT_FALSE(cell.take(other));
  EXPECT_EQ(&cell.scenario(), before);
}

// Every frame of a trial, as bytes.
class FrameBytes : public FrameSink {
 public:
  void frame(const controller::Look&, int, const GrayImage& image,
             const std::optional<vision::Detection>&) override {
    bytes.append(image.pixels.begin(), image.pixels.end());
  }
  std::string bytes;
};

// Trial 0 with its frames: the frames' bytes, then the wire line (without the method's wall time).
std::pair<std::string, std::string> trial0(Cell& cell) {
  FrameBytes sink;
  TrialResult r = run_trial(cell, 0, nullptr, &sink);
  r.method_wall_s = 0.0;
  return {sink.bytes, to_wire(r)};
}

TEST(CellTake, ALensCameraWhoseFieldOfViewChangedIsDrawnWithItsNewLens) {
  const Scenario at18 = load_scenario(std::string(SM7_SOURCE_DIR) + "/scenes/examples/lens.yaml");
  Scenario at16 = at18;
  // cam_right: fovy_deg 18 with a distortion (k1 0.15), so its image is a remap (sim/render_plan.hpp).
  ASSERT_EQ(at18.cameras[2].fovy_deg, 18.0);
  ASSERT_FALSE(at18.cameras[2].distortion.is_zero());
  at16.cameras[2].fovy_deg = 16.0;
  Cell cell(at18);
  const auto before = trial0(cell);
  ASSERT_TRUE(cell.take(at16));
  Cell fresh(at16);
  const auto taken = trial0(cell);
  const auto made = trial0(fresh);
  EXPECT_TRUE(taken.first == made.first) << "the taken cell's frames differ from a new cell's";
  EXPECT_EQ(taken.second, made.second);
  // The two lenses give other frames (the test would prove nothing otherwise).
  EXPECT_FALSE(before.first == taken.first);
  // Trial 1 (regions, the frames kept from trial 0) agrees too.
  TrialResult r1 = run_trial(cell, 1), f1 = run_trial(fresh, 1);
  r1.method_wall_s = f1.method_wall_s = 0.0;
  EXPECT_EQ(to_wire(r1), to_wire(f1));
}

}  // namespace
}  // namespace sm7::app
