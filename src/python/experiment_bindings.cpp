// Experiments from Python (docs/python.md): an experiment's demonstrations as arrays, and its
// validation starts driven by a controller of the caller's, judged by the experiment's own judges.
#include "python/bindings.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/csv.h"
#include "core/error.h"
#include "experiment/generalization.h"
#include "experiment/runner.h"
#include "learning/learn_result.h"

namespace py = pybind11;

namespace fuselab::python {

py::dict csv_columns(const std::string& text, const std::string& file) {
  const CsvTable t = parse_csv(text, file);
  py::dict d;
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    py::array_t<double> a(static_cast<py::ssize_t>(t.rows.size()));
    auto m = a.mutable_unchecked<1>();
    bool numbers = true;
    try {
      for (std::size_t i = 0; i < t.rows.size(); ++i)
        m(static_cast<py::ssize_t>(i)) = t.number_or(i, static_cast<int>(c), std::numeric_limits<double>::quiet_NaN());
    } catch (const InputError&) {
      numbers = false;
    }
    if (numbers) {
      d[py::str(t.header[c])] = a;
    } else {
      py::list cells;
      for (const auto& row : t.rows) cells.append(row[c]);
      d[py::str(t.header[c])] = cells;
    }
  }
  return d;
}

namespace {

std::shared_ptr<LoadedExperiment> load_experiment(const std::string& path) {
  return std::make_shared<LoadedExperiment>(load_experiment_inputs(path));
}

std::shared_ptr<LoadedExperiment> as_experiment(const py::object& e) {
  if (py::isinstance<py::str>(e)) return load_experiment(e.cast<std::string>());
  return e.cast<std::shared_ptr<LoadedExperiment>>();
}

/// A repetition as validation.csv counts it (from 1) to the runner's index (from 0). Any repetition
/// may be asked for: its seeds are a function of the experiment's seed and the indices alone.
int checked_rep(int rep) {
  if (rep < 1) throw InputError("rep", 0, "repetitions count from 1, got " + std::to_string(rep));
  return rep - 1;
}

/// The observation a controller gets: the tick's time, the pose, the laser, sonar and fiducials, and
/// every behavior's vector (docs/python.md, "Bring your own controller").
py::dict observation(const Simulation& sim) {
  const Perception& p = sim.perception();
  py::dict o;
  o["time_s"] = sim.time_s();
  const Pose2 X = sim.pose();
  o["pose"] = py::make_tuple(X.x, X.y, X.yaw);
  o["laser_ranges"] = py::array_t<double>(static_cast<py::ssize_t>(p.laser.range_m.size()), p.laser.range_m.data());
  o["laser_intensities"] = py::array_t<double>(static_cast<py::ssize_t>(p.laser.intensity.size()), p.laser.intensity.data());
  o["laser_angles"] = py::array_t<double>(static_cast<py::ssize_t>(p.laser.bearing_rad.size()), p.laser.bearing_rad.data());
  o["sonar"] = py::array_t<double>(static_cast<py::ssize_t>(p.sonar.range_m.size()), p.sonar.range_m.data());
  o["fiducials"] = fiducial_list(p.fiducials);
  o["behaviors"] = sim.behavior_names();
  o["behavior_vectors"] = vectors_array(sim.behavior_vectors());
  return o;
}

/// The callable as a Simulation::Controller: called with the GIL held, its (v, ω) checked.
Simulation::Controller python_controller(const py::object& f) {
  return [f](const Simulation& sim) {
    py::gil_scoped_acquire gil;
    const py::object out = f(observation(sim));
    py::sequence seq;
    if (py::isinstance<py::sequence>(out) && !py::isinstance<py::str>(out)) seq = out.cast<py::sequence>();
    else if (py::hasattr(out, "tolist")) seq = out.attr("tolist")().cast<py::sequence>();
    if (!seq || py::len(seq) != 2)
      throw InputError("controller", 0, "must return (v_mps, omega_radps), got " + py::repr(out).cast<std::string>());
    return Command{seq[0].cast<double>(), seq[1].cast<double>()};
  };
}

/// What drives a run: a Python callable (its weights 1, unused), or weights for FuseLab's controller.
struct Driver {
  std::vector<double> weights;
  Simulation::Controller controller;
  std::string method;  ///< the rows' `method`: "controller" or "weights"
};

Driver driver(const Experiment& e, const py::object& controller) {
  Driver d{std::vector<double>(e.behaviors.size(), 1.0), {}, "controller"};
  if (PyCallable_Check(controller.ptr())) {
    d.controller = python_controller(controller);
    return d;
  }
  d.weights = controller.cast<std::vector<double>>();
  if (d.weights.size() != e.behaviors.size())
    throw InputError("controller", 0, "expected " + std::to_string(e.behaviors.size()) + " weights (one per behavior), got " +
                                          std::to_string(d.weights.size()));
  for (double w : d.weights)
    if (!std::isfinite(w)) throw InputError("controller", 0, "the weights must be finite");
  d.method = "weights";
  return d;
}

/// validation.csv's columns of one run.
py::dict validation_row(const Experiment& e, const ValidationResult& v, const std::string& method) {
  py::dict r;
  r["scenario"] = e.name;
  r["demo"] = v.demo;
  r["rep"] = v.rep + 1;
  r["method"] = method;
  r["start"] = v.start;
  r["expected"] = outcome_name(v.expected);
  r["observed"] = v.observed.name();
  r["success"] = v.success ? 1 : 0;
  return r;
}

/// Every validation start of `e` for a robot taught `demo` (repetition `rep`, 1-based), driven by
/// `controller`: a callable (observation → (v, ω)), or the behaviors' weights for FuseLab's own
/// controller. The seeds are those of the default method's validation runs in `fuselab run`.
py::list validate(const py::object& experiment, const py::object& controller, const std::string& demo, int rep) {
  const std::shared_ptr<LoadedExperiment> x = as_experiment(experiment);
  const Experiment& e = x->experiment;
  const std::size_t d = demonstration_index(e, demo, e.file);
  const int r = checked_rep(rep);
  const std::uint64_t seed = unit_seed(e.seed, d, r);
  const std::size_t m = default_method_index(e);
  const Driver drv = driver(e, controller);
  const std::vector<double>& weights = drv.weights;
  const Simulation::Controller& ctrl = drv.controller;
  const std::string& method = drv.method;
  py::list rows;
  for (std::size_t s = 0; s < e.validation.size(); ++s) {
    ValidationResult v;
    {
      py::gil_scoped_release free;
      v = run_validation(*x, e.validation[s], weights, seed + 1000 * (m + 1) + s, false, false, {}, ctrl);
    }
    v.demo = demo;
    v.rep = r;
    v.expected = e.validation[s].expected(demo);
    v.success = v.expected && *v.expected == v.observed;
    rows.append(validation_row(e, v, method));
  }
  return rows;
}

/// The experiment's generalisation runs (or one per width of `widths`) for a robot taught `demo`,
/// driven by `controller`, judged as `fuselab run` judges them; generalization.csv's columns.
py::list generalize(const py::object& experiment, const py::object& controller, const std::string& demo,
                    const std::optional<std::vector<double>>& widths, int rep) {
  std::shared_ptr<LoadedExperiment> x = as_experiment(experiment);
  if (generalizations_per_unit(x->experiment) == 0)
    throw InputError(x->experiment.file, 0, "the experiment has no generalization section: nothing says what a width expects");
  if (widths) {
    x = std::make_shared<LoadedExperiment>(*x);
    x->experiment.generalization.widths_m = *widths;
    for (double w : *widths)
      if (!std::isfinite(w)) throw InputError("widths", 0, "the widths must be finite numbers");
    check_generalization_widths(*x);
  }
  const Experiment& e = x->experiment;
  const std::size_t d = demonstration_index(e, demo, e.file);
  const int r = checked_rep(rep);
  const Driver drv = driver(e, controller);
  py::list rows;
  for (std::size_t i = 0; i < e.generalization.widths_m.size(); ++i) {
    GeneralizationResult g;
    {
      py::gil_scoped_release free;
      g = run_unit_generalization(*x, demo, r, unit_seed(e.seed, d, r), i, drv.weights, drv.controller);
    }
    py::dict row;
    row["scenario"] = e.name;
    row["demo"] = demo;
    row["rep"] = rep;
    row["method"] = drv.method;
    row["width_m"] = g.width_m;
    row["expected"] = outcome_name(g.expected);
    row["observed"] = g.observed.name();
    row["success"] = g.success ? 1 : 0;
    row["judged"] = g.expected ? 1 : 0;
    rows.append(row);
  }
  return rows;
}

/// Every demonstration of `e` (or only `demo`), repetitions 1..reps, as `fuselab run` records them.
py::list demonstrations(const py::object& experiment, int reps, const std::optional<std::string>& demo, bool perception) {
  const std::shared_ptr<LoadedExperiment> x = as_experiment(experiment);
  const Experiment& e = x->experiment;
  if (reps < 1) throw InputError("reps", 0, "must be >= 1, got " + std::to_string(reps));
  py::list out;
  for (std::size_t d = 0; d < e.demonstrations.size(); ++d) {
    if (demo && e.demonstrations[d].name != *demo) continue;
    for (int r = 0; r < reps; ++r) {
      DemoResult res;
      {
        py::gil_scoped_release free;
        res = run_demonstration(*x, d, r, false, perception);
      }
      py::dict item;
      item["demo"] = res.demo;
      item["rep"] = r + 1;
      item["seed"] = res.seed;
      item["arrived"] = res.arrived;
      item["recording"] = csv_columns(res.recording_csv, e.demonstrations[d].name + " recording");
      item["recording_csv"] = res.recording_csv;
      if (perception) {
        // perception.csv (docs/formats.md), and its laser ranges r0, r1, … as one ticks × readings array
        const py::dict p = csv_columns(res.perception_csv, e.demonstrations[d].name + " perception");
        item["perception"] = p;
        std::vector<py::array_t<double>> ranges;
        for (int i = 0; p.contains(py::str("r" + std::to_string(i))); ++i)
          ranges.push_back(p[py::str("r" + std::to_string(i))].cast<py::array_t<double>>());
        item["laser_ranges"] = py::module_::import("numpy").attr("stack")(ranges, py::arg("axis") = 1);
      }
      py::dict learned;
      for (std::size_t i = 0; i < res.learned.size(); ++i) learned[py::str(method_name(res.learned[i].method))] = res.learned[i].weights;
      item["weights"] = learned;
      out.append(item);
    }
  }
  if (demo && py::len(out) == 0) demonstration_index(e, *demo, e.file);  // throws, naming the ones there are
  return out;
}

}  // namespace

