#pragma once
// JSON helpers every output file shares: vectors and matrices as arrays, optional values as null
// (never a NaN in a file).
#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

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

// A 64-bit seed as a JSON string of decimal digits: a JSON number above 2^53 loses digits in jq,
// JavaScript and every reader that parses numbers as doubles. Every file the project writes holds
// its seeds this way (docs/scenarios.md).
Json seed_json(std::uint64_t seed);
// A seed read back from one of the project's files: a string of decimal digits (what seed_json
// writes) or, from files written before seeds were strings, a non-negative whole number. Throws
// std::invalid_argument naming `what` otherwise.
std::uint64_t seed_from_json(const Json& value, const std::string& what);

}  // namespace sm7::app
