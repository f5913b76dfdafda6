#include "sim/visibility.hpp"

#include "sim/units.hpp"

namespace sm7::sim {

bool point_visible(const World& world, int camera, const Eigen::Vector3d& p_W_mm,
                   int exclude_body) {
  const mjModel* m = world.model();
  const mjData* d = world.data();
  const Eigen::Vector3d from(d->cam_xpos[3 * camera], d->cam_xpos[3 * camera + 1],
                             d->cam_xpos[3 * camera + 2]);
  const Eigen::Vector3d to = mm_to_m(p_W_mm);
  const Eigen::Vector3d vec = to - from;  // mj_ray's distance is in units of |vec|
  const mjtByte groups[mjNGROUP] = {1, 1, 1, 0, 0, 0};
  int geom = -1;
  const mjtNum distance = mj_ray(m, d, from.data(), vec.data(), groups, 1, exclude_body, &geom);
  // −1: nothing hit. Otherwise a hit closer than the point (1 − 1e-9 of the way) hides it.
  return geom < 0 || distance < 0 || distance >= 1.0 - 1e-9;
}

}  // namespace sm7::sim