void bind_experiments(py::module_& m) {
  py::class_<LoadedExperiment, std::shared_ptr<LoadedExperiment>>(m, "Experiment",
                                                                        "an experiment YAML with its files loaded")
      .def_property_readonly("name", [](const LoadedExperiment& x) { return x.experiment.name; })
      .def_property_readonly("file", [](const LoadedExperiment& x) { return x.experiment.file; })
      .def_property_readonly("seed", [](const LoadedExperiment& x) { return x.experiment.seed; })
      .def_property_readonly("behaviors", [](const LoadedExperiment& x) { return x.experiment.behaviors; })
      .def_property_readonly("default_method", [](const LoadedExperiment& x) { return method_name(x.experiment.default_method); })
      .def_property_readonly("demonstrations", [](const LoadedExperiment& x) {
        std::vector<std::string> n;
        for (const auto& d : x.experiment.demonstrations) n.push_back(d.name);
        return n;
      })
      .def_property_readonly("starts", [](const LoadedExperiment& x) {
        std::vector<std::string> n;
        for (const auto& s : x.experiment.validation) n.push_back(s.name);
        return n;
      })
      .def_property_readonly("validation_duration_s", [](const LoadedExperiment& x) { return x.experiment.validation_duration_s; })
      .def("demonstration", [](const LoadedExperiment& x, const std::string& name) {
        const Demonstration& d = x.experiment.demonstrations[demonstration_index(x.experiment, name, x.experiment.file)];
        py::dict o;
        o["name"] = d.name;
        o["start"] = py::make_tuple(d.start.x, d.start.y, d.start.yaw);
        std::vector<std::pair<double, double>> w;
        for (const Vec2& p : d.route.waypoints_W) w.emplace_back(p.x, p.y);
        o["route"] = w;
        o["arrival_radius_m"] = d.route.arrival_radius_m;
        o["max_duration_s"] = d.max_duration_s;
        return o;
      }, py::arg("name"), "a demonstration's start (x_m, y_m, yaw_rad), route waypoints (m) and max_duration_s");
  m.def("demonstration_simulation", [](const std::shared_ptr<LoadedExperiment>& x, const std::string& demo, std::uint64_t seed) {
        const Experiment& e = x->experiment;
        const Demonstration& d = e.demonstrations[demonstration_index(e, demo, e.file)];
        auto world = std::make_shared<PyWorld>(PyWorld{x->world, e.file, ""});
        auto robot = std::make_shared<PyRobot>(PyRobot{x->robot, x->robot_config, "", ""});
        auto sim = std::make_unique<PySimulation>(world, robot, d.start, seed, std::optional<double>{});
        for (const std::string& b : e.behaviors) {
          YAML::Node cfg;
          if (e.behavior_config && e.behavior_config.IsMap() && e.behavior_config[b]) cfg = e.behavior_config[b];
          sim->add_behavior_yaml(b, cfg, e.file, 1.0);
        }
        return sim;
      }, py::arg("experiment"), py::arg("demo"), py::arg("seed") = 1,
      "a Simulation at demonstration `demo`'s start, in its world, with the experiment's behaviors (weights 1) and no command");
  m.def("load_experiment", &load_experiment, py::arg("path"), "an experiment YAML and the files it names");
  m.def("validate", &validate, py::arg("experiment"), py::arg("controller"), py::arg("demo"), py::arg("rep") = 1,
        "drive every validation start with `controller` and judge it as the experiment does");
  m.def("generalize", &generalize, py::arg("experiment"), py::arg("controller"), py::arg("demo"),
        py::arg("widths") = py::none(), py::arg("rep") = 1,
        "drive the experiment's generated corridors (or `widths`, m) with `controller`, judged as the experiment judges them");
  m.def("demonstrations", &demonstrations, py::arg("experiment"), py::arg("reps") = 1, py::arg("demo") = py::none(),
        py::arg("perception") = false,
        "the experiment's demonstrations, recorded as `fuselab run` records them");
}

}  // namespace fuselab::python
