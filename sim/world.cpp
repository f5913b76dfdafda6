#include "sim/world.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include "sim/units.hpp"

namespace sm7::sim {
namespace {

// Revisions (World::revision): one counter for every world of the process.
std::atomic<std::uint64_t> g_revisions{0};

std::mutex g_warnings_mutex;
std::vector<std::string> g_warnings;

void record_warning(const char* msg) {
  std::lock_guard lock(g_warnings_mutex);
  g_warnings.emplace_back(msg);
}

// MuJoCo's default error handler exits the process; ours throws so the caller can report it.
void throw_error(const char* msg) {
  throw std::runtime_error(std::string("MuJoCo error: ") + msg);
}

void install_hooks() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = record_warning;
    mju_user_error = throw_error;
  });
}

struct VfsDeleter {
  void operator()(mjVFS* v) const {
    mj_deleteVFS(v);
    delete v;
  }
};

}  // namespace

const SceneFiles& World::files() const {
  if (!files_) files_ = build_scene_files(spec_);
  return *files_;
}

std::vector<std::string> take_mujoco_warnings() {
  std::lock_guard lock(g_warnings_mutex);
  std::vector<std::string> out;
  out.swap(g_warnings);
  return out;
}

mjModel* load_scene_model(const SceneFiles& files, const std::string& models_dir) {
  install_hooks();
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  for (const auto& [name, bytes] : files) {
    if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(bytes.size())) != 0) {
      throw std::runtime_error("cannot add " + name + " to MuJoCo's virtual file system");
    }
    const int i = mj_findFileVFS(vfs.get(), name.c_str());
    std::memcpy(vfs->filedata[i], bytes.data(), bytes.size());
  }
  char error[1024] = "";
  mjModel* model = mj_loadXML(kSceneFile, vfs.get(), error, sizeof(error));
  if (model == nullptr) {
    throw std::runtime_error("cannot load the scene (models dir " + resolve_models_dir(models_dir) +
                             "): " + error);
  }
  return model;
}

std::uint64_t World::next_revision() {
  return ++g_revisions;
}

World::World(const SceneSpec& spec) : spec_(spec), files_(build_scene_files(spec)) {
  model_ = load_scene_model(*files_, spec.models_dir);
  if (const int light = mj_name2id(model_, mjOBJ_LIGHT, "key"); light >= 0) {
    model_appearance_.light_dir.assign(model_->light_dir + 3 * light,
                                       model_->light_dir + 3 * light + 3);
    model_appearance_.light_diffuse.assign(model_->light_diffuse + 3 * light,
                                           model_->light_diffuse + 3 * light + 3);
  }
  if (const int tag = mj_name2id(model_, mjOBJ_GEOM, "tool_tag"); tag >= 0) {
    model_appearance_.tag_size.assign(model_->geom_size + 3 * tag, model_->geom_size + 3 * tag + 3);
    model_appearance_.tag_rbound = model_->geom_rbound[tag];
  }
  apply_appearance();
  nominal_cam_pos_.assign(model_->cam_pos, model_->cam_pos + 3 * model_->ncam);
  nominal_cam_quat_.assign(model_->cam_quat, model_->cam_quat + 4 * model_->ncam);
  data_ = mj_makeData(model_);
  mj_forward(model_, data_);
  revision_ = texture_revision_ = next_revision();
}

// What MJCF cannot say from scene.xml about things models/sm7.xml defines: the floor's material,
// the key light and the tool tag's size, set in the compiled model (only when the spec asks).
void World::apply_appearance() {
  const Appearance& a = spec_.appearance;
  if (!a.floor_texture_png.empty()) {
    const int floor = mj_name2id(model_, mjOBJ_GEOM, "floor");
    const int material = mj_name2id(model_, mjOBJ_MATERIAL, kFloorTexture);
    if (floor < 0 || material < 0) throw std::runtime_error("the scene has no floor to texture");
    model_->geom_matid[floor] = material;
    for (int i = 0; i < 4; ++i) model_->geom_rgba[4 * floor + i] = 1.0f;  // the texture's colours
  }
  if (a.key_light) {
    const int light = mj_name2id(model_, mjOBJ_LIGHT, "key");
    if (light < 0) throw std::runtime_error("the robot model has no light 'key'");
    const Eigen::Vector3d dir = a.key_light->direction.normalized();
    for (int i = 0; i < 3; ++i) {
      model_->light_dir[3 * light + i] = dir[i];
      model_->light_diffuse[3 * light + i] = static_cast<float>(a.key_light->diffuse);
    }
  }
  if (a.tag_scale != 1.0) {
    const int tag = mj_name2id(model_, mjOBJ_GEOM, "tool_tag");
    if (tag < 0) throw std::runtime_error("the robot model has no geom 'tool_tag'");
    model_->geom_size[3 * tag] *= a.tag_scale;  // the face's half-sides; the thickness stays
    model_->geom_size[3 * tag + 1] *= a.tag_scale;
    model_->geom_rbound[tag] =
        std::sqrt(model_->geom_size[3 * tag] * model_->geom_size[3 * tag] +
                  model_->geom_size[3 * tag + 1] * model_->geom_size[3 * tag + 1] +
                  model_->geom_size[3 * tag + 2] * model_->geom_size[3 * tag + 2]);
  }
}

World::~World() {
  if (data_ != nullptr) mj_deleteData(data_);
  if (model_ != nullptr) mj_deleteModel(model_);
}

namespace {
int find_id(const mjModel* m, mjtObj type, const std::string& name, const char* what) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0)
    throw std::out_of_range(std::string("the scene has no ") + what + " named '" + name + "'");
  return id;
}
}  // namespace

