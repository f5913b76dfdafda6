#include "app/infra/json_util.hpp"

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

}  // namespace sm7::app
