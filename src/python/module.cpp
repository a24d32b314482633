// The native part of `import fuselab` (docs/python.md): worlds, robots, a Simulation stepped from
// Python with its sensors as numpy views, recordings and the learners. The package around it is
// src/python/fuselab/__init__.py.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "behaviors/behavior_factory.h"
#include "python/bindings.h"
#include "core/angles.h"
#include "core/error.h"
#include "core/files.h"
#include "core/yaml.h"
#include "demo/timeline_source.h"
#include "learning/identifiability.h"
#include "learning/learn_result.h"
#include "learning/recording.h"
#include "robot/robot_model.h"
#include "sim/outcome_json.h"
#include "sim/robot_config.h"
#include "sim/sim_time.h"
#include "sim/simulation.h"
#include "world/sdf_loader.h"
#include "sensors/ptz_camera.h"
#include "render/image.h"

namespace py = pybind11;

namespace fuselab::python {

py::list fiducial_list(const std::vector<FiducialDetection>& fiducials) {
  py::list out;
  for (const auto& f : fiducials) {
    py::dict d;
    d["id"] = f.id, d["range_m"] = f.range_m, d["bearing_rad"] = f.bearing_rad, d["width_m"] = f.width_m;
    d["first_reading"] = f.first_reading, d["last_reading"] = f.last_reading, d["id_from_camera"] = f.id_from_camera;
    out.append(d);
  }
  return out;
}

py::array_t<double> vectors_array(const std::vector<Vec2>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), static_cast<py::ssize_t>(2)});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i) m(static_cast<py::ssize_t>(i), 0) = v[i].x, m(static_cast<py::ssize_t>(i), 1) = v[i].y;
  return a;
}

py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

YAML::Node to_yaml(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return YAML::Node(v.cast<bool>());
  if (py::isinstance<py::int_>(v)) return YAML::Node(v.cast<long long>());
  if (py::isinstance<py::float_>(v)) return YAML::Node(v.cast<double>());
  if (py::isinstance<py::str>(v)) return YAML::Node(v.cast<std::string>());
  if (py::isinstance<py::dict>(v)) {
    YAML::Node n(YAML::NodeType::Map);
    for (const auto& [k, x] : v.cast<py::dict>()) n[py::str(k).cast<std::string>()] = to_yaml(x);
    return n;
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (const auto& x : v) n.push_back(to_yaml(x));
    return n;
  }
  throw InputError("add_behavior", 0, "a setting must be a bool, number, string, list or dict, got " +
                                          py::str(py::type::of(v)).cast<std::string>());
}

py::array_t<double> PySimulation::behavior_vectors() const { return vectors_array(sim_->behavior_vectors()); }
py::list PySimulation::fiducials() const { return fiducial_list(sim_->perception().fiducials); }

void PySimulation::ready_to_draw() {
  if (!renderer_) renderer_ = std::make_unique<Renderer>();
  if (!scene_) scene_ = std::make_unique<SimulationScene>(world_->desc);
}

namespace {
py::array_t<std::uint8_t> pixels(const Image& img) {
  py::array_t<std::uint8_t> a({static_cast<py::ssize_t>(img.height), static_cast<py::ssize_t>(img.width), static_cast<py::ssize_t>(3)});
  std::copy(img.rgb.begin(), img.rgb.end(), a.mutable_data());
  return a;
}
}  // namespace

py::array_t<std::uint8_t> PySimulation::overhead(int width) {
  check_snapshot_width(width);
  ready_to_draw();
  return pixels(overhead_snapshot_of(*sim_, *scene_, *renderer_, "", overhead_px_per_m_to_fit(world_->desc, width, 0)));
}

py::array_t<std::uint8_t> PySimulation::camera_frame(std::optional<int> width, std::optional<int> height) {
  const PtzConfig& c = robot_->config.camera;
  const int w = width.value_or(c.width), h = height.value_or(c.height);
  check_image_size(w, h);
  ready_to_draw();
  const double hfov = sim_->ptz() ? sim_->ptz()->hfov_rad() : PtzCamera(c).hfov_rad();
  return pixels(renderer_->render(scene_->update(*sim_), CameraView::perspective(camera_pose(*sim_), hfov, w, h)));
}

