// fuselab bench [--json] [--reps N] [--duration S] [--scaling]: the performance figures of docs/performance.md, each
// beside its baseline measured in the same process (docs/performance.md). Timings are wall-clock
// medians over repetitions; nothing here feeds back into a simulation.
#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>
#include <BulletDynamics/MLCPSolvers/btMLCPSolver.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <utility>

#include "app/bench_paper.h"
#include "app/commands.h"
#include "app/common.h"
#include "behaviors/behavior_factory.h"
#include "core/bench_verdict.h"
#include "core/error.h"
#include "core/files.h"
#include "core/format.h"
#include "core/rng.h"
#include "learning/learner_config.h"
#include "render/band_decoder.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "sim/scene_builder.h"
#include "robot/diff_drive.h"
#include "sensors/laser.h"
#include "world/generators.h"
#include "world/sdf_loader.h"

namespace fuselab::app {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A /proc/self/status field in kB, as MB (0 when absent).
double proc_status_mb(const std::string& key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(key + ":", 0) == 0) return std::stod(line.substr(key.size() + 1)) / 1024.0;
  return 0.0;
}

Eigen::Isometry3d isometry(const Pose2& p, double z = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.x, p.y, z);
  return X;
}

// --- the demonstration-like run ------------------------------------------------------------------

struct RunSpec {
  const WorldDesc* world = nullptr;
  const Loaded* in = nullptr;
  RobotConfig config;
  Pose2 start;
  double duration_s = 40.0;
  // kIdentify: Simulation's own camera identification mode (robot config `identification: {mode:
  // camera}`): the PTZ turns and zooms onto each bright laser patch and reads its bands at the camera's
  // frame rate while a look is under way. kContinuous: the bench renders a frame from the camera link
  // at the camera's rate all run long (wide open) and searches it for bands.
  enum class Camera { kOff, kIdentify, kContinuous } camera = Camera::kOff;
  std::uint64_t seed = 1;
};

struct RunFigures {
  double sim_s = 0.0, wall_s = 0.0, setup_s = 0.0;
  double frames = 0.0, ids_decoded = 0.0;  // frames rendered, frames whose bands read an id
  double looks = 0.0, beacons_identified = 0.0;  // identify: finished looks, beacons with a confirmed id
  double frame_scene_s = 0.0, frame_render_s = 0.0, frame_decode_s = 0.0;  // continuous: wall time of each part
  std::vector<std::pair<CameraView, std::vector<SceneItem>>> frame_views;  // continuous: what each frame drew
  double laser_ticks = 0.0, laser_ticks_tilted = 0.0;  // ticks whose laser tilt is past the planar tolerance
  StepPhaseTimes phases;
  std::vector<Pose2> poses;  // ground-truth X_WR per tick
  std::uint64_t hash = 0;
  int solver_fallbacks = 0;  // Dantzig solves that fell back to sequential impulses
};

