#include "experiment/runner.h"

#include "learning/identifiability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "behaviors/attract.h"
#include "behaviors/behavior_factory.h"
#include "core/kill_point.h"
#include "core/error.h"
#include "core/files.h"
#include "core/format.h"
#include "core/hash.h"
#include "demo/scripted_teacher.h"
#include "experiment/generalization.h"
#include "experiment/judge.h"
#include "experiment/part_times.h"
#include "render/renderer.h"
#include "sim/scene_builder.h"
#include "world/mesh.h"
#include "world/sdf_loader.h"

namespace fuselab {

LoadedExperiment load_experiment_inputs(const std::string& path, const std::string& robot_config_override,
                                        const std::string& robot_override) {
  LoadedExperiment x;
  x.experiment = load_experiment(path);
  x.files.push_back(path);
  x.world = load_sdf_world(x.experiment.world);
  x.files.push_back(x.experiment.world);
  if (x.experiment.validation_world != x.experiment.world) {
    x.validation_world = load_sdf_world(x.experiment.validation_world);
    x.files.push_back(x.experiment.validation_world);
  } else {
    x.validation_world = x.world;
  }
  const std::string rc = !robot_config_override.empty() ? robot_config_override
                         : !x.experiment.robot_config.empty() ? x.experiment.robot_config
                                                               : default_robot_config_path();
  x.robot_config = load_robot_config(rc);
  x.files.push_back(rc);
  const std::string urdf = robot_override.empty() ? resolve_data_path(x.robot_config.urdf).string() : robot_override;
  x.robot = load_urdf(urdf);
  x.files.push_back(urdf);
  // attract needs its goal: a fiducial (of one of its goal ids, when it names them) in every world
  if (std::find(x.experiment.behaviors.begin(), x.experiment.behaviors.end(), "attract") != x.experiment.behaviors.end()) {
    const YAML::Node bc = x.experiment.behavior_config;
    const AttractConfig ac = AttractConfig::from_yaml(bc && bc.IsMap() && bc["attract"] ? bc["attract"] : YAML::Node(), path);
    for (const std::string& wp : {x.experiment.world, x.experiment.validation_world}) {
      const WorldDesc& w = wp == x.experiment.world ? x.world : x.validation_world;
      const bool has_goal = std::any_of(w.models.begin(), w.models.end(), [&](const ModelDesc& m) {
        return m.fiducial_id && (ac.goal_ids.empty() || std::count(ac.goal_ids.begin(), ac.goal_ids.end(), *m.fiducial_id) > 0);
      });
      if (!has_goal)
        throw InputError(path, x.experiment.behaviors_line,
                         "behaviors: attract needs a goal, and the world " + wp + " has no fiducial" +
                             (ac.goal_ids.empty() ? "" : " with one of attract's goal_ids"));
    }
  }
  // a start or waypoint outside the world is an error of the experiment
  const Aabb b = x.world.bounds(0.0);
  for (const auto& d : x.experiment.demonstrations) {
    if (!b.contains_xy(d.start.x, d.start.y))
      throw InputError(path, d.line, "demonstration '" + d.name + "': the start is outside the world's walls");
    for (const auto& w : d.route.waypoints_W)
      if (!b.contains_xy(w.x, w.y))
        throw InputError(path, d.line, "demonstration '" + d.name + "': a waypoint is outside the world's walls");
  }
  // a route through a wall: every leg of every route, at the robot's body height, against the world
  {
    World w(x.world, x.robot_config.physics.world);
    for (const auto& d : x.experiment.demonstrations) {
      Vec2 from = d.start.position();
      for (const auto& to : d.route.waypoints_W) {
        const btVector3 a(btScalar(from.x), btScalar(from.y), btScalar(0.15)), b(btScalar(to.x), btScalar(to.y), btScalar(0.15));
        btCollisionWorld::ClosestRayResultCallback hit(a, b);
        hit.m_collisionFilterGroup = kGroupRobot;
        hit.m_collisionFilterMask = kRayMask;
        w.bullet().rayTest(a, b, hit);
        if (hit.hasHit()) {
          const SurfaceInfo& s = World::surface(hit.m_collisionObject, -1);
          const std::string what = s.model_index >= 0 ? "'" + x.world.models[static_cast<std::size_t>(s.model_index)].name + "'" : "an obstacle";
          throw InputError(path, d.line, "demonstration '" + d.name + "': the route from (" + format_double(from.x) + ", " +
                                             format_double(from.y) + ") to (" + format_double(to.x) + ", " + format_double(to.y) +
                                             ") goes through " + what);
        }
        from = to;
      }
    }
  }
  const Aabb bv = x.validation_world.bounds(0.0);
  for (const auto& s : x.experiment.validation)
    if (!bv.contains_xy(s.start.x, s.start.y))
      throw InputError(path, s.line, "validation start '" + s.name + "' is outside the world's walls");
  check_generalization_widths(x);
  return x;
}

std::uint64_t unit_seed(std::uint64_t experiment_seed, std::size_t demo_index, int rep) {
  Hasher h;
  h.add_u64(experiment_seed);
  h.add_u64(demo_index);
  h.add_u64(static_cast<std::uint64_t>(rep));
  return h.value();
}

namespace {

void add_behaviors(Simulation& sim, const LoadedExperiment& x, const std::vector<double>& weights) {
  const Experiment& e = x.experiment;
  for (std::size_t i = 0; i < e.behaviors.size(); ++i) {
    YAML::Node cfg;
    if (e.behavior_config && e.behavior_config.IsMap() && e.behavior_config[e.behaviors[i]])
      cfg = e.behavior_config[e.behaviors[i]];
    sim.add_behavior(make_behavior(e.behaviors[i], cfg, e.file), weights.empty() ? 1.0 : weights[i]);
  }
}

thread_local std::unique_ptr<Renderer> t_renderer;
Renderer& thread_renderer() {
  if (!t_renderer) t_renderer = std::make_unique<Renderer>();
  return *t_renderer;
}

}  // namespace

void preload_snapshot_inputs(const LoadedExperiment& x) {
  load_osmesa();
  auto load = [](const std::vector<VisualDesc>& visuals) {
    for (const auto& v : visuals)
      if (v.geometry.type == GeometryType::kMesh) load_mesh(v.geometry.mesh_path);
  };
  for (const auto& link : x.robot.links) load(link.visuals);
  for (const WorldDesc* w : {&x.world, &x.validation_world})
    for (const auto& m : w->models)
      for (const auto& l : m.links) load(l.visuals);
}

std::size_t demonstration_index(const Experiment& e, const std::string& name, const std::string& path) {
  for (std::size_t i = 0; i < e.demonstrations.size(); ++i)
    if (e.demonstrations[i].name == name) return i;
  std::string names;
  for (const auto& d : e.demonstrations) names += (names.empty() ? "" : ", ") + d.name;
  throw InputError("--demo", 0, "no demonstration '" + name + "' in " + path + " (it has " + names + ")");
}

std::unique_ptr<Simulation> demonstration_simulation(const LoadedExperiment& x, std::size_t demo_index, std::uint64_t seed,
                                                     std::unique_ptr<JoystickSource> source, bool perception) {
  const Experiment& e = x.experiment;
  const Demonstration& d = e.demonstrations[demo_index];
  auto sim = std::make_unique<Simulation>(x.world, x.robot, x.robot_config, d.start, seed);
  add_behaviors(*sim, x, {});
  sim->command_joystick(std::move(source));
  sim->enable_recording();
  if (perception) sim->enable_perception_log();
  LearnerConfig lc = e.learning;
  lc.seed = seed;
  sim->enable_learning(lc);
  sim->set_duration(d.max_duration_s);
  return sim;
}

DemoResult demonstration_result(const LoadedExperiment& x, std::size_t demo_index, int rep, Simulation& sim, bool snapshot,
                                bool perception, bool no_usable_is_no_estimate) {
  const Experiment& e = x.experiment;
  const Demonstration& d = e.demonstrations[demo_index];
  std::optional<PartTimer> timer(std::in_place, Part::kDemonstration);
  DemoResult r;
  r.demo = d.name;
  r.rep = rep;
  r.seed = unit_seed(e.seed, demo_index, rep);
  r.arrived = sim.end_reason() == EndReason::kSourceFinished;
  r.outcome = sim.outcome();
  r.trajectory = sim.trajectory();
  r.recording_csv = sim.recording()->text();
  r.joystick_csv = sim.joystick_log()->to_csv();
  if (perception) {
    r.perception_csv = sim.perception_csv();
    r.perception_json = sim.perception_json().dump(1) + "\n";
  }
  timer.reset();
  {
    const PartTimer learning(Part::kLearning);
    for (const Method m : e.methods) {
      if (!no_usable_is_no_estimate) {
        r.learned.push_back(sim.learner()->finish(m));
        continue;
      }
      try {
        r.learned.push_back(sim.learner()->finish(m));
      } catch (const RunError& err) {
        LearnResult none;
        none.method = m;
        none.names = e.behaviors;
        none.weights.assign(e.behaviors.size(), std::numeric_limits<double>::quiet_NaN());
        none.weights[0] = 1.0;
        none.spread.assign(e.behaviors.size(), std::numeric_limits<double>::quiet_NaN());
        none.estimated = false;
        none.no_estimate = err.what();
        r.learned.push_back(std::move(none));
      }
    }
    // what each weight is known to (learning/identifiability.h); with two behaviors J's axis is the
    // same for every method, so it is computed once
    const std::vector<Record>& records = sim.learner()->records();
    for (std::size_t i = 0; i < r.learned.size(); ++i) {
      if (e.behaviors.size() == 2 && i > 0) r.learned[i].identifiability = r.learned[0].identifiability;
      else identify(r.learned[i], records, e.learning);
    }
  }
  timer.emplace(Part::kDemonstration);
  if (snapshot) {
    SimulationScene scene(x.world);
    r.snapshot = overhead_snapshot_of(sim, scene, thread_renderer(),
                                      e.name + " demonstration " + d.name + " rep " + std::to_string(rep + 1),
                                      overhead_px_per_m_to_fit(x.world, x.snapshot_width_px, 0));
  }
  return r;
}

DemoResult run_demonstration(const LoadedExperiment& x, std::size_t demo_index, int rep, bool snapshot, bool perception,
                             const std::function<void(Simulation&)>& before_step) {
  const Experiment& e = x.experiment;
  const Demonstration& d = e.demonstrations[demo_index];
  std::optional<PartTimer> timer(std::in_place, Part::kDemonstration);
  const std::uint64_t seed = unit_seed(e.seed, demo_index, rep);
  const std::unique_ptr<Simulation> simulation = demonstration_simulation(
      x, demo_index, seed,
      std::make_unique<ScriptedTeacher>(d.route, d.teacher, x.robot_config.teleop, x.robot_config.physics.control_period_s,
                                        seed ^ 0x7eac4e5ull),
      perception);
  Simulation& sim = *simulation;
  if (before_step) {
    while (sim.end_reason() == EndReason::kRunning) {
      before_step(sim);
      sim.step();
    }
    before_step(sim);
  } else {
    // the scripted teacher reads the pose only; a perception log or a sonar behavior keeps the ring
    sim.skip_unread_sonar();
    sim.run();
  }
  kill_point("demo");  // tests of --resume: killed with a demonstration simulated, nothing of it written
  // a teacher who drove the robot out of the world or over gave no demonstration to learn from
  if (sim.end_reason() == EndReason::kLeftWorld || sim.end_reason() == EndReason::kTippedOver)
    throw RunError(e.name + " demonstration '" + d.name + "' rep " + std::to_string(rep + 1) + ": " + sim.end_message() +
                   " while the teacher drove route '" + d.name + "'");
  timer.reset();
  return demonstration_result(x, demo_index, rep, sim, snapshot, perception);
}

int Reproduction::successes() const {
  return static_cast<int>(std::count_if(starts.begin(), starts.end(), [](const ReproductionStart& s) { return s.success; }));
}

namespace {

// Arc length along a polyline to the point nearest q on its segments from index `from` to `to`.
double arc_of_nearest(const std::vector<TrajectorySample>& p, const std::vector<double>& s, std::size_t from, std::size_t to, Vec2 q) {
  double best_d = std::numeric_limits<double>::infinity(), best_s = s[from];
  for (std::size_t i = from; i + 1 <= to && i + 1 < p.size(); ++i) {
    const Vec2 a = p[i].X_WR.position(), b = p[i + 1].X_WR.position(), ab = b - a;
    const double len2 = dot(ab, ab);
    const double u = len2 > 0.0 ? std::clamp(dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
    const Vec2 c = a + ab * u;
    const double d = (q - c).norm();
    if (d < best_d) {
      best_d = d;
      best_s = s[i] + u * std::sqrt(len2);
    }
  }
  return best_s;
}

}  // namespace

Reproduction reproduce(const LoadedExperiment& x, const DemoResult& d, const std::vector<double>& weights) {
  const PartTimer timer(Part::kDiagnostics);
  Reproduction r;
  const auto& p = d.trajectory;
  if (p.size() < 2 || !std::all_of(weights.begin(), weights.end(), [](double w) { return std::isfinite(w); })) return r;
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i].X_WR.position() - p[i - 1].X_WR.position()).norm();
  const double t_end = p.back().t_s;
  std::size_t i0 = 0;
  for (int k = 0;; ++k) {
    const double t0 = k * kReproductionEvery_s;
    if (t0 + kReproductionHorizon_s > t_end + 1e-9) break;
    while (i0 + 1 < p.size() && p[i0].t_s < t0 - 1e-9) ++i0;
    std::size_t i1 = i0;
    while (i1 + 1 < p.size() && p[i1].t_s < t0 + kReproductionHorizon_s - 1e-9) ++i1;
    std::size_t window = i1;  // the controller is looked for on the teacher's path up to 10 s on
    while (window + 1 < p.size() && p[window].t_s < t0 + 10.0) ++window;
    Simulation sim(x.world, x.robot, x.robot_config, p[i0].X_WR, d.seed + 9000 + static_cast<std::uint64_t>(k));
    add_behaviors(sim, x, weights);
    sim.skip_unread_sonar();  // the reproduction reads the pose and the contacts only
    sim.command_controller();
    sim.set_start_velocity(p[i0].v_mps, p[i0].omega_radps);
    sim.set_duration(kReproductionHorizon_s);
    sim.run();
    ReproductionStart st;
    st.t_s = p[i0].t_s;
    st.teacher_progress_m = s[i1] - s[i0];
    st.progress_m = arc_of_nearest(p, s, i0, window, sim.pose().position()) - s[i0];
    st.collisions = sim.outcome().collisions;
    st.success = st.progress_m >= kReproductionShare * st.teacher_progress_m && st.collisions == 0;
    r.starts.push_back(st);
  }
  return r;
}

