#pragma once
// How a run is carried out, beside the scenario (what is run): options a user gives on the command
// line, not in the scenario file. They choose how the numbers are made, never the numbers.

namespace sm7::app {

struct RunOptions {
  // --full-frames: every look draws, exposes and may search the whole image, and no frame is kept
  // between trials; false: the cell keeps its frames (sim/frame_memo.hpp) and a look with a
  // predicted region exposes only that region of the whole frame (app/rig/sim_rig.hpp). The same
  // pixels either way.
  bool full_frames = false;
  bool operator==(const RunOptions&) const = default;
};

}  // namespace sm7::app
