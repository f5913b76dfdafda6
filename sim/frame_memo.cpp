#include "sim/frame_memo.hpp"

#include <cstring>
#include <type_traits>

namespace sm7::sim {
namespace {

// Appends values byte for byte (named fields only: a struct's padding holds no value).
class KeyWriter {
 public:
  explicit KeyWriter(std::string& out) : out_(out) {}
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_arithmetic_v<T>);
    char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    out_.append(bytes, sizeof(T));
  }
  template <typename T, std::size_t N>
  void put(const T (&a)[N]) {
    for (const T& v : a) put(v);
  }
  template <typename T>
  void put_n(const T* a, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) put(a[i]);
  }

 private:
  std::string& out_;
};

void put_geom(KeyWriter& w, const mjvGeom& g) {
  w.put(g.type), w.put(g.dataid), w.put(g.objtype), w.put(g.objid), w.put(g.category);
  w.put(g.texid), w.put(g.texuniform), w.put(g.texcoord), w.put(g.segid);
  w.put(g.texrepeat), w.put(g.size), w.put(g.pos), w.put(g.mat), w.put(g.rgba);
  w.put(g.emission), w.put(g.specular), w.put(g.shininess), w.put(g.reflectance);
  // The label is a C string: its characters up to the terminator.
  const std::size_t n = strnlen(g.label, sizeof(g.label));
  w.put(n), w.put_n(g.label, n);
  w.put(g.modelrbound);
  // Not camdist and transparent: mjr_render itself sets them, from the values above (the alpha, the
  // position and the bound against the camera's position) before it reads them, and leaves them
  // behind in the scene, so they hold what the previous draw computed.
}

void put_light(KeyWriter& w, const mjvLight& l) {
  w.put(l.pos), w.put(l.dir), w.put(l.attenuation), w.put(l.cutoff), w.put(l.exponent);
  w.put(l.ambient), w.put(l.diffuse), w.put(l.specular);
  w.put(l.headlight), w.put(l.directional), w.put(l.castshadow);
}

void put_camera(KeyWriter& w, const mjvGLCamera& c) {
  w.put(c.pos), w.put(c.forward), w.put(c.up);
  w.put(c.frustum_center), w.put(c.frustum_bottom), w.put(c.frustum_top);
  w.put(c.frustum_near), w.put(c.frustum_far);
}

void put_plan(KeyWriter& w, const PlanInputs& p) {
  w.put(p.width_px), w.put(p.height_px), w.put(p.fovy_deg);
  const bool calibrated = p.intrinsics.has_value();
  w.put(calibrated);
  if (calibrated) {
    const Intrinsics& K = *p.intrinsics;
    w.put(K.fx_px), w.put(K.fy_px), w.put(K.cx_px), w.put(K.cy_px);
  }
  const Distortion& d = p.distortion;
  w.put(d.k1), w.put(d.k2), w.put(d.p1), w.put(d.p2), w.put(d.k3);
  w.put(static_cast<int>(p.image));
}

}  // namespace

std::string FrameMemo::key(int camera, const PlanInputs& plan, const mjvScene& s) {
  std::string out;
  out.reserve(128 + static_cast<std::size_t>(s.ngeom) * sizeof(mjvGeom));
  KeyWriter w(out);
  w.put(camera);
  put_plan(w, plan);
  w.put(s.ngeom);
  for (int i = 0; i < s.ngeom; ++i) put_geom(w, s.geoms[i]);
  w.put(s.nskin);
  for (int i = 0; i < s.nskin; ++i) {
    w.put(s.skinfacenum[i]), w.put(s.skinvertadr[i]), w.put(s.skinvertnum[i]);
    const std::size_t first = 3 * static_cast<std::size_t>(s.skinvertadr[i]);
    const std::size_t count = 3 * static_cast<std::size_t>(s.skinvertnum[i]);
    w.put_n(s.skinvert + first, count), w.put_n(s.skinnormal + first, count);
  }
  w.put(s.nlight);
  for (int i = 0; i < s.nlight; ++i) put_light(w, s.lights[i]);
  put_camera(w, s.camera[0]), put_camera(w, s.camera[1]);
  w.put(s.enabletransform), w.put(s.translate), w.put(s.rotate), w.put(s.scale);
  w.put(s.stereo), w.put(s.flags), w.put(s.framewidth), w.put(s.framergb);
  return out;
}

}  // namespace sm7::sim
