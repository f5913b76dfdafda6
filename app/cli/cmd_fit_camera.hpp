#pragma once
// `sm7sim fit-camera --samples FILE.csv`: fit the six-parameter camera model (3) to samples by
// Gauss-Newton (5) and print the result as one JSON object on out:
//
//   {"C": [C1..C6] or null, "rms_px": (8) or null, "iterations": n, "converged": bool,
//    "status": "converged" | "max_iterations" | "too_few_samples" | ..., "samples_used": n}
//
// C and rms_px are null unless the fit converged (never a NaN). Returns 0 when the fit converged
// and 1 when it did not (the status says why). A malformed file throws UserError (exit status 2).
#include <ostream>
#include <string>

namespace sm7::app {

int run_fit_camera(const std::string& csv_path, std::ostream& out);

}  // namespace sm7::app