// Laser 10 Hz, sonar, avoid + wander (the learned controller drives with wander 12, the narrow
// corridor's weight), online learner, recording; the camera as RunSpec::camera says.
RunFigures demo_run(const RunSpec& s, Renderer* renderer) {
  RunFigures f;
  const auto t0 = Clock::now();
  RobotConfig config = s.config;
  config.identification.camera = s.camera == RunSpec::Camera::kIdentify;
  Simulation sim(*s.world, s.in->robot, config, s.start, s.seed);
  sim.add_behavior(make_behavior("avoid", YAML::Node(), "bench"), 1.0);
  sim.add_behavior(make_behavior("wander", YAML::Node(), "bench"), 12.0);
  sim.command_controller();
  sim.enable_recording();
  sim.enable_learning(LearnerConfig{});
  sim.set_duration(s.duration_s);
  sim.enable_phase_timer(true);
  const bool continuous = s.camera == RunSpec::Camera::kContinuous;
  std::unique_ptr<SimulationScene> scene;
  CameraView view;
  Image image;
  const int camera_link = s.in->robot.link_index(config.mounts.camera_link);
  if (continuous) {
    if (camera_link < 0) throw InputError(config.file, 0, "mounts.camera_link: the robot has no link '" + config.mounts.camera_link + "'");
    scene = std::make_unique<SimulationScene>(*s.world);
  }
  const int laser_link = s.in->robot.link_index(config.mounts.laser_link);
  const double frame_period_s = 1.0 / config.camera.frame_rate_hz;
  double next_frame_s = 0.0;
  f.setup_s = seconds_since(t0);

  const auto t1 = Clock::now();
  while (sim.end_reason() == EndReason::kRunning) {
    // the laser scans at the start of a tick: would it fall back to rayTest because the robot is tipped?
    f.laser_ticks += 1;
    f.laser_ticks_tilted += tilt_rad(sim.robot().link_pose(laser_link)) > config.sensors.laser.planar_tilt_tolerance_rad ? 1 : 0;
    sim.step();
    if (continuous && sim.time_s() + 1e-9 >= next_frame_s) {
      next_frame_s += frame_period_s;
      // a frame of the world + robot at its link poses from the camera's optical frame, wide open
      const auto c0 = Clock::now();
      view = CameraView::perspective(camera_pose(sim), config.camera.wide_hfov_rad, config.camera.width, config.camera.height);
      const std::vector<SceneItem>& items = scene->update(sim);
      const auto c1 = Clock::now();
      renderer->render_into(items, view, image);
      const auto c2 = Clock::now();
      const BandReading r = decode_fiducial_bands(image, config.camera.width / 2);
      const auto c3 = Clock::now();
      f.frame_scene_s += std::chrono::duration<double>(c1 - c0).count();
      f.frame_render_s += std::chrono::duration<double>(c2 - c1).count();
      f.frame_decode_s += std::chrono::duration<double>(c3 - c2).count();
      f.frames += 1;
      f.frame_views.emplace_back(view, items);
      f.ids_decoded += r.id >= 0 ? 1 : 0;
    }
  }
  f.wall_s = seconds_since(t1);
  // a benchmark run measures the loop over its whole duration: one that ended early is no figure
  if (!sim.end_message().empty()) throw RunError("bench: " + sim.end_message());
  f.sim_s = sim.time_s();
  f.phases = sim.phase_times();
  if (const CameraIdentifier* id = sim.camera_identifier()) {
    f.frames = id->frames_rendered();
    f.looks = id->looks_finished();
    f.ids_decoded = id->frames_read();
    f.beacons_identified = static_cast<double>(sim.identified_beacons());
  }
  for (const auto& t : sim.trajectory()) f.poses.push_back(t.X_WR);
  f.hash = sim.state_hash();
  f.solver_fallbacks = sim.world().solver_fallbacks();
  return f;
}

// --- the laser against plain rayTest ------------------------------------------------------------

struct LaserFigures {
  double planar_rays_per_s = 0.0, bullet_rays_per_s = 0.0;
  double agree_1mm = 0.0, agree_1cm = 0.0, hit_miss_mismatch = 0.0;  // fractions of the readings
  double max_diff_m = 0.0;  // largest range difference where both hit
};

LaserFigures laser_bench(const WorldDesc& world, const RobotConfig& config, const std::vector<Eigen::Isometry3d>& X_WL,
                         int samples, int reps) {
  World w(world, config.physics.world);
  LaserConfig planar_cfg = config.sensors.laser;
  planar_cfg.samples = samples;
  LaserConfig bullet_cfg = planar_cfg;
  bullet_cfg.use_bullet_raytest = true;
  Laser planar(w, planar_cfg, 7), bullet(w, bullet_cfg, 7);
  LaserScan a, b;
  planar.scan(X_WL.front(), 0.0, a);  // builds the caster's grid outside the timing
  std::vector<double> rp, rb;
  const double rays = static_cast<double>(X_WL.size()) * samples;
  for (int r = 0; r < reps; ++r) {
    auto t0 = Clock::now();
    for (const auto& X : X_WL) planar.scan(X, 0.0, a);
    rp.push_back(rays / seconds_since(t0));
    t0 = Clock::now();
    for (const auto& X : X_WL) bullet.scan(X, 0.0, b);
    rb.push_back(rays / seconds_since(t0));
  }
  // same hits: noise-free lasers, both hit within 1 mm (1 cm) or both miss
  planar_cfg.noise_sigma_m = bullet_cfg.noise_sigma_m = 0.0;
  planar_cfg.range_resolution_m = bullet_cfg.range_resolution_m = 0.0;
  Laser pa(w, planar_cfg, 7), pb(w, bullet_cfg, 7);
  LaserFigures f;
  for (const auto& X : X_WL) {
    pa.scan(X, 0.0, a);
    pb.scan(X, 0.0, b);
    for (std::size_t i = 0; i < a.size(); ++i) {
      const bool ha = a.range_m[i] < a.max_range_m, hb = b.range_m[i] < b.max_range_m;
      const double d = std::abs(a.range_m[i] - b.range_m[i]);
      f.agree_1mm += d <= 1e-3 ? 1 : 0;
      f.agree_1cm += d <= 1e-2 ? 1 : 0;
      f.hit_miss_mismatch += ha != hb ? 1 : 0;
      if (ha && hb) f.max_diff_m = std::max(f.max_diff_m, d);
    }
  }
  f.agree_1mm /= rays;
  f.agree_1cm /= rays;
  f.hit_miss_mismatch /= rays;
  f.planar_rays_per_s = median(rp);
  f.bullet_rays_per_s = median(rb);
  return f;
}

