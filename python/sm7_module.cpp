// The extension sm7._sm7 of the Python package sm7 (docs/python.md; python/sm7/__init__.py
// re-exports it): scenarios, the simulated cell (moves through physics, renders, ground truth,
// segmentation), tag detection, the camera fit (3)-(5) and whole trials, over the same libraries as
// sm7sim, so a trial gives the same numbers here as `sm7sim run`.
//
// Bad input raises a Python exception and never ends the interpreter: a UserError (a scenario file,
// a joint set) is a ValueError with the message sm7sim prints; wrong array shapes, non-finite
// numbers and unknown cameras are ValueError, an index out of range IndexError.
#include <csignal>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/infra/errors.hpp"
#include "app/infra/json_util.hpp"
#include "app/infra/provenance.hpp"
#include "app/infra/staged_output.hpp"
#include "app/infra/version.hpp"
#include "app/report/compare_report.hpp"
#include "app/report/figures.hpp"
#include "app/report/ground_truth_json.hpp"
#include "app/report/report.hpp"
#include "app/report/run_frames.hpp"
#include "app/rig/sim_setup.hpp"
#include "app/rig/trial.hpp"
#include "app/rig/trial_pool.hpp"
#include "app/rig/trial_wire.hpp"
#include "app/scenario/joint_fields.hpp"
#include "app/scenario/paper_conditions.hpp"
#include "app/scenario/scenario.hpp"
#include "controller/estimation_method.hpp"
#include "controller/method_registry.hpp"
#include "controller/orthographic_method.hpp"
#include "core/data_dir.hpp"
#include "core/gray_image.hpp"
#include "sim/camera_geometry.hpp"
#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "sim/scene_spec.hpp"
#include "sim/world.hpp"
#include "vision/parameter_estimator.hpp"
#include "vision/tag_detector.hpp"

namespace py = pybind11;

namespace sm7::python {
namespace {

using app::Json;
using app::UserError;

// The trials a run may ask for, as `sm7sim run --trials` accepts them.
constexpr int kMaxTrials = 100000;

// A JSON value of the project's files as the object json.loads makes of its text: the same numbers
// to the bit (nlohmann writes every double so that it reads back exactly).
py::object to_python(const Json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// A Python number, bool or dict of them as JSON (for joint sets); anything else is a ValueError.
Json to_json(const py::handle& h, const std::string& where) {
  if (py::isinstance<py::bool_>(h)) return Json(h.cast<bool>());
  if (py::isinstance<py::int_>(h) || py::isinstance<py::float_>(h)) return Json(h.cast<double>());
  if (py::isinstance<py::dict>(h)) {
    Json j = Json::object();
    for (const auto& [key, value] : h.cast<py::dict>()) {
      if (!py::isinstance<py::str>(key)) throw py::value_error(where + ": keys must be strings");
      const std::string k = key.cast<std::string>();
      j[k] = to_json(value, where + "." + k);
    }
    return j;
  }
  // numpy scalars and other numbers: anything float() accepts.
  if (py::hasattr(h, "__float__"))
    return Json(py::float_(py::reinterpret_borrow<py::object>(h)).cast<double>());
  throw py::value_error(where + ": expected a number or a dict, got " +
                        py::repr(h).cast<std::string>());
}

// An image (or any buffer) that Python owns through a capsule: no copy.
template <typename T>
py::array_t<T> owning_array(std::vector<T>&& values, int height, int width) {
  auto owned = std::make_unique<std::vector<T>>(std::move(values));
  T* data = owned->data();
  py::capsule owner(owned.get(), [](void* p) { delete static_cast<std::vector<T>*>(p); });
  owned.release();
  return py::array_t<T>(
      {static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width)},
      {static_cast<py::ssize_t>(width * sizeof(T)), static_cast<py::ssize_t>(sizeof(T))}, data,
      owner);
}

py::array_t<double> vector_array(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) a.mutable_at(i) = v[i];
  return a;
}

std::string shape_of(const py::array& a) {
  std::string shape = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape(d));
  return shape + (a.ndim() == 1 ? ",)" : ")");
}

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

// An array of `ndim` dimensions (the second of size `cols` when 2) of finite numbers.
Doubles finite_doubles(const py::object& obj, int ndim, py::ssize_t cols, const std::string& what) {
  const Doubles a = Doubles::ensure(obj);  // NumPy's conversion; nothing on failure
  const std::string expected = ndim == 1 ? "a 1-D array of N numbers"
                                         : "an N x " + std::to_string(cols) + " array of numbers";
  if (!a) throw py::value_error(what + ": expected " + expected);
  if (a.ndim() != ndim || (ndim == 2 && a.shape(1) != cols))
    throw py::value_error(what + ": expected " + expected + ", got shape " + shape_of(a));
  const double* d = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(d[i])) {
      throw py::value_error(what + ": " + (ndim == 1 ? "entry " : "row ") +
                            std::to_string(ndim == 1 ? i : i / cols) + " is not finite");
    }
  }
  return a;
}

GrayImage gray_image(const py::object& obj) {
  if (!py::isinstance<py::array>(obj))
    throw py::value_error("image: expected a NumPy array of uint8, H x W");
  const auto a = py::reinterpret_borrow<py::array>(obj);
  if (a.dtype().kind() != 'u' || a.dtype().itemsize() != 1)
    throw py::value_error("image: expected dtype uint8, got " +
                          py::str(a.dtype()).cast<std::string>());
  if (a.ndim() != 2 || a.shape(0) < 1 || a.shape(1) < 1)
    throw py::value_error("image: expected a 2-D array H x W (one grey channel)");
  const auto c = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(a);
  GrayImage image(static_cast<int>(c.shape(1)), static_cast<int>(c.shape(0)));
  std::copy(c.data(), c.data() + c.size(), image.pixels.begin());
  return image;
}

// A scenario, loaded strictly (a bad file raises ValueError naming the file, key and line).
struct Scenario {
  app::Scenario s;
};

Scenario load(const std::filesystem::path& path) {
  return Scenario{app::load_scenario(path.string())};
}

