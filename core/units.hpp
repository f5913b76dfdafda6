#pragma once
// Angle units: files speak degrees (the unit in the key: theta1_deg), code speaks radians. The two
// factors are kept apart on purpose: x / kDegPerRad and x * kRadPerDeg can differ in the last bit,
// and each conversion in the project keeps the arithmetic it has always had, so results stay
// bit-identical. (Millimetres and MuJoCo's metres meet only at the sim boundary: sim/units.hpp.)
#include <numbers>

namespace sm7 {

inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
// The one conversion written as (deg * pi) / 180, as the camera geometry has always computed it.
inline double deg_times_pi_over_180(double deg) {
  return deg * std::numbers::pi / 180.0;
}

}  // namespace sm7