// --- physics: the loaded robot against the same bodies built by hand ----------------------------

struct PhysicsFigures {
  double fuselab_steps_per_s = 0.0, raw_steps_per_s = 0.0;
  double fuselab_distance_m = 0.0, raw_distance_m = 0.0;  // the same drive in both: a sanity check
};

constexpr double kDriveV_mps = 0.5, kDriveOmega_radps = 0.3;

// fuselab: World (ground only) + Robot from the URDF + DiffDrive at its pre-tick, `steps` steps of dt.
double fuselab_physics(const Loaded& in, int steps, double& distance_m) {
  World w(WorldDesc{}, in.config.physics.world);
  Robot robot(w, in.robot, in.config.build);
  DiffDrive drive(robot, in.config.drive, 1);
  w.set_pre_tick([&drive](double dt) { drive.pre_tick(dt); });
  drive.set_command(kDriveV_mps, kDriveOmega_radps);
  const Eigen::Vector3d p0 = robot.root_pose().translation();
  const auto t0 = Clock::now();
  for (int i = 0; i < steps; ++i) w.step(in.config.physics.dt_s);
  const double wall = seconds_since(t0);
  distance_m = (robot.root_pose().translation() - p0).head<2>().norm();
  return steps / wall;
}

// Plain Bullet: a btDiscreteDynamicsWorld with the same solver (MLCP Dantzig or sequential impulse),
// a ground plane, copies of the robot's rigid bodies (same mass, inertia, child shapes, pose, friction,
// per-part friction table), the same hinges, and hinge motors ramped in a tick callback as DiffDrive does.
struct RawRig {
  const DiffDriveConfig* drive = nullptr;
  double r_m = 0.0, b_m = 0.0, v_set = 0.0, w_set = 0.0;
  btHingeConstraint* left = nullptr;
  btHingeConstraint* right = nullptr;
};

void raw_tick(btDynamicsWorld* world, btScalar dt_f) {
  auto* rig = static_cast<RawRig*>(world->getWorldUserInfo());
  const double dt = dt_f;
  rig->v_set += std::clamp(kDriveV_mps - rig->v_set, -rig->drive->accel_mps2 * dt, rig->drive->accel_mps2 * dt);
  rig->w_set += std::clamp(kDriveOmega_radps - rig->w_set, -rig->drive->rot_accel_radps2 * dt, rig->drive->rot_accel_radps2 * dt);
  const double l = (rig->v_set - rig->w_set * rig->b_m / 2) / rig->r_m, r = (rig->v_set + rig->w_set * rig->b_m / 2) / rig->r_m;
  const btScalar impulse = btScalar(rig->drive->max_wheel_torque_Nm * dt);
  rig->left->enableAngularMotor(true, btScalar(l), impulse);
  rig->right->enableAngularMotor(true, btScalar(r), impulse);
}