std::string text(const py::handle& h) {
  return py::str(h).cast<std::string>();
}

// Whether h is a Python integer: an int or anything with __index__ (NumPy's), not a bool.
bool is_integer(const py::handle& h) {
  return !PyBool_Check(h.ptr()) && PyIndex_Check(h.ptr());
}

// A Python integer as a long long, or nullopt beyond one (outside every range here); anything but
// an integer is a TypeError, as pybind11's own conversion says.
std::optional<long long> whole_number(const py::handle& h, const std::string& what) {
  if (!is_integer(h))
    throw py::type_error(what + ": expected an integer, got " + py::repr(h).cast<std::string>());
  const auto i = py::reinterpret_steal<py::object>(PyNumber_Index(h.ptr()));
  if (!i) throw py::error_already_set();
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (overflow != 0) return std::nullopt;
  return v;
}

// The index h in [0, n), or nullopt outside it: however far (beyond a C++ int too), an index out of
// range is an IndexError at the call, never pybind11's TypeError or an overflow's RuntimeError.
std::optional<int> index_in(const py::handle& h, long long n, const std::string& what) {
  const std::optional<long long> i = whole_number(h, what);
  if (!i || *i < 0 || *i >= n) return std::nullopt;
  return static_cast<int>(*i);
}

int trial_index(const py::handle& trial) {
  const std::optional<int> t = index_in(trial, kMaxTrials, "trial");
  if (!t)
    throw py::index_error("trial: expected 0.." + std::to_string(kMaxTrials - 1) + ", got " +
                          text(trial));
  return *t;
}

// `sm7sim run`'s trials, in this process (jobs 1: the path every --jobs gives the same numbers as).
std::vector<app::TrialResult> run_trials(const app::Scenario& scenario, int first, int count) {
  std::vector<app::TrialTask> tasks;
  for (int t = first; t < first + count; ++t) tasks.push_back({0, t});
  return app::run_trial_tasks({scenario}, tasks, 1);
}

app::Scenario with_seed(app::Scenario s, const std::optional<std::uint64_t>& seed) {
  // The one seed range of files and --seed (app/scenario/scenario.hpp).
  if (seed) s.seed = app::parse_seed("seed", std::to_string(*seed));
  return s;
}

// The simulated cell of a scenario: the MuJoCo world, its renderer and the robot's servos.
class Cell {
 public:
  explicit Cell(const Scenario& scenario)
      : scenario_(scenario.s), cell_(scenario_), robot_(new sim::SimRobot(cell_.world())) {}

  const app::Scenario& scenario() const { return scenario_; }
  sim::World& world() { return cell_.world(); }

  std::vector<std::string> cameras() {
    std::vector<std::string> names;
    for (int c = 0; c < world().camera_count(); ++c)
      names.push_back(sim::camera_geometry(world(), c).name);
    return names;
  }

  // A camera given by name or by index.
  int camera(const py::object& which) {
    const int n = world().camera_count();
    if (py::isinstance<py::str>(which)) {
      const std::string name = which.cast<std::string>();
      const auto names = cameras();
      for (int c = 0; c < n; ++c)
        if (names[c] == name) return c;
      std::string known;
      for (const auto& k : names) known += (known.empty() ? "" : ", ") + k;
      throw py::value_error("camera: no camera named '" + name + "' (the scenario has " + known +
                            ")");
    }
    if (is_integer(which)) {
      const std::optional<int> c = index_in(which, n, "camera");
      if (!c)
        throw py::index_error("camera: index " + text(which) + " out of range 0.." +
                              std::to_string(n - 1));
      return *c;
    }
    throw py::value_error("camera: expected a camera's name or index, got " +
                          py::repr(which).cast<std::string>());
  }

  py::object move(const controller::JointSet& q) {
    last_ = robot_->move_to(app::to_sim(q));
    world().forward();
    return to_python(app::joints_json(app::from_sim(last_->encoders)));
  }

  py::object move_to(const py::object& joints) {
    if (!py::isinstance<py::dict>(joints))
      throw py::value_error(
          "joints: expected a joint set {theta1_deg, theta2_deg, d3_mm, theta4_deg} (a dict, "
          "degrees and mm), got " +
          py::repr(joints).cast<std::string>());
    return move(app::joints_from_json(to_json(joints, "joints"), "joints"));
  }

  py::object move_to_step(const py::object& step) {
    const auto n = static_cast<long long>(scenario_.trajectory.size());
    const std::optional<int> s = index_in(step, n, "step");
    if (!s)
      throw py::index_error("step: expected a step of the trajectory, 0.." + std::to_string(n - 1) +
                            ", got " + text(step));
    return move(scenario_.trajectory[*s]);
  }

  void reset() {
    world().reset();
    robot_.reset(new sim::SimRobot(world()));
    last_.reset();
  }

  bool settled() const { return last_ && last_->settled; }
  double settle_time_s() const { return last_ ? last_->sim_time_s : 0.0; }

  py::array_t<std::uint8_t> render(const py::object& which) {
    const int c = camera(which);
    GrayImage image = cell_.renderer().render(c);
    return owning_array(std::move(image.pixels), image.height, image.width);
  }

  py::array_t<int> segmentation(const py::object& which) {
    const int c = camera(which);
    const sim::CameraGeometry g = sim::camera_geometry(world(), c);
    return owning_array(cell_.renderer().render_geom_ids(c), g.height_px, g.width_px);
  }

  py::object ground_truth(const py::object& which) {
    const int c = camera(which);
    return to_python(
        app::frame_camera_json(world(), c, sim::camera_geometry(world(), c).name + ".png"));
  }

  int geom_id(const std::string& name) {
    const int id = mj_name2id(world().model(), mjOBJ_GEOM, name.c_str());
    if (id < 0) throw py::value_error("geom: the scene has no geom named '" + name + "'");
    return id;
  }

