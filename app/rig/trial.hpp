#pragma once
// One trial of a scenario: a fresh start of the simulated cell, the vision control loop closed on it,
// and everything measured (app/rig/trial_result.hpp).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/infra/stage_times.hpp"
#include "app/rig/frame_sink.hpp"
#include "app/rig/run_options.hpp"
#include "app/rig/trial_result.hpp"
#include "app/scenario/scenario.hpp"
#include "controller/method_registry.hpp"
#include "sim/move_memo.hpp"
#include "sim/renderer.hpp"
#include "sim/world.hpp"

namespace sm7::app {

// What a cell's renderer keeps of the frames it drew (sim/frame_memo.hpp): every look of a trial's
// trajectory recurs bit for bit in the next trial, so later trials take them from there. 128 MiB holds
// about 400 frames of 640 x 480 with their keys (the 22 looks, 21 steps and the target, of 18
// cameras); looks beyond it are drawn every time.
inline constexpr std::size_t kCellFrameMemoBytes = std::size_t{128} << 20;
// What a cell keeps of the trajectory's moves (sim/move_memo.hpp): an entry is a few hundred bytes
// of physics state, so 4 MiB holds thousands of moves; moves beyond it are simulated every time.
inline constexpr std::size_t kCellMoveMemoBytes = std::size_t{4} << 20;

// A scenario's simulated cell, built once and reset for every trial, run with `options`.
//
// What the cell keeps between trials and scenarios is each kept by the object that derives it and
// follows the world by itself (sim::World::update is the one place that says what a scene change
// invalidates): the world's model (World::update, or a new cell), the renderer's plans, textures
// and frames (sim/renderer.hpp), the trajectory's moves (sim/move_memo.hpp, of one model
// revision). Taking a cell over is therefore only updating its world.
class Cell {
 public:
  explicit Cell(const Scenario& scenario, RunOptions options = {});
  // Makes this the cell of `next` in place when its scene has the same structure
  // (sim::same_structure; World::update), and says whether it did; the options stay the cell's.
  // next must outlive the cell's use of it, as the constructor's scenario.
  bool take(const Scenario& next);
  const Scenario& scenario() const { return *scenario_; }
  const RunOptions& options() const { return options_; }
  sim::World& world() { return *world_; }
  sim::Renderer& renderer() { return *renderer_; }
  // The trajectory's moves kept between trials.
  sim::MoveMemo& moves() { return moves_; }

 private:
  const Scenario* scenario_;
  RunOptions options_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<sim::Renderer> renderer_;
  sim::MoveMemo moves_{kCellMoveMemoBytes};
};

// The cell for `scenario` run with `options` in `slot`: the one there taken over (Cell::take) when
// it runs with the same options, else a new one (the old one destroyed first, so its GL context is
// gone before the next is made).
Cell& cell_for(std::unique_ptr<Cell>& slot, const Scenario& scenario, RunOptions options = {});

// The seed of trial k of a scenario.
std::uint64_t trial_seed(const Scenario& scenario, int trial);

// Runs trial `trial` (0-based) in `cell` with the scenario's method and the cell's options. With
// `times`, adds where the
// trial's wall time went (nothing of it enters the result, which stays deterministic).
// With `frames`, hands it every image the trial makes (app/rig/frame_sink.hpp).
TrialResult run_trial(Cell& cell, int trial, StageTimes* times = nullptr,
                      FrameSink* frames = nullptr);

// Called with a method's index before run_trial_methods runs anything of it (its factory first).
using MethodStarting = std::function<void(std::size_t method)>;

// Trial `trial` for every method on the same observations: the target look and the trajectory's
// moves, renders and detections are made once; a method's calibration looks (before the target look
// on its timeline) are made from the trial's start, which the cell then returns to, and its
// refinement looks and placement from the state the trajectory left (the MuJoCo data and the servo
// restored each time), so its result does not depend on the other methods. One result per method,
// in order. A method whose factory, calibration_moves, estimate or refinement_move throws (anything)
// fails its own trial (method_failed_trial, method_threw); the others' results are as without it.
std::vector<TrialResult> run_trial_methods(Cell& cell, int trial,
                                           const std::vector<controller::MethodChoice>& methods,
                                           StageTimes* times = nullptr, FrameSink* frames = nullptr,
                                           const MethodStarting& starting = {});

// A trial `method` did not finish (controller::LoopStatus::kMethodFailed), the same however it
// failed: its trial, seed, target and method, and `message`; nothing else of it is kept (no
// cameras, steps, moves or times).
TrialResult method_failed_trial(const Scenario& scenario, int trial,
                                const controller::MethodChoice& method, std::string message);
// How a method failed, the one wording of every failed trial's message:
// "method 'NAME' threw: WHAT" (a call of the method threw; `what` is the exception's message)
std::string method_threw(const controller::MethodChoice& method, const std::string& what);
// "method 'NAME' crashed: HOW" (its worker process died while it ran; `how` as death_text gives
// it, e.g. "signal 11 (SIGSEGV)")
std::string method_crashed(const controller::MethodChoice& method, const std::string& how);

}  // namespace sm7::app
