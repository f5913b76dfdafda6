#pragma once
// A trial result on its way from a worker process to the parent: one line of JSON that holds every
// field exactly (doubles are written to round-trip, enums as their values, joints in the
// controller's radians), so that parse(dump(r)) == r and `--jobs` cannot change a number. This is
// not a file format: files are written by app/report/ from the typed result.
#include <string>

#include "app/rig/trial_result.hpp"

namespace sm7::app {

std::string to_wire(const TrialResult& r);
TrialResult from_wire(const std::string& line);  // std::runtime_error on a malformed line

}  // namespace sm7::app