  py::object geom_name(const py::object& geom) {
    const std::optional<int> id = index_in(geom, world().model()->ngeom, "geom");
    if (!id)
      throw py::index_error("geom: id " + text(geom) + " out of range 0.." +
                            std::to_string(world().model()->ngeom - 1));
    const char* name = mj_id2name(world().model(), mjOBJ_GEOM, *id);
    return name ? py::object(py::str(name)) : py::object(py::none());
  }

  py::array_t<double> tool_point_mm() { return vector_array(world().tool_point_mm()); }

 private:
  app::Scenario scenario_;  // before cell_, which keeps a reference to it
  app::Cell cell_;
  std::unique_ptr<sim::SimRobot> robot_;
  std::optional<sim::MoveResult> last_;
};

py::list detect_tags(const py::object& image, std::optional<int> expected_id) {
  vision::TagDetectorOptions options;
  options.expected_id = expected_id;
  vision::TagDetector detector(options);
  py::list out;
  for (const vision::Detection& d : detector.detect(gray_image(image))) {
    py::dict t;
    t["id"] = d.id;
    t["centre_px"] = vector_array(d.centre);
    py::list corners;
    for (const auto& c : d.corners) corners.append(vector_array(c));
    t["corners_px"] = corners;
    t["decision_margin"] = d.decision_margin;
    t["hamming"] = d.hamming;
    out.append(t);
  }
  return out;
}

py::dict fit_camera(const py::object& F_mm, const py::object& pixels, const py::object& weights) {
  const Doubles F = finite_doubles(F_mm, 2, 3, "F_mm");
  const Doubles px = finite_doubles(pixels, 2, 2, "pixels");
  const py::ssize_t n = F.shape(0);
  if (px.shape(0) != n)
    throw py::value_error("pixels: expected " + std::to_string(n) + " rows (one per F_mm), got " +
                          std::to_string(px.shape(0)));
  std::vector<vision::Sample> samples(static_cast<std::size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) {
    samples[i].F_mm = {F.at(i, 0), F.at(i, 1), F.at(i, 2)};
    samples[i].pixel_px = {px.at(i, 0), px.at(i, 1)};
  }
  if (!weights.is_none()) {
    const Doubles w = finite_doubles(weights, 1, 0, "weights");
    if (w.shape(0) != n)
      throw py::value_error("weights: expected " + std::to_string(n) +
                            " weights (one per F_mm), got " + std::to_string(w.shape(0)));
    for (py::ssize_t i = 0; i < n; ++i) {
      if (w.at(i) < 0.0)
        throw py::value_error("weights: entry " + std::to_string(i) + " is negative");
      samples[i].weight = w.at(i);
    }
  }
  const vision::FitResult fit = vision::fit_camera(samples);
  // The fields of `sm7sim fit-camera`'s JSON object.
  py::dict r;
  r["C"] = fit.converged() ? py::object(vector_array(fit.C)) : py::object(py::none());
  r["rms_px"] = fit.converged() ? py::object(py::float_(fit.rms_px)) : py::object(py::none());
  r["iterations"] = fit.iterations;
  r["converged"] = fit.converged();
  r["status"] = vision::to_string(fit.status);
  r["samples_used"] = fit.samples_used;
  return r;
}

py::object run_trial(const Scenario& scenario, const py::object& trial,
                     std::optional<std::uint64_t> seed) {
  const int t = trial_index(trial);
  const app::Scenario s = with_seed(scenario.s, seed);
  std::vector<app::TrialResult> results;
  {
    py::gil_scoped_release released;
    results = run_trials(s, t, 1);
  }
  return to_python(app::trial_json(results.at(0)));
}

py::object run(const Scenario& scenario, const py::object& trials,
               std::optional<std::uint64_t> seed) {
  const std::optional<long long> n = whole_number(trials, "trials");
  if (!n || *n < 1 || *n > kMaxTrials)
    throw py::value_error("trials: expected 1.." + std::to_string(kMaxTrials) + ", got " +
                          text(trials));
  const app::Scenario s = with_seed(scenario.s, seed);
  std::vector<app::TrialResult> results;
  {
    py::gil_scoped_release released;
    results = run_trials(s, 0, static_cast<int>(*n));
  }
  return to_python(app::result_document(s, results));
}

// --- Methods written in Python (docs/python.md, "Methods"): a subclass of sm7.Method is added to
// the method registry (controller/method_registry.hpp) under its name with the source
// "python:module.QualName", and the loop drives it through PythonMethod, as any built-in method.

using controller::CameraKnowledge;
using controller::JointSet;

py::object joints_py(const JointSet& q) {
  return to_python(app::joints_json(q));
}

// A joint set from Python (an argument, a method's result), or UserError (ValueError) naming it.
JointSet joints_of(const py::handle& h, const std::string& where) {
  if (!py::isinstance<py::dict>(h))
    throw UserError(where +
                    ": expected a joint set {theta1_deg, theta2_deg, d3_mm, "
                    "theta4_deg} (a dict), got " +
                    py::repr(h).cast<std::string>());
  return app::joints_from_json(to_json(h, where), where);
}

py::object knowledge_py(const CameraKnowledge& k) {
  py::dict d;
  d["name"] = k.name;
  d["focal_px"] = k.focal_px ? py::object(py::float_(*k.focal_px)) : py::object(py::none());
  d["principal_px"] =
      k.principal_px ? py::object(vector_array(*k.principal_px)) : py::object(py::none());
  d["distance_mm"] =
      k.distance_mm ? py::object(py::float_(*k.distance_mm)) : py::object(py::none());
  if (k.timing) {
    py::dict t;
    t["exposure_ms"] = k.timing->exposure_ms;
    t["line_time_us"] = k.timing->line_time_us;
    t["latency_ms"] = k.timing->latency_ms;
    d["timing"] = t;
  } else {
    d["timing"] = py::none();
  }
  return d;
}

std::vector<controller::Observation> observations_of(const py::sequence& target_px) {
  std::vector<controller::Observation> out;
  for (const auto& t : target_px) {
    if (t.is_none()) {
      out.emplace_back();
      continue;
    }
    const Doubles a = finite_doubles(py::reinterpret_borrow<py::object>(t), 1, 0, "target_px");
    if (a.shape(0) != 2) throw py::value_error("target_px: expected 2 numbers (x, y) per camera");
    out.emplace_back(Eigen::Vector2d(a.at(0), a.at(1)));
  }
  return out;
}

