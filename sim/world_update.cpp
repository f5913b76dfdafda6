// World::update: a world made again for a scene of the same structure without compiling the robot,
// its cell and the tag textures again, nor making a new GL context (dataset samples, app/dataset/).
// The numbers come from MuJoCo's compiler itself, run on the changed parts only, so nothing of the
// compiler's arithmetic (axes to quaternions, text to floats, inertia from geoms) is copied here.
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include "sim/world.hpp"

namespace sm7::sim {
namespace {

// The model holds a camera's name, and its image size as the off-screen buffer's; everything else
// of a camera is a value update() sets (the pose, the field of view) or one the model does not hold
// (intrinsics, distortion: a Renderer's plans are kept with the values they were made from).
bool same_cameras(const std::vector<CameraSpec>& a, const std::vector<CameraSpec>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].name != b[i].name || a[i].width_px != b[i].width_px ||
        a[i].height_px != b[i].height_px)
      return false;
  return true;
}

bool same_obstacles(const std::vector<ObstacleSpec>& a, const std::vector<ObstacleSpec>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].name != b[i].name) return false;
  return true;
}

template <typename T>
void copy_row(T* to, const T* from, int to_id, int from_id, int width) {
  std::memcpy(to + static_cast<std::size_t>(width) * to_id,
              from + static_cast<std::size_t>(width) * from_id, sizeof(T) * width);
}

int id_in(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::logic_error("the scene's parts lack '" + name + "'");
  return id;
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};

}  // namespace

bool same_structure(const SceneSpec& built, const SceneSpec& next) {
  return same_cameras(built.cameras, next.cameras) &&
         same_obstacles(built.obstacles, next.obstacles) &&
         built.target_marker == next.target_marker && built.tool_tag_id == next.tool_tag_id &&
         built.target_tag_id == next.target_tag_id && built.models_dir == next.models_dir &&
         built.appearance.floor_texture_png.empty() == next.appearance.floor_texture_png.empty() &&
         built.appearance.background_texture_png.empty() ==
             next.appearance.background_texture_png.empty();
}

bool World::update(const SceneSpec& next) {
  if (!same_structure(spec_, next))
    throw std::invalid_argument("World::update: the new scene's structure differs; build a World");
  const std::unique_ptr<mjModel, ModelDeleter> parts(
      load_scene_model(build_scene_parts_files(next), next.models_dir));
  const mjModel* p = parts.get();
  mjModel* m = model_;

  for (const CameraSpec& c : next.cameras) {
    const int to = id_in(m, mjOBJ_CAMERA, c.name), from = id_in(p, mjOBJ_CAMERA, c.name);
    copy_row(m->cam_pos, p->cam_pos, to, from, 3);
    copy_row(m->cam_quat, p->cam_quat, to, from, 4);
    copy_row(m->cam_fovy, p->cam_fovy, to, from, 1);
  }
  for (const ObstacleSpec& o : next.obstacles) {
    const int gto = id_in(m, mjOBJ_GEOM, o.name), gfrom = id_in(p, mjOBJ_GEOM, o.name);
    copy_row(m->geom_type, p->geom_type, gto, gfrom, 1);
    copy_row(m->geom_size, p->geom_size, gto, gfrom, 3);
    copy_row(m->geom_rbound, p->geom_rbound, gto, gfrom, 1);
    copy_row(m->geom_pos, p->geom_pos, gto, gfrom, 3);
    copy_row(m->geom_quat, p->geom_quat, gto, gfrom, 4);
    const int bto = id_in(m, mjOBJ_BODY, o.name), bfrom = id_in(p, mjOBJ_BODY, o.name);
    copy_row(m->body_mass, p->body_mass, bto, bfrom, 1);
    copy_row(m->body_inertia, p->body_inertia, bto, bfrom, 3);
    copy_row(m->body_ipos, p->body_ipos, bto, bfrom, 3);
    copy_row(m->body_iquat, p->body_iquat, bto, bfrom, 4);
    const int mto = id_in(m, mjOBJ_MATERIAL, o.name), mfrom = id_in(p, mjOBJ_MATERIAL, o.name);
    copy_row(m->mat_rgba, p->mat_rgba, mto, mfrom, 4);
    copy_row(m->mat_emission, p->mat_emission, mto, mfrom, 1);
  }
  // The headlight's ambient and diffuse colours (its specular stays models/sm7.xml's).
  std::memcpy(m->vis.headlight.ambient, p->vis.headlight.ambient, sizeof(m->vis.headlight.ambient));
  std::memcpy(m->vis.headlight.diffuse, p->vis.headlight.diffuse, sizeof(m->vis.headlight.diffuse));
  bool textures_changed = false;
  for (const char* name : {kFloorTexture, kBackgroundTexture}) {
    const int to = mj_name2id(m, mjOBJ_TEXTURE, name);
    if (to < 0) continue;  // same_structure: absent from both
    const int from = id_in(p, mjOBJ_TEXTURE, name);
    const std::size_t bytes = 3u * static_cast<std::size_t>(m->tex_width[to]) * m->tex_height[to];
    if (m->tex_width[to] != p->tex_width[from] || m->tex_height[to] != p->tex_height[from])
      throw std::invalid_argument(std::string("World::update: texture ") + name + " changed size");
    textures_changed = textures_changed || std::memcmp(m->tex_rgb + m->tex_adr[to],
                                                       p->tex_rgb + p->tex_adr[from], bytes) != 0;
    std::memcpy(m->tex_rgb + m->tex_adr[to], p->tex_rgb + p->tex_adr[from], bytes);
  }

  // The model's own key light and tag, as the compiler leaves them for mj_setConst; then what the
  // compiler derives from bodies, cameras and lights at qpos0 (subtree masses, the mean body size and
  // mass, cameras' and lights' reference frames), as its own last step computes it; then the new
  // appearance, after compiling, as a new World applies it.
  if (const int light = mj_name2id(m, mjOBJ_LIGHT, "key"); light >= 0) {
    std::memcpy(m->light_dir + 3 * light, model_appearance_.light_dir.data(), 3 * sizeof(mjtNum));
    std::memcpy(m->light_diffuse + 3 * light, model_appearance_.light_diffuse.data(),
                3 * sizeof(float));
  }
  if (const int tag = mj_name2id(m, mjOBJ_GEOM, "tool_tag"); tag >= 0) {
    std::memcpy(m->geom_size + 3 * tag, model_appearance_.tag_size.data(), 3 * sizeof(mjtNum));
    m->geom_rbound[tag] = model_appearance_.tag_rbound;
  }
  // models/sm7.xml gives the extent and the centre (<statistic>), which the compiler puts over what
  // mj_setConst computes (from bodies parked 5 m below the floor, among others).
  const mjStatistic given = m->stat;
  mj_resetData(m, data_);  // mocap bodies where the model puts them, as in a new mjData
  mj_setConst(m, data_);
  m->stat.extent = given.extent;
  std::memcpy(m->stat.center, given.center, sizeof(given.center));
  spec_ = next;
  files_.reset();
  apply_appearance();
  // The new scene's camera poses are its own poses now (reset() and a moving camera return to them).
  nominal_cam_pos_.assign(m->cam_pos, m->cam_pos + 3 * m->ncam);
  nominal_cam_quat_.assign(m->cam_quat, m->cam_quat + 4 * m->ncam);
  reset();
  revision_ = next_revision();
  if (textures_changed) texture_revision_ = revision_;
  return textures_changed;
}

}  // namespace sm7::sim