ValidationResult run_validation(const LoadedExperiment& x, const ValidationStart& start, const std::vector<double>& weights,
                                std::uint64_t seed, bool snapshot, bool keep_path,
                                const std::function<void(Simulation&)>& after_step, const Simulation::Controller& controller) {
  const Experiment& e = x.experiment;
  ValidationResult v;
  v.start = start.name;
  v.weights = weights;
  Simulation sim(x.validation_world, x.robot, x.robot_config, start.start, seed);
  add_behaviors(sim, x, weights);
  if (!after_step && !controller) sim.skip_unread_sonar();  // the judge reads the pose and the laser only
  if (controller)
    sim.command_callback(controller);
  else
    sim.command_controller();
  sim.set_stop_when_stalled(true);
  sim.set_duration(e.validation_duration_s);
  v.observed = judge_run(sim, start, after_step);
  // tipping over fails the run
  if (sim.end_reason() == EndReason::kTippedOver)
    throw RunError(e.name + " validation from '" + start.name + "': " + sim.end_message());
  v.outcome = sim.outcome();
  if (keep_path) {
    const auto& tr = sim.trajectory();
    const auto round = [](double a) { return std::round(100.0 * a) / 100.0; };  // to the centimetre
    v.path_m.emplace();
    for (std::size_t i = 0; i < tr.size(); ++i)
      if (i % kValidationPathEvery == 0 || i + 1 == tr.size()) v.path_m->push_back(Vec2{round(tr[i].X_WR.x), round(tr[i].X_WR.y)});
  }
  if (snapshot) {
    SimulationScene scene(x.validation_world);
    v.snapshot = overhead_snapshot_of(sim, scene, thread_renderer(), e.name + " validation from " + start.name,
                                      overhead_px_per_m_to_fit(x.validation_world, x.snapshot_width_px, 0));
  }
  return v;
}