double raw_physics(const Loaded& in, int steps, double& distance_m) {
  // the template: the robot as fuselab builds it (shapes, masses, frames are read from it)
  World tw(WorldDesc{}, in.config.physics.world);
  Robot robot(tw, in.robot, in.config.build);
  DiffDrive probe(robot, in.config.drive, 1);
  const WorldConfig& wc = in.config.physics.world;

  btDefaultCollisionConfiguration cc;
  btCollisionDispatcher dispatcher(&cc);
  btDbvtBroadphase broadphase;
  std::unique_ptr<btMLCPSolverInterface> mlcp;
  std::unique_ptr<btConstraintSolver> solver;
  if (wc.solver == WorldConfig::Solver::kDantzig) {
    mlcp = std::make_unique<btDantzigSolver>();
    solver = std::make_unique<btMLCPSolver>(mlcp.get());
  } else {
    solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  }
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, solver.get(), &cc);
  world.setGravity(btVector3(0, 0, btScalar(-wc.gravity_mps2)));
  world.getSolverInfo().m_numIterations = wc.solver_iterations;
  world.getSolverInfo().m_globalCfm = btScalar(wc.global_cfm);
  if (wc.solver == WorldConfig::Solver::kDantzig) world.getSolverInfo().m_minimumSolverBatchSize = 1;
  else if (wc.randomize_solver_order) world.getSolverInfo().m_solverMode |= SOLVER_RANDMIZE_ORDER;
  if (wc.two_friction_directions) world.getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;

  btStaticPlaneShape plane(btVector3(0, 0, 1), 0);
  SurfaceTable ground_table;
  ground_table.parts.push_back(SurfaceInfo{});
  btCollisionObject ground;
  ground.setCollisionShape(&plane);
  ground.setFriction(btScalar(wc.ground_friction));
  ground.setUserPointer(&ground_table);
  world.addCollisionObject(&ground, kGroupFloor, kGroupDynamic | kGroupRobot);

  std::vector<std::unique_ptr<btCompoundShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btHingeConstraint>> hinges;
  for (btRigidBody* src : robot.bodies()) {
    const auto* c = static_cast<const btCompoundShape*>(src->getCollisionShape());
    auto compound = std::make_unique<btCompoundShape>(true);
    for (int k = 0; k < c->getNumChildShapes(); ++k)
      compound->addChildShape(c->getChildTransform(k), const_cast<btCollisionShape*>(c->getChildShape(k)));
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(1.0) / src->getInvMass(), nullptr, compound.get(), src->getLocalInertia());
    info.m_startWorldTransform = src->getWorldTransform();
    info.m_friction = src->getFriction();
    auto rb = std::make_unique<btRigidBody>(info);
    rb->setActivationState(DISABLE_DEACTIVATION);
    rb->setUserPointer(src->getUserPointer());
    rb->setCollisionFlags(rb->getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    world.addRigidBody(rb.get(), kGroupRobot, kGroupStatic | kGroupDynamic | kGroupFloor);
    shapes.push_back(std::move(compound));
    bodies.push_back(std::move(rb));
  }
  auto copy_of = [&](const btRigidBody& b) -> btRigidBody& {
    for (std::size_t i = 0; i < robot.bodies().size(); ++i)
      if (robot.bodies()[i] == &b) return *bodies[i];
    throw RunError("bench: a hinge joins a body that is not the robot's");
  };
  RawRig rig;
  rig.drive = &in.config.drive;
  rig.r_m = probe.wheel_radius_m();
  rig.b_m = probe.wheel_separation_m();
  const btRigidBody* left_wheel = robot.body_of_link(in.robot.joints[static_cast<std::size_t>(in.robot.joint_index(in.config.drive.left_wheel_joint))].child);
  const btRigidBody* right_wheel = robot.body_of_link(in.robot.joints[static_cast<std::size_t>(in.robot.joint_index(in.config.drive.right_wheel_joint))].child);
  for (int i = 0; i < tw.bullet().getNumConstraints(); ++i) {
    auto* h = dynamic_cast<btHingeConstraint*>(tw.bullet().getConstraint(i));
    if (!h) throw RunError("bench: the robot has a joint that is not a hinge; plain-Bullet rig covers hinges only");
    auto copy = std::make_unique<btHingeConstraint>(copy_of(h->getRigidBodyA()), copy_of(h->getRigidBodyB()), h->getAFrame(),
                                                    h->getBFrame(), false);
    if (h->hasLimit()) copy->setLimit(h->getLowerLimit(), h->getUpperLimit());
    world.addConstraint(copy.get(), true);
    if (&h->getRigidBodyA() == left_wheel) rig.left = copy.get();
    if (&h->getRigidBodyA() == right_wheel) rig.right = copy.get();
    hinges.push_back(std::move(copy));
  }
  if (!rig.left || !rig.right) throw RunError("bench: the plain-Bullet rig found no wheel hinges");
  world.setInternalTickCallback(&raw_tick, &rig, true);

  const btVector3 p0 = bodies.front()->getCenterOfMassPosition();
  const auto t0 = Clock::now();
  for (int i = 0; i < steps; ++i) world.stepSimulation(btScalar(in.config.physics.dt_s), 0, btScalar(in.config.physics.dt_s));
  const double wall = seconds_since(t0);
  const btVector3 d = bodies.front()->getCenterOfMassPosition() - p0;
  distance_m = std::hypot(double(d.x()), double(d.y()));

  for (auto& h : hinges) world.removeConstraint(h.get());
  for (auto& b : bodies) world.removeRigidBody(b.get());
  world.removeCollisionObject(&ground);
  return steps / wall;
}

PhysicsFigures physics_bench(const Loaded& in, int steps, int reps) {
  PhysicsFigures f;
  std::vector<double> a, b;
  for (int r = 0; r < reps; ++r) {  // interleaved, so that machine noise hits both alike
    a.push_back(fuselab_physics(in, steps, f.fuselab_distance_m));
    b.push_back(raw_physics(in, steps, f.raw_distance_m));
  }
  f.fuselab_steps_per_s = median(a);
  f.raw_steps_per_s = median(b);
  return f;
}

// --- camera frames ------------------------------------------------------------------------------

double camera_fps(Renderer& renderer, const std::vector<SceneItem>& scene, const Eigen::Isometry3d& X_WC, double hfov_rad,
                  int width, int height, int frames, int reps) {
  const CameraView v = CameraView::perspective(X_WC, hfov_rad, width, height);
  Image img;
  renderer.render_into(scene, v, img);  // uploads the meshes outside the timing
  std::vector<double> fps;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    for (int i = 0; i < frames; ++i) renderer.render_into(scene, v, img);
    fps.push_back(frames / seconds_since(t0));
  }
  return median(fps);
}

