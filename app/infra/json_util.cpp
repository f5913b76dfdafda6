#include "app/infra/json_util.hpp"

#include <charconv>
#include <stdexcept>

namespace sm7::app {

Json to_json_vec(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

Json matrix_json(const Eigen::Matrix3d& M) {
  Json rows = Json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(to_json_vec(Eigen::Vector3d(M.row(r).transpose())));
  return rows;
}

Json seed_json(std::uint64_t seed) {
  return std::to_string(seed);
}

std::uint64_t seed_from_json(const Json& value, const std::string& what) {
  if (value.is_number_unsigned()) return value.get<std::uint64_t>();
  if (value.is_string()) {
    const std::string& text = value.get_ref<const std::string&>();
    std::uint64_t seed = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), seed);
    if (!text.empty() && ec == std::errc() && end == text.data() + text.size()) return seed;
  }
  throw std::invalid_argument(what + ": expected a seed (a string of decimal digits), got " +
                              value.dump());
}

}  // namespace sm7::app