// What a method is given besides its inputs: the loop's settings (controller/estimation_method.hpp)
// and what the scenario states the user knows of each camera, with the project's fit (4)-(5) and
// estimator (6)-(7) under those settings.
struct Context {
  controller::EstimationContext context;
  std::vector<CameraKnowledge> cameras;

  vision::FitResult fit_camera(const py::object& F_mm, const py::object& pixels,
                               const py::object& weights) const {
    const Doubles F = finite_doubles(F_mm, 2, 3, "F_mm");
    const Doubles px = finite_doubles(pixels, 2, 2, "pixel_px");
    const py::ssize_t n = F.shape(0);
    if (px.shape(0) != n)
      throw py::value_error("pixel_px: expected " + std::to_string(n) +
                            " rows (one per F_mm), got " + std::to_string(px.shape(0)));
    std::vector<vision::Sample> samples(static_cast<std::size_t>(n));
    for (py::ssize_t i = 0; i < n; ++i) {
      samples[i].F_mm = {F.at(i, 0), F.at(i, 1), F.at(i, 2)};
      samples[i].pixel_px = {px.at(i, 0), px.at(i, 1)};
    }
    if (!weights.is_none()) {
      const Doubles w = finite_doubles(weights, 1, 0, "weights");
      if (w.shape(0) != n)
        throw py::value_error("weights: expected " + std::to_string(n) + " weights, got " +
                              std::to_string(w.shape(0)));
      for (py::ssize_t i = 0; i < n; ++i) {
        if (w.at(i) < 0.0)
          throw py::value_error("weights: entry " + std::to_string(i) + " is negative");
        samples[i].weight = w.at(i);
      }
    }
    // Too few samples: the fit's own status, as the built-in methods leave such a camera.
    if (n < vision::kMinFitSamples) return vision::FitResult{};
    return vision::fit_camera(samples, context.fit);
  }

  controller::MethodEstimate estimate(std::vector<vision::FitResult> fits,
                                      const py::sequence& target_px,
                                      const py::object& initial) const {
    const std::vector<controller::Observation> target = observations_of(target_px);
    if (target.size() != fits.size())
      throw py::value_error("target_px: expected " + std::to_string(fits.size()) +
                            " entries (one per fit), got " + std::to_string(target.size()));
    const std::vector<std::vector<controller::MethodSample>> none(fits.size());
    const controller::MethodInput input{none, target, joints_of(initial, "initial")};
    return controller::estimate_from_fits(std::move(fits), input, context);
  }

  controller::JointEstimate estimate_joints(const py::sequence& models,
                                            const py::sequence& target_px,
                                            const py::object& initial) const {
    std::vector<std::optional<vision::CameraParams>> C;
    for (const auto& m : models) {
      if (m.is_none()) {
        C.emplace_back();
        continue;
      }
      const Doubles a = finite_doubles(py::reinterpret_borrow<py::object>(m), 1, 0, "models");
      if (a.shape(0) != 6) throw py::value_error("models: expected 6 numbers C1..C6 per camera");
      vision::CameraParams p;
      for (int i = 0; i < 6; ++i) p[i] = a.at(i);
      C.emplace_back(p);
    }
    const std::vector<controller::Observation> target = observations_of(target_px);
    if (target.size() != C.size())
      throw py::value_error("target_px: expected " + std::to_string(C.size()) +
                            " entries (one per model), got " + std::to_string(target.size()));
    return controller::estimate_joints(C, target, joints_of(initial, "initial"), context.estimator,
                                       context.geometry, context.limits);
  }
};

// The Python exception being handled as a C++ one: its type and message, after what was called.
std::runtime_error method_error(const std::string& where, const py::error_already_set& e) {
  std::string type = "Exception";
  if (e.type()) type = py::str(e.type().attr("__qualname__")).cast<std::string>();
  const std::string message = e.value() ? py::str(e.value()).cast<std::string>() : "";
  return std::runtime_error(where + ": " + type + (message.empty() ? "" : ": " + message));
}

// A method object of Python as the loop's EstimationMethod; every call holds the GIL. A Python
// exception becomes std::runtime_error("python:module.Class.estimate: ValueError: ...").
class PythonMethod final : public controller::EstimationMethod {
 public:
  PythonMethod(py::object method, std::vector<CameraKnowledge> cameras, std::string source)
      : method_(std::move(method)), cameras_(std::move(cameras)), source_(std::move(source)) {}
  ~PythonMethod() override {
    py::gil_scoped_acquire gil;
    method_ = py::object();
    context_ = py::object();
  }

  std::vector<JointSet> calibration_moves(const std::vector<JointSet>& plan,
                                          const controller::EstimationContext& context) override {
    py::gil_scoped_acquire gil;
    return guarded("calibration_moves", [&] {
      py::list steps;
      for (const JointSet& q : plan) steps.append(joints_py(q));
      const py::object r = method_.attr("calibration_moves")(steps, context_of(context));
      std::vector<JointSet> moves;
      if (r.is_none()) return moves;
      for (const auto& q : r.cast<py::sequence>())
        moves.push_back(joints_of(q, source_ + ".calibration_moves"));
      return moves;
    });
  }