namespace {

std::shared_ptr<PyWorld> load_world(const std::string& path) {
  auto w = std::make_shared<PyWorld>();
  w->desc = load_sdf_world(path);
  w->path = path;
  return w;
}

std::shared_ptr<PyRobot> load_robot(const std::optional<std::string>& urdf, const std::optional<std::string>& config) {
  auto r = std::make_shared<PyRobot>();
  r->config_path = config ? *config : default_robot_config_path();
  r->config = load_robot_config(r->config_path);
  r->urdf = urdf ? *urdf : resolve_data_path(r->config.urdf).string();
  r->model = load_urdf(r->urdf);
  return r;
}


/// `sim.laser`: views on the last scan's buffers, which the laser fills in place every scan.
struct PyLaser {
  py::object owner;  // the Python Simulation
  const LaserScan& scan() const { return owner.cast<PySimulation&>().sim().perception().laser; }
};

/// Every column of a recording as an array, in the file's order; an empty cell (cmd_angle_rad where
/// the command cannot tell) is NaN. The file is checked as the learners read it first.
py::dict read_recording_py(const std::string& path) {
  read_recording(path);
  return csv_columns(read_file(path), path);
}

py::object learn_py(const std::string& recording, const std::vector<std::string>& behaviors,
                    const std::optional<std::string>& method) {
  if (behaviors.size() < 2) throw InputError("behaviors", 0, "name at least two behaviors, the reference first");
  const Method m = parse_method(method ? *method : method_name(kDefaultMethod), "method");
  const std::vector<Record> records = read_recording(recording, behaviors).records;
  LearnResult r;
  try {
    py::gil_scoped_release free;
    r = learn(m, behaviors, records);
  } catch (const NoUsableRecord& e) {
    throw InputError(recording, 0, "no estimate (" + e.method() + "): " + e.detail());
  }
  if (!r.estimated) throw InputError(recording, 0, std::string("no estimate (") + method_name(r.method) + "): " + r.no_estimate);
  identify(r, records);
  return to_python(learn_json(r));
}

/// `sim.step(n=1)` as a plain CPython method: pybind11's dispatcher allocates two vectors a call (its
/// arguments and their conversion flags), and a loop of single steps is the common case.
PyObject* step_method(PyObject*, PyObject* const* args, Py_ssize_t nargs, PyObject* kwnames) {
  try {
    const Py_ssize_t nkw = kwnames ? PyTuple_GET_SIZE(kwnames) : 0;
    if (nargs < 1 || nargs + nkw > 2) throw py::type_error("step(n=1): expected at most one argument");
    if (nkw == 1 && PyUnicode_CompareWithASCIIString(PyTuple_GET_ITEM(kwnames, 0), "n") != 0)
      throw py::type_error("step(n=1): the one keyword is n");
    PySimulation& sim = py::handle(args[0]).cast<PySimulation&>();
    long n = 1;
    if (nargs + nkw == 2) {
      n = PyLong_AsLong(args[1]);
      if (n == -1 && PyErr_Occurred()) return nullptr;
    }
    if (n < 0) throw InputError("step", 0, "n must be >= 0, got " + std::to_string(n));
    sim.step(static_cast<int>(std::min<long>(n, std::numeric_limits<int>::max())));
    Py_RETURN_NONE;
  } catch (py::error_already_set& e) {
    e.restore();
  } catch (...) {
    // the translators pybind11's dispatcher would apply (fuselab.InputError and RunError among them)
    if (!py::detail::apply_exception_translators(py::detail::get_local_internals().registered_exception_translators) &&
        !py::detail::apply_exception_translators(py::detail::get_internals().registered_exception_translators))
      PyErr_SetString(PyExc_SystemError, "an exception escaped every translator");
  }
  return nullptr;
}
PyMethodDef g_step_def = {"step", reinterpret_cast<PyCFunction>(reinterpret_cast<void (*)()>(&step_method)),
                          METH_FASTCALL | METH_KEYWORDS,
                          "step(n=1): n control ticks of 0.1 s (fewer when the run ends); the GIL is released"};

}  // namespace
}  // namespace fuselab::python

