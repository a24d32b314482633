#pragma once
/// \file What the Python module's source files share (src/python, docs/python.md).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "behaviors/behavior_factory.h"
#include "core/angles.h"
#include "core/error.h"
#include "core/vec2.h"
#include "core/yaml.h"
#include "demo/timeline_source.h"
#include "robot/robot_model.h"
#include "sensors/perception.h"
#include "render/renderer.h"
#include "sim/outcome_json.h"
#include "sim/scene_builder.h"
#include "sim/robot_config.h"
#include "sim/sim_time.h"
#include "sim/simulation.h"
#include "world/world_desc.h"

namespace fuselab::python {

namespace py = pybind11;

/// nlohmann::json as the Python value json.loads gives.
py::object to_python(const nlohmann::json& j);
/// A Python value as YAML, for a behavior's settings (the experiment YAML's `behaviors` entries).
YAML::Node to_yaml(const py::handle& v);

/// A parsed world, shared by the Simulations made from it.
struct PyWorld {
  WorldDesc desc;
  std::string path;
  std::string sdf;  ///< a generated world's SDF text ("" for one loaded from a file)
};

/// A robot: its model (URDF) and its config (YAML), as `fuselab drive --robot --robot-config` loads them.
struct PyRobot {
  RobotModel model;
  RobotConfig config;
  std::string urdf, config_path;
};


/// A read-only numpy view on `v`'s elements, kept alive by `owner`.
template <typename T>
py::array_t<T> view(const std::vector<T>& v, const py::object& owner) {
  py::array_t<T> a({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))}, v.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

class PySimulation {
 public:
  /// `start`: (x_m, y_m, yaw_deg), as `fuselab drive --start`.
  PySimulation(std::shared_ptr<PyWorld> world, std::shared_ptr<PyRobot> robot, const std::vector<double>& start,
               std::uint64_t seed, std::optional<double> duration_s)
      : PySimulation(std::move(world), std::move(robot), start_pose(start), seed, duration_s) {}
  PySimulation(std::shared_ptr<PyWorld> world, std::shared_ptr<PyRobot> robot, const Pose2& start, std::uint64_t seed,
               std::optional<double> duration_s)
      : world_(std::move(world)), robot_(std::move(robot)) {
    if (!world_->desc.bounds().contains_xy(start.x, start.y))
      throw InputError("start", 0, "the start is outside the world's bounds");
    sim_ = std::make_unique<Simulation>(world_->desc, robot_->model, robot_->config, start, seed);
    if (duration_s) set_duration(*duration_s);
  }
  static Pose2 start_pose(const std::vector<double>& start) {
    if (start.size() != 3) throw InputError("start", 0, "expected (x_m, y_m, yaw_deg)");
    for (double v : start)
      if (!std::isfinite(v)) throw InputError("start", 0, "the start must be finite numbers");
    return Pose2{start[0], start[1], wrap_angle(deg_to_rad(start[2]))};
  }

  void add_behavior(const std::string& name, double weight, const py::kwargs& settings) {
    if (!std::isfinite(weight)) throw InputError("add_behavior", 0, "the weight of " + name + " must be finite");
    YAML::Node cfg;
    if (settings.size() > 0) {
      cfg = YAML::Node(YAML::NodeType::Map);
      for (const auto& [k, v] : settings) cfg[py::str(k).cast<std::string>()] = to_yaml(v);
    }
    sim_->add_behavior(make_behavior(name, cfg, "add_behavior"), weight);
  }
  /// A behavior with its settings as the experiment YAML gives them (`file` names it in errors).
  void add_behavior_yaml(const std::string& name, const YAML::Node& cfg, const std::string& file, double weight) {
    sim_->add_behavior(make_behavior(name, cfg, file), weight);
  }
  void set_stop_when_stalled(bool on) { sim_->set_stop_when_stalled(on); }
  const PyRobot& robot() const { return *robot_; }
  void command(double v_mps, double omega_radps) {
    if (!std::isfinite(v_mps) || !std::isfinite(omega_radps)) throw InputError("command", 0, "the command must be finite");
    sim_->command_fixed(v_mps, omega_radps);
  }
  void use_controller() {
    sim_->command_controller();
    sim_->set_stop_when_stalled(true);  // as `fuselab drive --weights`
  }
  void use_joystick(const std::string& csv_path) {
    sim_->command_joystick(std::make_unique<TimelineSource>(TimelineSource::from_csv(csv_path)));
  }
  void set_goal(const std::vector<double>& g) {
    if (g.size() != 3 || !(g[2] > 0)) throw InputError("goal", 0, "expected (x_m, y_m, radius_m) with radius > 0");
    sim_->set_goal(Goal{{g[0], g[1]}, g[2]});
  }
  void set_duration(double s) {
    if (!(s > 0) || s > 1e7) throw InputError("duration_s", 0, "must be > 0 s");
    sim_->set_duration(s);
    duration_s_ = s;
  }