// --- JSON helpers --------------------------------------------------------------------------------

nlohmann::json phases_json(const std::vector<RunFigures>& runs) {
  nlohmann::json j = nlohmann::json::object();
  for (int p = 0; p < StepPhaseTimes::kCount; ++p) {
    std::vector<double> ms;
    for (const auto& r : runs) ms.push_back(1e3 * r.phases.seconds[p] / r.sim_s);
    j[StepPhaseTimes::name(p)] = median(ms);
  }
  return j;
}

struct RtfFigures {
  double rtf = 0.0, setup_s = 0.0, sim_s = 0.0;
  std::vector<RunFigures> runs;
};

// The medians of runs already made.
RtfFigures summary_of(std::vector<RunFigures> runs) {
  RtfFigures f;
  f.runs = std::move(runs);
  std::vector<double> rtf, setup;
  for (const RunFigures& r : f.runs) {
    rtf.push_back(r.sim_s / r.wall_s);
    setup.push_back(r.setup_s);
  }
  f.rtf = median(rtf);
  f.setup_s = median(setup);
  f.sim_s = f.runs.front().sim_s;
  return f;
}

RtfFigures rtf_of(const RunSpec& spec, Renderer* renderer, int reps) {
  std::vector<RunFigures> runs;
  for (int r = 0; r < reps; ++r) runs.push_back(demo_run(spec, renderer));
  return summary_of(std::move(runs));
}

// Runs `jobs` demonstration runs at once, one per worker process, as `fuselab paper --jobs` does
// (threads would share the process-wide lock around Bullet's Dantzig solve, world.cpp); returns
// simulated seconds per wall second, all together.
double parallel_throughput(const RunSpec& spec, int jobs) {
  std::fflush(nullptr);
  const auto t0 = Clock::now();
  std::vector<std::pair<pid_t, int>> workers;  // pid, read end of its pipe
  for (int j = 0; j < jobs; ++j) {
    int fd[2];
    if (::pipe(fd) != 0) throw RunError(std::string("bench: cannot make a pipe: ") + std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) throw RunError(std::string("bench: cannot start a worker process: ") + std::strerror(errno));
    if (pid == 0) {
      ::close(fd[0]);
      double sim_s = -1.0;
      try {
        sim_s = demo_run(spec, nullptr).sim_s;
      } catch (...) {
      }
      const ssize_t n = ::write(fd[1], &sim_s, sizeof sim_s);
      ::_exit(n == static_cast<ssize_t>(sizeof sim_s) && sim_s >= 0.0 ? 0 : 1);
    }
    ::close(fd[1]);
    workers.emplace_back(pid, fd[0]);
  }
  double sim = 0.0;
  bool ok = true;
  for (const auto& [pid, fd] : workers) {
    double sim_s = -1.0;
    ok = ok && ::read(fd, &sim_s, sizeof sim_s) == static_cast<ssize_t>(sizeof sim_s) && sim_s >= 0.0;
    ::close(fd);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    ok = ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
    sim += sim_s;
  }
  const double wall = seconds_since(t0);
  if (!ok) throw RunError("bench: a parallel run's worker process failed");
  return sim / wall;
}

void print_table(const nlohmann::json& j) {
  std::cout << "FuseLab bench (medians of " << j["settings"]["reps"] << " repetitions)\n";
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.value().is_object() || it.value().is_array()) continue;
    std::cout << "  " << it.key() << ": " << it.value() << "\n";
  }
  std::cout << "  phase cost per simulated second (ms): ";
  for (auto it = j["phase_ms_per_sim_s"].begin(); it != j["phase_ms_per_sim_s"].end(); ++it)
    std::cout << it.key() << " " << format_double(std::round(it.value().get<double>() * 1000) / 1000) << "  ";
  std::cout << "\n";
  if (j.contains("scaling")) std::cout << "  scaling: " << j["scaling"].dump() << "\n";
  if (j.contains("paper_reps20_jobs2")) {
    const auto& p = j["paper_reps20_jobs2"];
    std::cout << "  fuselab paper --reps 20 --jobs 2: " << format_double(std::round(p["wall_s"].get<double>() * 10) / 10)
              << " s wall; process time by part (s): ";
    for (const auto& [k, v] : p["process_s"].items()) std::cout << k << " " << format_double(std::round(v.get<double>() * 10) / 10) << "  ";
    std::cout << "\n";
  }
}

}  // namespace