  controller::MethodEstimate estimate(const controller::MethodInput& input,
                                      const controller::EstimationContext& context) override {
    py::gil_scoped_acquire gil;
    return guarded("estimate", [&] {
      py::list samples;
      for (const auto& camera : input.samples) {
        const auto n = static_cast<py::ssize_t>(camera.size());
        py::array_t<double> F({n, py::ssize_t{3}}), px({n, py::ssize_t{2}});
        py::array_t<int> index(n);
        py::array_t<double> frame_time(n), encoders_time(n);
        py::list kinds;
        const double none = std::numeric_limits<double>::quiet_NaN();  // a settled look's
        for (py::ssize_t i = 0; i < n; ++i) {
          const controller::MethodSample& m = camera[static_cast<std::size_t>(i)];
          for (int k = 0; k < 3; ++k) F.mutable_at(i, k) = m.F_mm[k];
          for (int k = 0; k < 2; ++k) px.mutable_at(i, k) = m.pixel_px[k];
          frame_time.mutable_at(i) = m.frame_time_s.value_or(none);
          encoders_time.mutable_at(i) = m.encoders_time_s.value_or(none);
          kinds.append(controller::to_string(m.look.kind));
          index.mutable_at(i) = m.look.index;
        }
        py::dict d;
        d["F_mm"] = F;
        d["pixel_px"] = px;
        d["look_kind"] = kinds;
        d["look_index"] = index;
        d["frame_time_s"] = frame_time;
        d["encoders_time_s"] = encoders_time;
        samples.append(d);
      }
      py::list target;
      for (const auto& t : input.target_px)
        target.append(t ? py::object(vector_array(*t)) : py::object(py::none()));
      const py::object r =
          method_.attr("estimate")(samples, target, joints_py(input.initial), context_of(context));
      if (!py::isinstance<controller::MethodEstimate>(r))
        throw std::runtime_error(source_ + ".estimate: expected an sm7.Estimate, got " +
                                 py::repr(r).cast<std::string>());
      return r.cast<controller::MethodEstimate>();
    });
  }

  std::optional<JointSet> refinement_move(const controller::MethodEstimate& estimate,
                                          const JointSet& last_command, int round,
                                          const controller::EstimationContext& context) override {
    py::gil_scoped_acquire gil;
    return guarded("refinement_move", [&]() -> std::optional<JointSet> {
      const py::object r = method_.attr("refinement_move")(estimate, joints_py(last_command), round,
                                                           context_of(context));
      if (r.is_none()) return std::nullopt;
      return joints_of(r, source_ + ".refinement_move");
    });
  }

 private:
  // The context as Python sees it, made at the first call (the loop's settings are fixed).
  py::object context_of(const controller::EstimationContext& context) {
    if (!context_) context_ = py::cast(Context{context, cameras_});
    return context_;
  }

  template <typename F>
  auto guarded(const char* call, F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const py::error_already_set& e) {
      // Ctrl-C in the method's call stops the run (KeyboardInterrupt, below), not only its trial.
      if (e.matches(PyExc_KeyboardInterrupt)) throw app::Interrupted(SIGINT);
      throw method_error(source_ + "." + call, e);
    } catch (const std::runtime_error&) {
      throw;
    } catch (const std::exception& e) {
      throw std::runtime_error(source_ + "." + call + ": " + e.what());
    }
  }

  py::object method_;
  py::object context_;
  std::vector<CameraKnowledge> cameras_;
  std::string source_;
};

// The object each registered Python method's trials copy (copy.deepcopy per trial, so nothing a
// trial does reaches the next and every trial is the same whichever worker runs it); replaced when
// the same class is given again. Never released: the registry outlives the interpreter.
struct PythonSlot {
  PyObject* object = nullptr;
};

std::map<std::string, std::shared_ptr<PythonSlot>>& python_slots() {
  static auto* slots = new std::map<std::string, std::shared_ptr<PythonSlot>>();
  return *slots;
}

std::string python_source(const py::handle& method) {
  const py::handle type = reinterpret_cast<PyObject*>(Py_TYPE(method.ptr()));
  return "python:" + text(type.attr("__module__")) + "." + text(type.attr("__qualname__"));
}

// Registers a method object (an sm7.Method) and returns its name.
std::string register_python_method(const py::handle& method) {
  const std::string source = python_source(method);
  const py::object name_attr = method.attr("name");
  const std::string name = text(name_attr);
  bool valid = !name.empty();
  for (const char c : name)
    valid = valid && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!valid)
    throw py::value_error("methods: " + source + ": name '" + name +
                          "' must be letters, digits and _ (it is used as --methods names are)");
  if (const controller::MethodSpec* known = controller::find_method(name)) {
    if (known->source != source)
      throw py::value_error("methods: " + source + " is named '" + name + "', the name of " +
                            known->source +
                            "'s method; give the class (or the object) another `name`");
    PythonSlot& slot = *python_slots().at(name);
    Py_XDECREF(slot.object);
    slot.object = method.ptr();
    Py_INCREF(slot.object);
    return name;
  }
  auto slot = std::make_shared<PythonSlot>();
  slot->object = method.ptr();
  Py_INCREF(slot->object);
  controller::MethodSpec spec;
  spec.name = name;
  const py::object doc = method.attr("__doc__");
  spec.summary = doc.is_none() ? "a method written in Python" : text(doc);
  spec.summary = spec.summary.substr(0, spec.summary.find('\n'));
  spec.make = [slot, source](const controller::MethodValues&,
                             const std::vector<CameraKnowledge>& cameras)
      -> std::unique_ptr<controller::EstimationMethod> {
    py::gil_scoped_acquire gil;
    py::object copy;
    try {
      copy = py::module_::import("copy").attr("deepcopy")(py::handle(slot->object));
    } catch (const py::error_already_set& e) {
      throw method_error(source + " (copied for the trial)", e);
    }
    return std::make_unique<PythonMethod>(std::move(copy), cameras, source);
  };
  spec.source = source;
  try {
    controller::add_methods({std::move(spec)});
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("methods: ") + e.what());
  }
  python_slots()[name] = slot;
  return name;
}

// A Scenario, a path, or (with allow_paper) "paper": the paper's default scenario.
app::Scenario scenario_of(const py::object& s, bool allow_paper, bool& paper) {
  paper = false;
  if (py::isinstance<Scenario>(s)) return s.cast<const Scenario&>().s;
  if (allow_paper && py::isinstance<py::str>(s) && s.cast<std::string>() == "paper") {
    paper = true;
    return app::load_scenario(app::default_paper_scenario());
  }
  return app::load_scenario(s.cast<std::filesystem::path>().string());
}

