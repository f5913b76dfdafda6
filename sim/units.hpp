#pragma once
// The sim boundary's one unit conversion: the project speaks millimetres, MuJoCo metres.
#include <Eigen/Core>

namespace sm7::sim {

inline constexpr double kMmPerM = 1000.0;
inline double mm_to_m(double mm) {
  return mm / kMmPerM;
}
inline double m_to_mm(double m) {
  return m * kMmPerM;
}
inline Eigen::Vector3d mm_to_m(const Eigen::Vector3d& p_mm) {
  return p_mm / kMmPerM;
}
inline Eigen::Vector3d m_to_mm(const Eigen::Vector3d& p_m) {
  return p_m * kMmPerM;
}

}  // namespace sm7::sim
