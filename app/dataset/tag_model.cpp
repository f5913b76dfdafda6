#include "app/dataset/tag_model.hpp"

#include <Eigen/Core>

#include "sim/units.hpp"

namespace sm7::app {

Json tag_model_json(const sim::World& world, const std::string& geom_name) {
  const mjModel* m = world.model();
  const mjData* d = world.data();
  const int geom = world.geom_id(geom_name);
  const Eigen::Vector3d p_m(d->geom_xpos[3 * geom], d->geom_xpos[3 * geom + 1],
                            d->geom_xpos[3 * geom + 2]);
  const Eigen::Matrix3d R =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * geom);
  const Eigen::Vector3d half_m(m->geom_size[3 * geom], m->geom_size[3 * geom + 1],
                               m->geom_size[3 * geom + 2]);
  return {{"geom", geom_name},
          {"position_mm", to_json_vec(Eigen::Vector3d(sim::m_to_mm(p_m)))},
          {"R_WM", matrix_json(R)},
          {"size_mm", to_json_vec(Eigen::Vector3d(sim::m_to_mm(Eigen::Vector3d(2.0 * half_m))))}};
}

}  // namespace sm7::app