  void step(int n) {
    py::gil_scoped_release free;
    for (int i = 0; i < n && sim_->end_reason() == EndReason::kRunning; ++i) sim_->step();
  }
  void run(std::optional<double> duration_s) {
    if (!duration_s) {
      if (!duration_s_ && !sim_->goal())
        throw InputError("run", 0, "nothing would end the run: give run(duration_s) or the Simulation a duration_s");
      py::gil_scoped_release free;
      sim_->run();
      return;
    }
    if (!(*duration_s >= 0) || !std::isfinite(*duration_s)) throw InputError("run", 0, "duration_s must be >= 0");
    const double until = sim_->time_s() + *duration_s;
    py::gil_scoped_release free;
    while (sim_->end_reason() == EndReason::kRunning && sim_->time_s() < until - kTimeTolerance_s) sim_->step();
  }

  py::tuple pose() const {
    const Pose2 p = sim_->pose();
    return py::make_tuple(p.x, p.y, p.yaw);
  }
  std::string end_reason() const { return end_reason_name(sim_->end_reason()); }
  py::object outcome() const { return to_python(to_json(sim_->outcome())); }

  py::array_t<double> behavior_vectors() const;
  py::array_t<double> trajectory() const {
    const auto& t = sim_->trajectory();
    py::array_t<double> a({static_cast<py::ssize_t>(t.size()), static_cast<py::ssize_t>(6)});
    auto m = a.mutable_unchecked<2>();
    for (std::size_t i = 0; i < t.size(); ++i) {
      const auto r = static_cast<py::ssize_t>(i);
      m(r, 0) = t[i].t_s, m(r, 1) = t[i].X_WR.x, m(r, 2) = t[i].X_WR.y, m(r, 3) = t[i].X_WR.yaw;
      m(r, 4) = t[i].v_mps, m(r, 5) = t[i].omega_radps;
    }
    return a;
  }
  std::string trajectory_csv_text() const { return trajectory_csv(sim_->trajectory()); }
  py::list fiducials() const;

  /// An overhead snapshot of the run now (sim/scene_builder.h), `width` pixels across, as H × W × 3 uint8.
  py::array_t<std::uint8_t> overhead(int width);
  /// The PTZ camera's view now (its pan, tilt and zoom; the robot config's size unless given), H × W × 3 uint8.
  py::array_t<std::uint8_t> camera_frame(std::optional<int> width, std::optional<int> height);

  Simulation& sim() { return *sim_; }
  std::optional<double> duration() const { return duration_s_; }

 private:
  std::shared_ptr<PyWorld> world_;  // the Simulation's world and robot stay alive as long as it does
  std::shared_ptr<PyRobot> robot_;
  std::unique_ptr<Simulation> sim_;
  std::optional<double> duration_s_;
  std::unique_ptr<Renderer> renderer_;  // made at the first picture: a run that draws none never loads OSMesa
  std::unique_ptr<SimulationScene> scene_;
  void ready_to_draw();
};


/// Each fiducial as a dict: id, range_m, bearing_rad, width_m, first_reading, last_reading, id_from_camera.
pybind11::list fiducial_list(const std::vector<FiducialDetection>& fiducials);
/// A CSV's text as a dict of columns in the file's order: float64 arrays (an empty cell NaN), or a list
/// of the cells' text for a column that is not numbers (perception.csv's `fiducials`).
pybind11::dict csv_columns(const std::string& text, const std::string& file);
/// n × 2 (x, y) of the vectors, as a new array.
pybind11::array_t<double> vectors_array(const std::vector<Vec2>& v);

/// Experiment, load_experiment, validate, demonstrations (experiment_bindings.cpp).
void bind_experiments(pybind11::module_& m);
/// fuselab.world: the generators (world_bindings.cpp).
void bind_world(pybind11::module_& m);

}  // namespace fuselab::python