int World::body_id(const std::string& name) const {
  return find_id(model_, mjOBJ_BODY, name, "body");
}
int World::geom_id(const std::string& name) const {
  return find_id(model_, mjOBJ_GEOM, name, "geom");
}

int World::mocap_index(const std::string& body) const {
  const int index = model_->body_mocapid[body_id(body)];
  if (index < 0) throw std::invalid_argument("body '" + body + "' is not a mocap body");
  return index;
}

void World::place_mocap(const std::string& body, const Eigen::Vector3d& p_W_mm,
                        const Eigen::Matrix3d& R_WB) {
  const int i = mocap_index(body);
  const Eigen::Vector3d p_m = mm_to_m(p_W_mm);
  const Eigen::Quaterniond q(R_WB);
  for (int k = 0; k < 3; ++k) data_->mocap_pos[3 * i + k] = p_m[k];
  data_->mocap_quat[4 * i + 0] = q.w();
  data_->mocap_quat[4 * i + 1] = q.x();
  data_->mocap_quat[4 * i + 2] = q.y();
  data_->mocap_quat[4 * i + 3] = q.z();
}

void World::park_mocap(const std::string& body) {
  place_mocap(body, Eigen::Vector3d(0.0, 0.0, kParkedZMm));
}

void World::forward() {
  mj_forward(model_, data_);
}

void World::reset() {
  std::copy(nominal_cam_pos_.begin(), nominal_cam_pos_.end(), model_->cam_pos);
  std::copy(nominal_cam_quat_.begin(), nominal_cam_quat_.end(), model_->cam_quat);
  mj_resetData(model_, data_);
  mj_forward(model_, data_);
}

int World::world_camera(int camera) const {
  if (camera < 0 || camera >= model_->ncam) {
    throw std::out_of_range("the scene has no camera " + std::to_string(camera));
  }
  if (model_->cam_bodyid[camera] != 0 || model_->cam_mode[camera] != mjCAMLIGHT_FIXED) {
    throw std::logic_error("camera " + std::to_string(camera) + " is not fixed in the world");
  }
  return camera;
}

// MuJoCo's camera axes in world are C's (x, -y, -z) (sim/camera_geometry.hpp); a camera on the
// world body has its model pose in world coordinates.
void World::set_camera_pose(int camera, const CameraPose& pose) {
  const int c = world_camera(camera);
  Eigen::Matrix3d R_W_mj = pose.R_CW.transpose();
  R_W_mj.col(1) *= -1.0;
  R_W_mj.col(2) *= -1.0;
  const Eigen::Quaterniond q(R_W_mj);
  const Eigen::Vector3d p_m = mm_to_m(pose.p_WC_mm);
  for (int k = 0; k < 3; ++k) model_->cam_pos[3 * c + k] = p_m[k];
  model_->cam_quat[4 * c + 0] = q.w();
  model_->cam_quat[4 * c + 1] = q.x();
  model_->cam_quat[4 * c + 2] = q.y();
  model_->cam_quat[4 * c + 3] = q.z();
}

void World::restore_camera_pose(int camera) {
  const int c = world_camera(camera);
  std::copy_n(nominal_cam_pos_.begin() + 3 * c, 3, model_->cam_pos + 3 * c);
  std::copy_n(nominal_cam_quat_.begin() + 4 * c, 4, model_->cam_quat + 4 * c);
}

CameraPose World::nominal_camera_pose(int camera) const {
  const int c = world_camera(camera);
  const Eigen::Quaterniond q(nominal_cam_quat_[4 * c], nominal_cam_quat_[4 * c + 1],
                             nominal_cam_quat_[4 * c + 2], nominal_cam_quat_[4 * c + 3]);
  Eigen::Matrix3d R_WC = q.normalized().toRotationMatrix();
  R_WC.col(1) *= -1.0;
  R_WC.col(2) *= -1.0;
  CameraPose pose;
  pose.R_CW = R_WC.transpose();
  pose.p_WC_mm = m_to_mm(Eigen::Vector3d(nominal_cam_pos_[3 * c], nominal_cam_pos_[3 * c + 1],
                                         nominal_cam_pos_[3 * c + 2]));
  return pose;
}

World::State World::save_state() const {
  mjData* copy = mj_makeData(model_);
  if (!copy) throw std::runtime_error("MuJoCo could not allocate a copy of the world's data");
  mj_copyData(copy, model_, data_);
  State state;
  state.data = std::shared_ptr<const mjData>(
      copy, [](const mjData* d) { mj_deleteData(const_cast<mjData*>(d)); });
  state.cam_pos.assign(model_->cam_pos, model_->cam_pos + 3 * model_->ncam);
  state.cam_quat.assign(model_->cam_quat, model_->cam_quat + 4 * model_->ncam);
  return state;
}

void World::restore_state(const State& state) {
  std::copy(state.cam_pos.begin(), state.cam_pos.end(), model_->cam_pos);
  std::copy(state.cam_quat.begin(), state.cam_quat.end(), model_->cam_quat);
  mj_copyData(data_, model_, state.data.get());
}

Eigen::Vector3d World::tool_point_mm() const {
  const int site = mj_name2id(model_, mjOBJ_SITE, "P");
  if (site < 0) throw std::runtime_error("the robot model has no site 'P'");
  return m_to_mm(Eigen::Vector3d(data_->site_xpos[3 * site], data_->site_xpos[3 * site + 1],
                                 data_->site_xpos[3 * site + 2]));
}

}  // namespace sm7::sim
