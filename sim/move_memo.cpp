#include "sim/move_memo.hpp"

#include <cstring>

namespace sm7::sim {
namespace {

// The physics state's arrays in one order: (pointer, count) pairs of mjtNum.
template <typename D, typename F>
void for_each_array(const mjModel* m, D* d, F f) {
  f(&d->time, 1);
  f(d->qpos, m->nq), f(d->qvel, m->nv), f(d->act, m->na), f(d->qacc_warmstart, m->nv);
  f(d->ctrl, m->nu), f(d->qfrc_applied, m->nv), f(d->xfrc_applied, 6 * m->nbody);
  f(d->mocap_pos, 3 * m->nmocap), f(d->mocap_quat, 4 * m->nmocap), f(d->userdata, m->nuserdata);
}

void append(std::string& out, const void* p, std::size_t n) {
  out.append(static_cast<const char*>(p), n);
}
void append(std::string& out, const JointVector& v) {
  for (int i = 0; i < 4; ++i) append(out, &v[i], sizeof(double));
}

}  // namespace

std::string MoveMemo::physics_state(const mjModel* m, const mjData* d) {
  std::string out;
  for_each_array(m, d, [&](const mjtNum* a, int n) {
    append(out, a, sizeof(mjtNum) * static_cast<std::size_t>(n));
  });
  return out;
}

void MoveMemo::restore(const mjModel* m, mjData* d, const std::string& physics) {
  std::size_t at = 0;
  for_each_array(m, d, [&](mjtNum* a, int n) {
    const std::size_t bytes = sizeof(mjtNum) * static_cast<std::size_t>(n);
    std::memcpy(a, physics.data() + at, bytes);
    at += bytes;
  });
  mj_forward(m, d);
}

std::string MoveMemo::key(const World& world, const JointVector& command,
                          const JointVector& setpoint, const JointVector& integral,
                          const ServoOptions& o) {
  std::string out;
  const std::uint64_t revision = world.revision();
  append(out, &revision, sizeof revision);
  append(out, command), append(out, setpoint), append(out, integral);
  for (double v : {o.min_move_s, o.speed_rad_s, o.speed_mm_s, o.integral_gain_per_s,
                   o.position_tol_rad, o.position_tol_mm, o.velocity_tol_rad_s, o.velocity_tol_mm_s,
                   o.hold_s, o.max_settle_s, o.encoder_counts_per_rev, o.encoder_resolution_mm}) {
    append(out, &v, sizeof v);
  }
  return out + physics_state(world.model(), world.data());
}

}  // namespace sm7::sim