// The trials of sm7.run and sm7.compare: the conditions (compare_conditions), the methods, and the
// tasks (condition, trial) in the order `sm7sim compare` runs them. run(indices) runs some of the
// tasks in this process (python/sm7/__init__.py hands them to worker processes for jobs > 1), and
// finish_* writes and returns what the command would from every task's wire lines.
class Plan {
 public:
  Plan(const py::object& scenario, bool allow_paper, const py::sequence& methods,
       const py::object& trials, std::optional<std::uint64_t> seed) {
    const std::optional<long long> n = whole_number(trials, "trials");
    if (!n || *n < 1 || *n > kMaxTrials)
      throw py::value_error("trials: expected 1.." + std::to_string(kMaxTrials) + ", got " +
                            text(trials));
    base_ = with_seed(scenario_of(scenario, allow_paper, paper_), seed);
    const py::object method_class = py::module_::import("sm7").attr("Method");
    for (const auto& m : methods) {
      std::string item;
      if (py::isinstance(m, method_class)) {
        item = register_python_method(m);
      } else if (py::isinstance<py::str>(m)) {
        item = m.cast<std::string>();
      } else {
        throw py::type_error(
            "methods: expected a method's name (\"refine:rounds=2\") or an "
            "sm7.Method, got " +
            py::repr(m).cast<std::string>());
      }
      methods_.push_back(app::parse_method_option("methods", item, base_));
      for (std::size_t j = 0; j + 1 < methods_.size(); ++j)
        if (methods_[j].text() == methods_.back().text())
          throw py::value_error("methods: " + methods_.back().text() + " is given twice");
    }
    if (methods_.empty()) methods_.push_back(base_.method);
    in_.trials = static_cast<int>(*n);
    for (const auto& m : methods_) in_.methods.push_back(m.text());
    scenarios_ = app::compare_conditions(base_, paper_, in_);
    for (int s = 0; s < static_cast<int>(scenarios_.size()); ++s)
      for (int t = 0; t < in_.trials; ++t) tasks_.push_back({s, t});
  }

  int tasks() const { return static_cast<int>(tasks_.size()); }

  // Claims DIR for `command` before any trial runs, as the command does.
  void claim(const std::filesystem::path& out, const std::string& command, bool force) const {
    app::claim_output_dir(out, command, force,
                          {paper_ ? app::default_paper_scenario() : base_.file});
  }

  // Per task index: the methods' results as exact wire lines (app/rig/trial_wire.hpp).
  std::vector<std::vector<std::string>> run(const std::vector<int>& indices) {
    for (const int i : indices)
      if (i < 0 || i >= tasks()) throw py::index_error("task " + std::to_string(i));
    std::vector<std::vector<std::string>> out;
    py::gil_scoped_release released;
    for (const int i : indices) {
      const app::TrialTask& t = tasks_[static_cast<std::size_t>(i)];
      if (t.scenario != cell_scenario_) {
        app::cell_for(cell_, scenarios_[static_cast<std::size_t>(t.scenario)]);
        cell_scenario_ = t.scenario;
      }
      std::vector<std::string> lines;
      for (const app::TrialResult& r : app::run_trial_methods(*cell_, t.trial, methods_))
        lines.push_back(app::to_wire(r));
      out.push_back(std::move(lines));
      // Ctrl-C between trials: KeyboardInterrupt, as Python's own loops give it
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
    return out;
  }

  // compare.json's document with, under "per_trial", every trial as result.json holds one:
  // per_trial[condition][trial][method]; with out, the folder `sm7sim compare -o` writes.
  py::object finish_compare(const std::vector<std::vector<std::string>>& wires,
                            const std::optional<std::filesystem::path>& out,
                            const std::string& figures) {
    app::CompareInput in = in_;
    in.results.assign(scenarios_.size(), {});
    for (std::size_t i = 0; i < tasks_.size(); ++i) {
      std::vector<app::TrialResult> results;
      for (const auto& line : wires.at(i)) results.push_back(app::from_wire(line));
      in.results[static_cast<std::size_t>(tasks_[i].scenario)].push_back(std::move(results));
    }
    app::CompareReport report;
    if (out) {
      app::add_provenance_seed("scenario", base_.seed);
      report = app::write_compare_folder(out->string(), in, app::parse_figure_formats(figures));
    } else {
      report = app::compare_report(in);
    }
    Json doc = report.document;
    Json per = Json::array();
    for (const auto& condition : in.results) {
      Json c = Json::array();
      for (const auto& trial : condition) {
        Json t = Json::array();
        for (const auto& r : trial) t.push_back(app::trial_json(r));
        c.push_back(t);
      }
      per.push_back(c);
    }
    doc["per_trial"] = per;
    return to_python(doc);
  }

  // result.json's document of the one method; with out, the folder `sm7sim run -o` writes.
  py::object finish_run(const std::vector<std::vector<std::string>>& wires,
                        const std::optional<std::filesystem::path>& out,
                        const std::string& figures) {
    app::Scenario s = base_;
    s.method = methods_.at(0);
    std::vector<app::TrialResult> trials;
    for (const auto& lines : wires) trials.push_back(app::from_wire(lines.at(0)));
    if (out) {
      app::add_provenance_seed("scenario", s.seed);
      app::write_run_folder(out->string(), s, trials, false, app::parse_figure_formats(figures));
    }
    return to_python(app::result_document(s, trials));
  }

 private:
  app::Scenario base_;
  bool paper_ = false;
  std::vector<controller::MethodChoice> methods_;
  app::CompareInput in_;
  std::vector<app::Scenario> scenarios_;
  std::vector<app::TrialTask> tasks_;
  std::unique_ptr<app::Cell> cell_;
  int cell_scenario_ = -1;
};

py::object fit_py(const vision::FitResult& f) {
  return f.converged() ? py::object(vector_array(f.C)) : py::object(py::none());
}

}  // namespace
}  // namespace sm7::python

