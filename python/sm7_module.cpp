// The extension sm7._sm7 of the Python package sm7 (docs/python.md; python/sm7/__init__.py
// re-exports it): scenarios, the simulated cell (moves through physics, renders, ground truth,
// segmentation), tag detection, the camera fit (3)-(5) and whole trials, over the same libraries as
// sm7sim, so a trial gives the same numbers here as `sm7sim run`.
//
// Bad input raises a Python exception and never ends the interpreter: a UserError (a scenario file,
// a joint set) is a ValueError with the message sm7sim prints; wrong array shapes, non-finite
// numbers and unknown cameras are ValueError, an index out of range IndexError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/infra/errors.hpp"
#include "app/infra/json_util.hpp"
#include "app/infra/version.hpp"
#include "app/report/ground_truth_json.hpp"
#include "app/report/report.hpp"
#include "app/rig/sim_setup.hpp"
#include "app/rig/trial.hpp"
#include "app/rig/trial_pool.hpp"
#include "app/scenario/joint_fields.hpp"
#include "app/scenario/scenario.hpp"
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

  // Bad input: the message sm7sim prints after "sm7sim: " (file, key or line, what was expected).
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const app::UserError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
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
}
