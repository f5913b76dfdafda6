#include "sim/tag_geometry.hpp"

#include "sim/scene_builder.hpp"
#include "sim/units.hpp"

namespace sm7::sim {

TagPose tag_pose(const World& world, const std::string& geom_name) {
  const mjModel* m = world.model();
  const mjData* d = world.data();
  const int geom = world.geom_id(geom_name);
  const Eigen::Vector3d p_WG(d->geom_xpos[3 * geom], d->geom_xpos[3 * geom + 1],
                             d->geom_xpos[3 * geom + 2]);
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WG(d->geom_xmat + 9 * geom);
  const double half_thickness_m = m->geom_size[3 * geom + 2];
  // The black square scales with the face (a dataset may draw the tag's size; sim/world.cpp).
  const double b = mm_to_m(kTagBlackHalfMm) * (m->geom_size[3 * geom] / mm_to_m(kTagFaceHalfMm));
  TagPose tag;
  tag.body = m->geom_bodyid[geom];
  tag.normal = R_WG.col(2);
  const Eigen::Vector3d centre_m = p_WG + half_thickness_m * tag.normal;
  tag.centre_mm = m_to_mm(centre_m);
  const double signs[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};  // (right, up)
  for (int k = 0; k < 4; ++k) {
    tag.corners_mm[k] = m_to_mm(
        Eigen::Vector3d(centre_m + b * (signs[k][0] * R_WG.col(0) + signs[k][1] * R_WG.col(1))));
  }
  return tag;
}

}  // namespace sm7::sim