PYBIND11_MODULE(_fuselab, m) {
  using namespace fuselab;
  using namespace fuselab::python;
  m.doc() = "FuseLab's native module; import fuselab (docs/python.md)";

  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<RunError> run_error(m, "RunError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const RunError& e) {
      PyErr_SetString(run_error.ptr(), e.what());
    }
  });

  m.attr("__version__") = fuselab_version();
  m.attr("default_method") = method_name(kDefaultMethod);
  m.def("known_behaviors", [] { return known_behavior_names(); }, "the behavior names add_behavior knows");

  py::class_<PyWorld, std::shared_ptr<PyWorld>>(m, "World", "a parsed SDF world (load_world)")
      .def_property_readonly("name", [](const PyWorld& w) { return w.desc.name; })
      .def_property_readonly("path", [](const PyWorld& w) { return w.path; })
      .def_property_readonly("sdf", [](const PyWorld& w) { return w.sdf; }, "a generated world's SDF text")
      .def_property_readonly("bounds", [](const PyWorld& w) {
        const Aabb b = w.desc.bounds();
        return py::make_tuple(b.min.x(), b.min.y(), b.max.x(), b.max.y());
      }, "(x_min_m, y_min_m, x_max_m, y_max_m): where the robot must stay");
  m.def("load_world", &load_world, py::arg("path"), "parse an SDF world (the world cache applies: docs/formats.md)");

  py::class_<PyRobot, std::shared_ptr<PyRobot>>(m, "Robot", "a robot model and its config (load_robot)")
      .def_property_readonly("urdf", [](const PyRobot& r) { return r.urdf; })
      .def_property_readonly("config_path", [](const PyRobot& r) { return r.config_path; });
  m.def("load_robot", &load_robot, py::arg("urdf") = py::none(), py::arg("config") = py::none(),
        "the robot of config (default config/pioneer3dx.yaml) with its URDF, or `urdf` instead");

  py::class_<PyLaser>(m, "Laser", "the last laser scan: numpy views on FuseLab's buffers, not copies")
      .def_property_readonly("ranges", [](const PyLaser& l) { return view(l.scan().range_m, l.owner); }, "m")
      .def_property_readonly("intensities", [](const PyLaser& l) { return view(l.scan().intensity, l.owner); },
                             "the surfaces' reflectance, 0 for none")
      .def_property_readonly("angles", [](const PyLaser& l) { return view(l.scan().bearing_rad, l.owner); },
                             "each reading's bearing in the robot frame, rad")
      .def_property_readonly("max_range", [](const PyLaser& l) { return l.scan().max_range_m; }, "m")
      .def_property_readonly("time", [](const PyLaser& l) { return l.scan().time_s; }, "s; < 0 before the first scan");

  py::class_<PySimulation> simulation(m, "Simulation", "a Bullet world with the robot in it, stepped one control tick at a time");
  simulation.attr("step") = py::reinterpret_steal<py::object>(
      PyInstanceMethod_New(py::reinterpret_steal<py::object>(PyCFunction_New(&g_step_def, nullptr)).ptr()));
  simulation
      .def(py::init([](std::shared_ptr<PyWorld> world, std::shared_ptr<PyRobot> robot, const std::vector<double>& start,
                       std::uint64_t seed, std::optional<double> duration_s) {
             return std::make_unique<PySimulation>(std::move(world), std::move(robot), start, seed, duration_s);
           }),
           py::arg("world"), py::arg("robot"), py::arg("start"), py::arg("seed") = 1, py::arg("duration_s") = py::none())
      .def("add_behavior", &PySimulation::add_behavior, py::arg("name"), py::arg("weight"))
      .def("command", &PySimulation::command, py::arg("v_mps"), py::arg("omega_radps"))
      .def("use_controller", &PySimulation::use_controller)
      .def("use_joystick", &PySimulation::use_joystick, py::arg("csv_path"))
      .def("set_goal", &PySimulation::set_goal, py::arg("goal"))
      .def("set_stop_when_stalled", &PySimulation::set_stop_when_stalled, py::arg("on"),
           "end the run when the robot has moved less than the robot config's stall distance in its window")
      .def_property_readonly("speed_limits", [](const PySimulation& s) {
        const TeleopConfig& t = s.robot().config.teleop;
        return py::make_tuple(t.v_max_mps, t.omega_max_radps);
      }, "(v_max_mps, omega_max_radps): the robot's top speeds (the robot config's teleop section)")
      .def("run", &PySimulation::run, py::arg("duration_s") = py::none())
      .def_property("duration_s", &PySimulation::duration, &PySimulation::set_duration)
      .def_property_readonly("time", [](PySimulation& s) { return s.sim().time_s(); }, "simulated s")
      .def_property_readonly("pose", &PySimulation::pose, "(x_m, y_m, yaw_rad) of the robot frame in the world")
      .def_property_readonly("end_reason", &PySimulation::end_reason)
      .def_property_readonly("outcome", &PySimulation::outcome)
      .def_property_readonly("laser", [](py::object self) { return PyLaser{std::move(self)}; })
      .def_property_readonly("sonar", [](py::object self) {
        return view(self.cast<PySimulation&>().sim().perception().sonar.range_m, self);
      }, "each transducer's range, m")
      .def_property_readonly("fiducials", &PySimulation::fiducials)
      .def_property_readonly("behavior_names", [](PySimulation& s) { return s.sim().behavior_names(); })
      .def_property_readonly("behavior_vectors", &PySimulation::behavior_vectors, "n x 2, in the robot frame")
      .def_property_readonly("trajectory", &PySimulation::trajectory,
                             "one row a sample: t_s, x_m, y_m, yaw_rad, v_mps, omega_radps")
      .def("trajectory_csv", &PySimulation::trajectory_csv_text, "trajectory.csv's text")
      .def("overhead", &PySimulation::overhead, py::arg("width") = kDefaultSnapshotWidth_px,
           "an overhead snapshot of the run now, `width` px across (100..4096), as an H x W x 3 uint8 array")
      .def("camera_frame", &PySimulation::camera_frame, py::arg("width") = py::none(), py::arg("height") = py::none(),
           "the PTZ camera's view now, as an H x W x 3 uint8 array")
      .def_property_readonly("state_hash", [](PySimulation& s) { return s.sim().state_hash(); });

  bind_experiments(m);
  bind_world(m);
  m.def("read_recording", &read_recording_py, py::arg("path"), "a recording CSV as a dict of numpy arrays, one per column");
  m.def("learn", &learn_py, py::arg("recording"), py::arg("behaviors"), py::arg("method") = py::none(),
        "learn the weights from a recording (the reference first), as `fuselab learn --json`");
}
