#include "sim/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/angles.h"
#include "core/error.h"
#include "core/format.h"
#include "core/hash.h"
#include "demo/teleop.h"
#include "sim/sim_time.h"

namespace fuselab {
namespace {

Eigen::Isometry3d isometry(const Pose2& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.x, p.y, 0.0);
  return X;
}

double round9(double v) { return std::round(v * 1e9) / 1e9; }

// The phase timer's clock (benchmarks only, see StepPhaseTimes).
class PhaseClock {
 public:
  PhaseClock(bool on, StepPhaseTimes& times) : on_(on), times_(times) {
    if (on_) last_ = std::chrono::steady_clock::now();
  }
  void lap(int phase) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    times_.seconds[phase] += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  bool on_;
  StepPhaseTimes& times_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace

const char* StepPhaseTimes::name(int phase) {
  static const char* const names[kCount] = {"sense", "behave", "command", "learn", "record", "actuate", "physics", "bookkeeping"};
  return phase >= 0 && phase < kCount ? names[phase] : "?";
}

void Simulation::enable_phase_timer(bool on) {
  time_phases_ = on;
  phase_times_ = StepPhaseTimes{};
}

Simulation::Simulation(const WorldDesc& world, const RobotModel& robot, const RobotConfig& config, const Pose2& start,
                       std::uint64_t seed)
    : config_(config),
      world_(std::make_unique<World>(world, config_.physics.world)),
      mapping_(config.controller),
      outcome_(config_.outcome, robot.footprint(), world_->bounds()) {
  Rng seeds(seed);
  RobotBuildOptions build = config_.build;
  build.X_W_root = isometry(start);
  robot_ = std::make_unique<Robot>(*world_, robot, build);
  drive_ = std::make_unique<DiffDrive>(*robot_, config_.drive, seeds.next_u64());
  drive_->reset(start);
  world_->set_pre_tick([this](double dt) { drive_->pre_tick(dt); });

  laser_link_ = robot.link_index(config_.mounts.laser_link);
  if (laser_link_ < 0)
    throw InputError(config_.file, 0, "mounts.laser_link: the robot has no link '" + config_.mounts.laser_link + "'");
  laser_ = std::make_unique<Laser>(*world_, config_.sensors.laser, seeds.next_u64());
  finder_ = std::make_unique<FiducialFinder>(*world_, config_.sensors.fiducial);
  for (int i = 0; i < config_.sensors.sonar.transducers; ++i) {
    const std::string name = config_.mounts.sonar_link_prefix + std::to_string(i);
    const int l = robot.link_index(name);
    if (l < 0) throw InputError(config_.file, 0, "sensors.sonar: the robot has no link '" + name + "'");
    sonar_links_.push_back(l);
  }
  X_W_sonar_.resize(sonar_links_.size());
  sonar_ = std::make_unique<SonarRing>(*world_, config_.sensors.sonar, seeds.next_u64());
  perception_.sonar.mount_R.clear();
  const Eigen::Isometry3d X_WR0 = robot_->root_pose();
  for (int l : sonar_links_) perception_.sonar.mount_R.push_back(planar(X_WR0.inverse() * robot_->link_pose(l)));

  trajectory_.reserve(1024);
  if (config_.identification.camera) camera_ = std::make_unique<CameraIdentification>(world, robot, config_);
}

Simulation::~Simulation() = default;

void Simulation::add_behavior(std::unique_ptr<Behavior> behavior, double weight) {
  sonar_read_ = sonar_read_ || behavior->reads_sonar();
  names_.push_back(behavior->name());
  behaviors_.push_back(std::move(behavior));
  weights_.push_back(weight);
  vectors_.emplace_back();
}

void Simulation::command_fixed(double v, double w) {
  source_ = Source::kFixed;
  fixed_ = Command{v, w};
}

void Simulation::command_joystick(std::unique_ptr<JoystickSource> source) {
  source_ = Source::kJoystick;
  joystick_ = std::move(source);
}

void Simulation::command_controller() { source_ = Source::kController; }

void Simulation::command_callback(Controller controller) {
  source_ = Source::kCallback;
  callback_ = std::move(controller);
}

void Simulation::enable_recording() {
  recorder_ = std::make_unique<RecordingWriter>(names_, std::vector<std::string>{"odom_x_m", "odom_y_m", "odom_yaw_rad"});
  joystick_log_ = std::make_unique<JoystickLog>();
  extras_.assign(3, 0.0);
}

void Simulation::enable_learning(const LearnerConfig& config) { learner_ = std::make_unique<OnlineLearner>(names_, config); }

void Simulation::enable_perception_log() { perception_log_.emplace(); }

const std::string& Simulation::perception_csv() const {
  static const std::string none;
  return perception_log_ ? perception_log_->csv() : none;
}

nlohmann::json Simulation::perception_json() const { return PerceptionLog::geometry(perception_); }

Pose2 Simulation::planar(const Eigen::Isometry3d& X) const {
  const Eigen::Matrix3d R = X.linear();
  return Pose2{X.translation().x(), X.translation().y(), std::atan2(R(1, 0), R(0, 0))};
}

Pose2 Simulation::pose() const { return planar(robot_->root_pose()); }

double Simulation::forward_speed_mps() const {
  const Eigen::Vector3d v = robot_->root_linear_velocity();
  const double yaw = pose().yaw;
  return v.x() * std::cos(yaw) + v.y() * std::sin(yaw);
}

double Simulation::turn_rate_radps() const { return robot_->root_angular_velocity().z(); }

bool Simulation::sense() {
  perception_.time_s = time_s_;
  const bool scanned = time_s_ + kTimeTolerance_s >= next_laser_s_;
  if (scanned) {
    const Eigen::Isometry3d X_WL = robot_->link_pose(laser_link_);
    laser_->scan(X_WL, time_s_, perception_.laser);
    finder_->find(perception_.laser, X_WL, perception_.fiducials);
    next_laser_s_ += 1.0 / config_.sensors.laser.rate_hz;
  }
  const bool sonar_unread = skip_unread_sonar_ && !sonar_read_ && !perception_log_;
  if (!sonar_unread && time_s_ + kTimeTolerance_s >= next_sonar_s_) {
    for (std::size_t k = 0; k < sonar_links_.size(); ++k) X_W_sonar_[k] = robot_->link_pose(sonar_links_[k]);
    sonar_->scan(X_W_sonar_, time_s_, perception_.sonar);
    next_sonar_s_ += 1.0 / config_.sensors.sonar.rate_hz;
  }
  const Odometry& odo = drive_->odometry();
  perception_.odometry = odo.pose;
  perception_.odom_v_mps = odo.v_mps;
  perception_.odom_omega_radps = odo.omega_radps;
  return scanned;
}

void Simulation::identify(bool scanned) {
  if (!camera_) return;
  if (scanned) camera_->identify(perception_.fiducials, perception_.laser.origin_W, pose());
  camera_->update(*robot_, *world_);
}

void Simulation::behave() {
  for (std::size_t i = 0; i < behaviors_.size(); ++i) vectors_[i] = behaviors_[i]->compute(perception_);
}

Simulation::ControlTick Simulation::command() {
  switch (source_) {
    case Source::kFixed:
      command_ = fixed_;
      break;
    case Source::kJoystick: {
      DriveState state{time_s_, pose(), forward_speed_mps(), turn_rate_radps()};
      axes_ = joystick_->next(state);
      const TeleopCommand c = teleop_command(axes_, config_.teleop);
      command_ = Command{c.v_mps, c.omega_radps};
      break;
    }
    case Source::kController: {
      Vec2 f;
      for (std::size_t i = 0; i < vectors_.size(); ++i) f += weights_[i] * vectors_[i];
      command_ = mapping_.map(f);
      break;
    }
    case Source::kCallback:
      command_ = callback_(*this);
      if (!std::isfinite(command_.v_mps) || !std::isfinite(command_.omega_radps))
        throw InputError("controller", 0, "the command (v_mps, omega_radps) must be finite, got (" +
                                               format_double(command_.v_mps) + ", " + format_double(command_.omega_radps) + ")");
      break;
  }
  return ControlTick{mapping_.inverse(command_), pose(), forward_speed_mps(), turn_rate_radps()};
}

void Simulation::learn(const ControlTick& tick) {
  if (learner_) learner_->add(Record{time_s_, command_.v_mps, command_.omega_radps, tick.cmd_angle_rad, vectors_});
}

void Simulation::record(const ControlTick& tick) {
  trajectory_.push_back(TrajectorySample{time_s_, tick.X_WR, tick.v_mps, tick.omega_radps});
  if (recorder_) {
    const Pose2& odo = drive_->odometry().pose;
    extras_[0] = odo.x;
    extras_[1] = odo.y;
    extras_[2] = odo.yaw;
    recorder_->append(RecordingRow{time_s_, tick.X_WR, command_.v_mps, command_.omega_radps, tick.cmd_angle_rad, tick.v_mps,
                                   tick.omega_radps},
                      vectors_, extras_);
    joystick_log_->add(time_s_, axes_);
  }
  if (perception_log_) perception_log_->append(perception_);
}

void Simulation::physics() {
  const int n = config_.physics.substeps();
  for (int i = 0; i < n; ++i) world_->step(config_.physics.dt_s);
  time_s_ = world_->time_s();
}

void Simulation::set_start_velocity(double v_mps, double omega_radps) { drive_->start_moving(v_mps, omega_radps); }

void Simulation::step() {
  PhaseClock clock(time_phases_, phase_times_);
  const bool scanned = sense();  // 1. sense
  identify(scanned);             // 2. identify (camera mode)
  clock.lap(StepPhaseTimes::kSense);
  behave();  // 3. behave
  clock.lap(StepPhaseTimes::kBehave);
  const ControlTick tick = command();  // 4. command
  clock.lap(StepPhaseTimes::kCommand);
  learn(tick);  // 5. learn
  clock.lap(StepPhaseTimes::kLearn);
  record(tick);  // 6. record
  clock.lap(StepPhaseTimes::kRecord);
  drive_->set_command(command_.v_mps, command_.omega_radps);  // 7. actuate
  clock.lap(StepPhaseTimes::kActuate);
  physics();  // 8. physics
  clock.lap(StepPhaseTimes::kPhysics);
  bookkeeping(scanned, tick);  // 9. bookkeeping
  clock.lap(StepPhaseTimes::kBookkeeping);
  if (time_phases_) ++phase_times_.steps;
}

bool Simulation::in_contact() const {
  const btDispatcher* d = world_->bullet().getDispatcher();
  for (int i = 0; i < d->getNumManifolds(); ++i) {
    const btPersistentManifold* m = const_cast<btDispatcher*>(d)->getManifoldByIndexInternal(i);
    const btCollisionObject* a = m->getBody0();
    const btCollisionObject* b = m->getBody1();
    const int ga = a->getBroadphaseHandle()->m_collisionFilterGroup;
    const int gb = b->getBroadphaseHandle()->m_collisionFilterGroup;
    const bool robot_a = ga & kGroupRobot, robot_b = gb & kGroupRobot;
    if (robot_a == robot_b) continue;
    const int other = robot_a ? gb : ga;
    if (other & kGroupFloor) continue;
    for (int k = 0; k < m->getNumContacts(); ++k)
      if (m->getContactPoint(k).getDistance() <= 0.001) return true;
  }
  return false;
}

void Simulation::bookkeeping(bool scanned, const ControlTick& tick) {
  if (scanned) outcome_.observe_scan(perception_.laser, tick.X_WR);  // the robot has not moved since phase 1
  const Eigen::Isometry3d X = robot_->root_pose();
  const Pose2 p = planar(X);
  const bool source_finished = source_ == Source::kJoystick && joystick_->finished();
  const OutcomeTick now{time_s_, p, X.translation().z(), X.linear()(2, 2), in_contact(), source_finished};
  const EndReason verdict = outcome_.observe_tick(now, trajectory_);
  // the guards end the run where they find the robot, which the trajectory's last sample then shows
  if (verdict == EndReason::kTippedOver || verdict == EndReason::kLeftWorld)
    trajectory_.push_back(TrajectorySample{time_s_, p, forward_speed_mps(), turn_rate_radps()});
}

void Simulation::sense_now() {
  next_laser_s_ = next_sonar_s_ = time_s_;
  sense();
  if (camera_) camera_->identify(perception_.fiducials, perception_.laser.origin_W, pose());  // no look: no time passes
  outcome_.observe_scan(perception_.laser, pose());
  behave();
}

std::string Simulation::end_message() const {
  const EndReason end = outcome_.end();
  if (end != EndReason::kLeftWorld && end != EndReason::kTippedOver) return "";
  const Pose2 p = pose();
  return std::string(end == EndReason::kLeftWorld ? "the robot left the world" : "the robot tipped over") + " at t = " +
         format_double(time_s_) + " s (x " + format_double(p.x) + ", y " + format_double(p.y) + ")";
}

EndReason Simulation::run() {
  while (outcome_.end() == EndReason::kRunning) step();
  return outcome_.end();
}

Outcome Simulation::outcome() const { return outcome_.outcome(pose(), time_s_, config_.sensors.laser.max_range_m); }

std::uint64_t Simulation::state_hash() const {
  Hasher h;
  h.add_double(round9(time_s_));
  for (const btRigidBody* b : robot_->bodies()) {
    const btTransform& X = b->getWorldTransform();
    for (int k = 0; k < 3; ++k) h.add_double(round9(X.getOrigin()[k]));
    const btQuaternion q = X.getRotation();
    for (int k = 0; k < 4; ++k) h.add_double(round9(q[k]));
    for (int k = 0; k < 3; ++k) h.add_double(round9(b->getLinearVelocity()[k]));
    for (int k = 0; k < 3; ++k) h.add_double(round9(b->getAngularVelocity()[k]));
  }
  return h.value();
}

}  // namespace fuselab