std::size_t validations_per_unit(const Experiment& e) { return e.methods.size() * e.validation.size(); }

std::size_t validation_method(const Experiment& e, std::size_t k) { return k / e.validation.size(); }

ValidationResult run_unit_validation(const LoadedExperiment& x, const std::string& demo, int rep, std::uint64_t demo_seed,
                                     std::size_t k, const std::vector<double>& weights, bool snapshot,
                                     const std::function<void(Simulation&)>& after_step) {
  const Experiment& e = x.experiment;
  const std::size_t m = validation_method(e, k), s = k % e.validation.size();
  const ValidationStart& vs = e.validation[s];
  const PartTimer timer(Part::kValidation);
  // A method that gave no estimate (knee: J flat) has no controller to run: the validation fails.
  const bool estimated = std::all_of(weights.begin(), weights.end(), [](double w) { return std::isfinite(w); });
  const bool keep_path = e.methods[m] == e.default_method;  // the report's trajectory figures
  ValidationResult v;
  if (estimated) {
    v = run_validation(x, vs, weights, demo_seed + 1000 * (m + 1) + s, snapshot, keep_path, after_step);
  } else {
    v.start = vs.name;
    v.weights = weights;
    v.observed = OutcomeKind::kNoEstimate;
  }
  v.demo = demo;
  v.rep = rep;
  v.method = e.methods[m];
  if (keep_path && !v.path_m) v.path_m.emplace();  // no estimate: an empty path
  v.expected = vs.expected(v.demo);
  v.success = v.expected && *v.expected == v.observed;
  return v;
}