PYBIND11_MODULE(_sm7, m) {
  using namespace sm7::python;
  namespace app = sm7::app;
  m.doc() =
      "The SM7 vision-control testbed: scenarios, the simulated cell, tag detection, the camera "
      "fit and whole trials (docs/python.md).";
  m.attr("__version__") = app::kVersion;
  m.attr("TOOL_TAG_ID") = sm7::sim::kToolTagId;
  m.attr("TARGET_TAG_ID") = sm7::sim::kTargetTagId;
  m.attr("PIXEL_CONVENTION") = sm7::kPixelConvention;
  m.attr("MAX_TRIALS") = kMaxTrials;
  // The file a build folder holds at its top, for sm7.dask.program() (python/sm7/dask.py).
  m.attr("_BUILD_TREE_MARKER") = sm7::kBuildTreeMarker;

  // Bad input: the message sm7sim prints after "sm7sim: " (file, key or line, what was expected);
  // an interrupt (Ctrl-C inside a method's call) as KeyboardInterrupt.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const app::UserError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const app::Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });

  m.def("data_dir", &sm7::data_dir,
        "The folder holding models/ and scenes/: $SM7_DATA_DIR, else the installed "
        "share/sm7sim beside the module, else a build tree's source tree.");

  py::class_<Scenario>(m, "Scenario", "A scenario file, loaded and validated (docs/scenarios.md).")
      .def(py::init(&load), py::arg("path"))
      .def_property_readonly("file", [](const Scenario& s) { return s.s.file; })
      .def_property_readonly("name", [](const Scenario& s) { return s.s.name; })
      .def_property_readonly("seed", [](const Scenario& s) { return s.s.seed; })
      .def_property_readonly("steps", [](const Scenario& s) { return s.s.trajectory.size(); })
      .def_property_readonly("cameras",
                             [](const Scenario& s) {
                               std::vector<std::string> names;
                               for (const auto& c : s.s.cameras) names.push_back(c.name);
                               return names;
                             })
      .def_property_readonly("target_mm",
                             [](const Scenario& s) { return vector_array(s.s.target_mm); })
      .def_property_readonly(
          "trajectory",
          [](const Scenario& s) {
            py::list steps;
            for (const auto& q : s.s.trajectory) steps.append(to_python(app::joints_json(q)));
            return steps;
          },
          "The commanded joint sets, spelled as in the files: theta1_deg, "
          "theta2_deg, d3_mm, theta4_deg.")
      .def("__repr__", [](const Scenario& s) {
        return "<sm7.Scenario '" + s.s.name + "' from " + s.s.file + ">";
      });
  m.def("load_scenario", &load, py::arg("path"),
        "Loads a scenario file; a bad one raises ValueError with sm7sim's message.");

  py::class_<Cell>(m, "Cell",
                   "The scenario's simulated cell: the SM7 in MuJoCo with its position servos and "
                   "encoders, the cameras rendered off-screen (OSMesa), the ground truth.")
      .def(py::init<const Scenario&>(), py::arg("scenario"))
      .def(py::init([](const std::filesystem::path& path) { return new Cell(load(path)); }),
           py::arg("scenario"))
      .def_property_readonly("cameras", &Cell::cameras)
      .def("move_to", &Cell::move_to, py::arg("joints"),
           "Drives the robot through physics to a joint set {theta1_deg, theta2_deg, d3_mm, "
           "theta4_deg} and returns the encoders after the move, spelled the same way.")
      .def("move_to_step", &Cell::move_to_step, py::arg("step"),
           "move_to of the scenario's trajectory step (as `sm7sim render --step`).")
      .def_property_readonly("settled", &Cell::settled, "Whether the last move settled.")
      .def_property_readonly("settle_time_s", &Cell::settle_time_s,
                             "Simulated seconds the last move took.")
      .def("reset", &Cell::reset, "Back to the start: robot at rest at its initial pose.")
      .def("render", &Cell::render, py::arg("camera"),
           "Camera (name or index) in the current state: uint8 array H x W, row 0 at the top.")
      .def("segmentation", &Cell::segmentation, py::arg("camera"),
           "Per pixel the geom id drawn there (-1: background): int32 array H x W.")
      .def("ground_truth", &Cell::ground_truth, py::arg("camera"),
           "The camera block (K, R_CW, position_mm, ...) with P and tag_corners (pixel_px, "
           "in_image, visible): a camera of `sm7sim render`'s frame.json.")
      .def("geom_id", &Cell::geom_id, py::arg("name"))
      .def("geom_name", &Cell::geom_name, py::arg("id"))
      .def("tool_point_mm", &Cell::tool_point_mm, "The tool point P in the world, mm.");

  m.def("detect_tags", &detect_tags, py::arg("image"), py::arg("expected_id") = py::none(),
        "tag36h11 detections in a uint8 H x W image: id, centre_px, corners_px, "
        "decision_margin, hamming.");
  m.def("fit_camera", &fit_camera, py::arg("F_mm"), py::arg("pixels"),
        py::arg("weights") = py::none(),
        "Fits the six-parameter camera model (3) to N points F (N x 3, mm) seen at N pixels "
        "(N x 2): C, rms_px, status, converged, iterations, samples_used (as `sm7sim "
        "fit-camera`).");
  m.def("run_trial", &run_trial, py::arg("scenario"), py::arg("trial") = 0,
        py::arg("seed") = py::none(),
        "Trial `trial` of a scenario: the trial as result.json of `sm7sim run` holds it.");
  m.def(
      "run_trial",
      [](const std::filesystem::path& path, const py::object& trial,
         std::optional<std::uint64_t> seed) { return run_trial(load(path), trial, seed); },
      py::arg("scenario"), py::arg("trial") = 0, py::arg("seed") = py::none());
  m.def("run", &run, py::arg("scenario"), py::arg("trials") = 1, py::arg("seed") = py::none(),
        "Trials 0..trials-1 of a scenario: the document result.json of `sm7sim run` holds.");
  m.def(
      "run",
      [](const std::filesystem::path& path, const py::object& trials,
         std::optional<std::uint64_t> seed) { return run(load(path), trials, seed); },
      py::arg("scenario"), py::arg("trials") = 1, py::arg("seed") = py::none());

  // Methods written in Python (docs/python.md, "Methods"; sm7.Method is python/sm7/method.py).
  namespace controller = sm7::controller;
  namespace vision = sm7::vision;
  py::class_<vision::FitResult>(m, "Fit",
                                "A camera's fit (4)-(5) of the model (3): C (C1..C6, None unless "
                                "converged), rms_px (8), status, converged, iterations, "
                                "samples_used.")
      .def_property_readonly("C", [](const vision::FitResult& f) { return fit_py(f); })
      .def_property_readonly("rms_px",
                             [](const vision::FitResult& f) {
                               return f.converged() ? py::object(py::float_(f.rms_px))
                                                    : py::object(py::none());
                             })
      .def_property_readonly("status",
                             [](const vision::FitResult& f) { return vision::to_string(f.status); })
      .def_property_readonly("converged", &vision::FitResult::converged)
      .def_readonly("iterations", &vision::FitResult::iterations)
      .def_readonly("samples_used", &vision::FitResult::samples_used)
      .def("__repr__", [](const vision::FitResult& f) {
        return std::string("<sm7.Fit ") + vision::to_string(f.status) + ">";
      });
  py::class_<controller::JointEstimate>(
      m, "JointEstimate",
      "The joint estimate (6)-(7): status, ok, joints (theta1_deg, theta2_deg, d3_mm, "
      "theta4_deg), iterations, cameras_used, residual_px (per camera, None unused), "
      "residual_rms_px.")
      .def(py::init([](const py::object& joints) {
             controller::JointEstimate e;
             e.status = controller::JointEstimateStatus::kConverged;
             e.joints = joints_of(joints, "joints");
             return e;
           }),
           py::arg("joints"),
           "A converged estimate at `joints` (a method that solves (6)-(7) its own way).")
      .def_property_readonly(
          "status",
          [](const controller::JointEstimate& e) { return controller::to_string(e.status); })
      .def_property_readonly("ok", &controller::JointEstimate::ok)
      .def_property_readonly("joints",
                             [](const controller::JointEstimate& e) { return joints_py(e.joints); })
      .def_readonly("iterations", &controller::JointEstimate::iterations)
      .def_readonly("cameras_used", &controller::JointEstimate::cameras_used)
      .def_readonly("residual_px", &controller::JointEstimate::residual_px)
      .def_readonly("residual_rms_px", &controller::JointEstimate::residual_rms_px)
      .def("__repr__", [](const controller::JointEstimate& e) {
        return std::string("<sm7.JointEstimate ") + controller::to_string(e.status) + ">";
      });
  py::class_<controller::MethodEstimate>(
      m, "Estimate",
      "What Method.estimate returns: fits (per camera, optional), usable_cameras, target (a "
      "JointEstimate, or None: no estimate yet).")
      .def(py::init([](std::vector<vision::FitResult> fits,
                       std::optional<controller::JointEstimate> target,
                       std::optional<int> usable_cameras) {
             controller::MethodEstimate e;
             e.fits = std::move(fits);
             e.usable_cameras =
                 usable_cameras ? *usable_cameras : (target ? target->cameras_used : 0);
             e.target = std::move(target);
             return e;
           }),
           py::arg("fits") = std::vector<vision::FitResult>{}, py::arg("target") = py::none(),
           py::arg("usable_cameras") = py::none())
      .def_readonly("fits", &controller::MethodEstimate::fits)
      .def_readonly("usable_cameras", &controller::MethodEstimate::usable_cameras)
      .def_readonly("target", &controller::MethodEstimate::target)
      .def("__repr__", [](const controller::MethodEstimate& e) {
        return "<sm7.Estimate " +
               std::string(e.target ? controller::to_string(e.target->status) : "no target") + ">";
      });
  py::class_<Context>(m, "Context",
                      "A method's context: the loop's fit and estimator settings, min_cameras, "
                      "max_residual_px and cameras (what the scenario states the user knows of "
                      "each: name, focal_px, principal_px, distance_mm, timing; None when not stated). "
                      "Context() has the defaults and no cameras.")
      .def(py::init([] { return Context{}; }))
      .def_property_readonly("min_cameras", [](const Context& c) { return c.context.min_cameras; })
      .def_property_readonly("max_residual_px",
                             [](const Context& c) { return c.context.estimator.max_residual_px; })
      .def_property_readonly("cameras",
                             [](const Context& c) {
                               py::list out;
                               for (const auto& k : c.cameras) out.append(knowledge_py(k));
                               return out;
                             })
      .def("fit_camera", &Context::fit_camera, py::arg("F_mm"), py::arg("pixel_px"),
           py::arg("weights") = py::none(),
           "The fit (4)-(5) of one camera's samples (N x 3 mm, N x 2 px, N weights: W's "
           "diagonal, default 1), as the built-in methods fit: a Fit (status too_few_samples "
           "below 3 samples).")
      .def(
          "estimate", &Context::estimate, py::arg("fits"), py::arg("target_px"), py::arg("initial"),
          "The joint estimate (6)-(7) from per-camera fits, as the built-in methods make it: every "
          "camera with a converged fit and a target pixel, none with fewer than max(2, "
          "min_cameras); an Estimate.")
      .def("estimate_joints", &Context::estimate_joints, py::arg("models"), py::arg("target_px"),
           py::arg("initial"),
           "(6)-(7) from per-camera models C (6 numbers, or None): a JointEstimate.");
  py::class_<Plan>(m, "_Plan")
      .def(py::init<const py::object&, bool, const py::sequence&, const py::object&,
                    std::optional<std::uint64_t>>(),
           py::arg("scenario"), py::arg("allow_paper"), py::arg("methods"), py::arg("trials"),
           py::arg("seed"))
      .def_property_readonly("tasks", &Plan::tasks)
      .def("claim", &Plan::claim)
      .def("run", &Plan::run)
      .def("finish_compare", &Plan::finish_compare)
      .def("finish_run", &Plan::finish_run);
}