void register_bench(CLI::App& app, Action& action) {
  CLI::App* c = app.add_subcommand("bench", "performance figures beside their plain-Bullet baselines (docs/performance.md); exits 1 after printing them "
                                     "when the run's repetitions, or the camera-on and camera-off runs, ended in different states");
  static bool json = false, scaling = false;
  static int reps = 5;
  static double duration = 40.0;
  static std::string world, start = "0.5,-3,0", camera_start = "0.6,0,0";
  static RobotOptions ro;
  c->add_flag("--json", json, "print JSON");
  c->add_option("--reps", reps, "repetitions of each measurement (default 5); medians are reported");
  c->add_option("--duration", duration, "simulated seconds of the demonstration-like run (default 40)");
  c->add_option("--world", world, "world of the run (default worlds/scenario1.sdf)");
  c->add_option("--start", start, "start pose X,Y,YAW_DEG (default 0.5,-3,0: the narrow corridor's mouth)");
  c->add_option("--camera-start", camera_start,
                 "start pose of the camera-identification run (default 0.6,0,0: the medium corridor's mouth, facing the goal beacon)");
  c->add_flag("--scaling", scaling, "also measure how the figures grow: laser samples, obstacles, run length, jobs");
  static bool paper = false;
  c->add_flag("--paper", paper, "also time fuselab paper --reps 20 --jobs 2 (about a minute), split by part");
  ro.add_to(*c);
  c->callback([&action] {
    action = [] {
      if (reps < 1 || reps > 1000) throw InputError("--reps", 0, "must be 1..1000");
      if (!(duration > 0) || duration > 1e5) throw InputError("--duration", 0, "must be > 0 s");
      const Pose2 start_pose = parse_pose(start, "--start"), camera_start_pose = parse_pose(camera_start, "--camera-start");
      const std::string world_path = world.empty() ? (data_dir() / "worlds" / "scenario1.sdf").string() : world;
      set_stage("loading the inputs");
      const Loaded in = load_inputs(world_path, ro);
      const Aabb bounds = in.world.bounds();
      if (!bounds.contains_xy(start_pose.x, start_pose.y)) throw InputError("--start", 0, "the start is outside the world's bounds");
      if (!bounds.contains_xy(camera_start_pose.x, camera_start_pose.y))
        throw InputError("--camera-start", 0, "the start is outside the world's bounds");
      set_stage("benchmarking");

      nlohmann::json j;
      if (paper) {
        set_stage("timing fuselab paper --reps 20 --jobs 2");
        j["paper_reps20_jobs2"] = paper_timing(20, 2);
        set_stage("benchmarking");
      }
      RunSpec spec;
      spec.world = &in.world;
      spec.in = &in;
      spec.config = in.config;
      spec.start = start_pose;
      spec.duration_s = duration;
      spec.seed = ro.seed;

      // 1. the demonstration-like run, camera off (first: its peak memory is one run's)
      const RtfFigures off = rtf_of(spec, nullptr, reps);
      j["rtf"] = off.rtf;
      j["run_sim_s"] = off.sim_s;
      j["run_setup_s"] = off.setup_s;
      j["run_state_hash"] = off.runs.front().hash;
      bool same = true;
      for (const auto& r : off.runs) same = same && r.hash == off.runs.front().hash;
      j["run_repeats_identical"] = same;
      j["run_solver_fallbacks"] = off.runs.front().solver_fallbacks;
      j["phase_ms_per_sim_s"] = phases_json(off.runs);
      j["peak_memory_mb_camera_off"] = proc_status_mb("VmHWM");

      // 2. laser against rayTest at the run's laser poses
      const Eigen::Isometry3d X_RL = [&] {
        World w(WorldDesc{}, in.config.physics.world);
        Robot robot(w, in.robot, in.config.build);
        return robot.root_pose().inverse() * robot.link_pose(in.config.mounts.laser_link);
      }();
      std::vector<Eigen::Isometry3d> X_WL;
      for (const Pose2& p : off.runs.front().poses) X_WL.push_back(isometry(p) * X_RL);
      const LaserFigures lf = laser_bench(in.world, in.config, X_WL, in.config.sensors.laser.samples, reps);
      j["laser_rays_per_s"] = lf.planar_rays_per_s;
      j["bullet_raytest_rays_per_s"] = lf.bullet_rays_per_s;
      j["laser_speedup_over_raytest"] = lf.planar_rays_per_s / lf.bullet_rays_per_s;
      j["laser_raytest_agree_1mm"] = lf.agree_1mm;
      j["laser_raytest_agree_1cm"] = lf.agree_1cm;
      j["laser_raytest_hit_miss_mismatch"] = lf.hit_miss_mismatch;
      j["laser_raytest_max_diff_m"] = lf.max_diff_m;
      j["laser_scans_tilted_fraction"] = off.runs.front().laser_ticks_tilted / off.runs.front().laser_ticks;

      // 3. physics of the loaded robot against plain Bullet
      const PhysicsFigures pf = physics_bench(in, 2000, reps);
      j["physics_steps_per_s"] = pf.fuselab_steps_per_s;
      j["bullet_raw_steps_per_s"] = pf.raw_steps_per_s;
      j["physics_ratio"] = pf.fuselab_steps_per_s / pf.raw_steps_per_s;
      j["physics_drive_distance_m"] = pf.fuselab_distance_m;
      j["bullet_raw_drive_distance_m"] = pf.raw_distance_m;

      // 4. camera: frames per second, then the run with the camera at its rate
      Renderer renderer;
      const std::vector<SceneItem> scene = scene_from_world(in.world);
      const Eigen::Isometry3d X_WC = [&] {
        World w(WorldDesc{}, in.config.physics.world);
        RobotBuildOptions b = in.config.build;
        b.X_W_root = isometry(start_pose);
        Robot robot(w, in.robot, b);
        return robot.link_pose(in.config.mounts.camera_link);
      }();
      j["camera_fps_320x240"] = camera_fps(renderer, scene, X_WC, in.config.camera.wide_hfov_rad, 320, 240, 100, reps);
      j["camera_fps_640x480"] = camera_fps(renderer, scene, X_WC, in.config.camera.wide_hfov_rad, 640, 480, 50, reps);
      // rtf_camera: Simulation's camera identification mode, the camera rendering at its rate only while
      // it reads a beacon the laser found (the way a run with `identification: {mode: camera}` goes)
      // from --camera-start, where the laser sees the goal beacon; beside it the same run camera off, interleaved
      RunSpec cam = spec;
      cam.start = camera_start_pose;
      RunSpec cam_off = cam;
      cam.camera = RunSpec::Camera::kIdentify;
      std::vector<RunFigures> runs_on, runs_off;  // interleaved, so both see the same machine
      for (int r = 0; r < reps; ++r) {
        runs_off.push_back(demo_run(cam_off, nullptr));
        runs_on.push_back(demo_run(cam, nullptr));
      }
      const RtfFigures on = summary_of(std::move(runs_on)), on_off = summary_of(std::move(runs_off));
      j["rtf_camera"] = on.rtf;
      j["rtf_camera_run_camera_off"] = on_off.rtf;  // the same run (--camera-start) without the camera
      j["camera_identify_ms_per_frame_in_run"] =
          on.runs.front().frames > 0 ? 1e3 * (on.sim_s / on.rtf - on_off.sim_s / on_off.rtf) / on.runs.front().frames : 0.0;
      j["run_setup_s_camera"] = on.setup_s;  // includes the Simulation's own Renderer (OSMesa context, shaders)
      j["camera_frames_per_run"] = on.runs.front().frames;
      j["camera_frames_with_id"] = on.runs.front().ids_decoded;  // frames whose bands read an id
      j["camera_looks_per_run"] = on.runs.front().looks;
      j["camera_beacons_identified_per_run"] = on.runs.front().beacons_identified;
      // the camera does not move the robot: the same state at the end as the camera-off run
      j["camera_run_same_state_as_camera_off"] = on.runs.front().hash == on_off.runs.front().hash;
      j["phase_ms_per_sim_s_camera"] = phases_json(on.runs);
      // rtf_camera_continuous: a frame every camera period all run long, rendered and searched by the bench
      RunSpec cont = spec;
      cont.camera = RunSpec::Camera::kContinuous;
      const RtfFigures cf = rtf_of(cont, &renderer, reps);
      const RunFigures& c0 = cf.runs.front();
      j["rtf_camera_continuous"] = cf.rtf;
      j["camera_continuous_frames_per_run"] = c0.frames;
      j["camera_continuous_frames_with_id"] = c0.ids_decoded;
      // what one frame adds to the run (scene of world + robot, render, readback, band search), from the medians
      j["camera_ms_per_frame_in_run"] = 1e3 * (cf.sim_s / cf.rtf - off.sim_s / off.rtf) / c0.frames;
      {
        std::vector<double> sc, re, de;
        for (const auto& r : cf.runs) {
          sc.push_back(1e3 * r.frame_scene_s / r.frames);
          re.push_back(1e3 * r.frame_render_s / r.frames);
          de.push_back(1e3 * r.frame_decode_s / r.frames);
        }
        j["camera_continuous_ms_per_frame"] = {{"scene", median(sc)}, {"render", median(re)}, {"decode", median(de)}};
      }
      j["phase_ms_per_sim_s_camera_continuous"] = phases_json(cf.runs);
      // the run's own frames again, back to back (render only): what the views cost without the run around
      // them, to compare with camera_fps_320x240 (one view, down the corridor from the start pose)
      {
        std::vector<double> fps;
        Image img;
        for (int r = 0; r < reps; ++r) {
          const auto t0 = Clock::now();
          for (const auto& [v, items] : c0.frame_views) renderer.render_into(items, v, img);
          fps.push_back(static_cast<double>(c0.frame_views.size()) / seconds_since(t0));
        }
        j["camera_fps_run_views_back_to_back"] = median(fps);
      }
      j["peak_memory_mb_camera_on"] = proc_status_mb("VmHWM");

      if (scaling) {
        nlohmann::json s;
        for (int n : {181, 361, 721}) {
          RunSpec r = spec;
          r.config.sensors.laser.samples = n;
          const LaserFigures l = laser_bench(in.world, r.config, X_WL, n, reps);
          s["laser_samples"][std::to_string(n)] = {{"rtf", rtf_of(r, nullptr, reps).rtf},
                                                  {"laser_rays_per_s", l.planar_rays_per_s},
                                                  {"bullet_raytest_rays_per_s", l.bullet_rays_per_s}};
        }
        for (int n : {10, 100, 1000}) {
          ArenaOptions a;
          a.obstacles = n;
          a.size_m = n > 500 ? 40.0 : 20.0;
          const WorldDesc arena = parse_sdf_world(generate_arena(a), "arena" + std::to_string(n));
          RunSpec r = spec;
          r.world = &arena;
          r.start = Pose2{0, 0, 0};
          std::vector<Eigen::Isometry3d> poses;
          Rng rng(11);
          for (int k = 0; k < 400; ++k)
            poses.push_back(isometry(Pose2{rng.uniform(-a.size_m / 2 + 0.5, a.size_m / 2 - 0.5),
                                           rng.uniform(-a.size_m / 2 + 0.5, a.size_m / 2 - 0.5), rng.uniform(-3.14, 3.14)}) *
                            X_RL);
          const LaserFigures l = laser_bench(arena, r.config, poses, r.config.sensors.laser.samples, reps);
          s["arena_obstacles"][std::to_string(n)] = {{"rtf", rtf_of(r, nullptr, reps).rtf},
                                                    {"laser_rays_per_s", l.planar_rays_per_s},
                                                    {"bullet_raytest_rays_per_s", l.bullet_rays_per_s},
                                                    {"laser_raytest_agree_1cm", l.agree_1cm}};
        }
        for (double d : {10.0, 40.0, 160.0}) {
          RunSpec r = spec;
          r.duration_s = d;
          const RtfFigures f = rtf_of(r, nullptr, reps);
          s["run_length_s"][format_double(d)] = {{"rtf", f.rtf}, {"setup_s", f.setup_s}};
        }
        for (int jobs : {1, 2, 4}) {
          std::vector<double> t;
          for (int k = 0; k < std::max(1, reps / 2); ++k) t.push_back(parallel_throughput(spec, jobs));
          s["jobs"][std::to_string(jobs)] = {{"sim_s_per_wall_s", median(t)}};
        }
        j["scaling"] = s;
      }

      j["peak_memory_mb_process"] = proc_status_mb("VmHWM");  // the whole bench, scaling runs included
      j["settings"] = {{"world", world_path},
                       {"start", start},
                       {"camera_start", camera_start},
                       {"duration_s", duration},
                       {"reps", reps},
                       {"dt_s", in.config.physics.dt_s},
                       {"control_period_s", in.config.physics.control_period_s},
                       {"solver", in.config.physics.world.solver == WorldConfig::Solver::kDantzig ? "dantzig" : "sequential_impulse"},
                       {"laser_samples", in.config.sensors.laser.samples},
                       {"laser_rate_hz", in.config.sensors.laser.rate_hz},
                       {"sonar_rate_hz", in.config.sensors.sonar.rate_hz},
                       {"camera", {{"width", in.config.camera.width}, {"height", in.config.camera.height}, {"rate_hz", in.config.camera.frame_rate_hz}}},
                       {"behaviors", {{"avoid", 1.0}, {"wander", 12.0}}},
                       {"source", "controller"},
                       {"learner", true},
                       {"recording", true},
                       {"hardware_threads", std::thread::hardware_concurrency()},
                       {"renderer", renderer.gl_info()}};
      j["provenance"] = provenance(in.files, ro.seed);
      if (json) std::cout << j.dump(2) << "\n";
      else print_table(j);
      // The figures first, then the verdict: timings of runs that disagree measured a broken build.
      if (const std::vector<BrokenFigure> broken = broken_figures(j); !broken.empty()) {
        std::cout.flush();
        std::cerr << "fuselab: " << bench_verdict_line(broken) << "\n";
        return 1;
      }
      return 0;
    };
  });
}

}  // namespace fuselab::app