UnitResult run_unit(const LoadedExperiment& x, std::size_t demo_index, int rep, bool snapshots) {
  UnitResult u;
  u.demo = run_demonstration(x, demo_index, rep, snapshots);
  const Experiment& e = x.experiment;
  u.demo.reproduction = reproduce(x, u.demo, u.demo.learned[default_method_index(e)].weights);
  u.demo.reproduction.method = e.default_method;
  for (std::size_t k = 0; k < validations_per_unit(e); ++k)
    u.validations.push_back(run_unit_validation(x, u.demo.demo, rep, u.demo.seed, k,
                                                u.demo.learned[validation_method(e, k)].weights, snapshots));
  for (std::size_t i = 0; i < generalizations_per_unit(e); ++i)
    u.generalization.push_back(
        run_unit_generalization(x, u.demo.demo, rep, u.demo.seed, i, u.demo.learned[default_method_index(e)].weights));
  return u;
}

std::vector<std::pair<std::size_t, int>> shard_units(const Experiment& e, int shard_index, int shard_count) {
  std::vector<std::pair<std::size_t, int>> units;
  for (std::size_t d = 0; d < e.demonstrations.size(); ++d)
    for (int r = 0; r < e.repetitions; ++r) {
      const std::size_t index = d * static_cast<std::size_t>(e.repetitions) + static_cast<std::size_t>(r);
      if (static_cast<int>(index % static_cast<std::size_t>(shard_count)) == shard_index) units.emplace_back(d, r);
    }
  return units;
}

}  // namespace fuselab
