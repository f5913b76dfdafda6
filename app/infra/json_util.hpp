#pragma once
// JSON helpers every output file shares: vectors and matrices as arrays, optional values as null
// (never a NaN in a file).
#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <optional>

namespace sm7::app {

using Json = nlohmann::ordered_json;

Json to_json_vec(const Eigen::VectorXd& v);
inline Json to_json_vec(const Eigen::Vector3d& v) {
  return to_json_vec(Eigen::VectorXd(v));
}
inline Json to_json_vec(const Eigen::Vector2d& v) {
  return to_json_vec(Eigen::VectorXd(v));
}
// A 3 x 3 matrix as three rows.
Json matrix_json(const Eigen::Matrix3d& M);
// The vector, or null.
template <typename V>
Json optional_json(const std::optional<V>& v) {
  return v ? to_json_vec(*v) : Json(nullptr);
}

}  // namespace sm7::app
