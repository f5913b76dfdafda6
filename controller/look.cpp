#include "controller/look.hpp"

namespace sm7::controller {

const char* to_string(LookKind kind) {
  switch (kind) {
    case LookKind::kCalibration:
      return "calibration";
    case LookKind::kTarget:
      return "target";
    case LookKind::kTrajectory:
      return "trajectory";
    case LookKind::kRefinement:
      return "refinement";
  }
  return "unknown";
}

}  // namespace sm7::controller
