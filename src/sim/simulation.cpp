#include "sim/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/angles.h"
#include "core/error.h"
#include "core/format.h"
#include "core/hash.h"
#include "demo/teleop.h"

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
    : config_(config), mapping_(config.controller) {
  Rng seeds(seed);
  world_ = std::make_unique<World>(world, config_.physics.world);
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

  footprint_R_ = robot.footprint();
  trajectory_.reserve(1024);

  if (config_.identification.camera) {
    pan_joint_ = robot.joint_index(config_.mounts.ptz_pan_joint);
    tilt_joint_ = robot.joint_index(config_.mounts.ptz_tilt_joint);
    if (pan_joint_ < 0 || tilt_joint_ < 0)
      throw InputError(config_.file, 0, "identification: camera mode needs the PTZ joints '" + config_.mounts.ptz_pan_joint +
                                            "' and '" + config_.mounts.ptz_tilt_joint + "' in the robot");
    const RobotJoint& pj = robot.joints[static_cast<std::size_t>(pan_joint_)];
    const RobotJoint& tj = robot.joints[static_cast<std::size_t>(tilt_joint_)];
    PtzMount mount;
    mount.X_RP = robot.X_root_link(pj.parent) * pj.X_PJ;
    mount.X_PT = tj.X_PJ;
    ptz_ = std::make_unique<PtzCamera>(config_.camera);
    renderer_ = std::make_unique<Renderer>();
    camera_id_ = std::make_unique<CameraIdentifier>(*ptz_, *renderer_, mount, config_.identification.camera_id);
    camera_scene_ = scene_from_world(world);  // the camera sees the world; its own robot is behind it
  }
}

Simulation::~Simulation() = default;

void Simulation::add_behavior(std::unique_ptr<Behavior> behavior, double weight) {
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

void Simulation::enable_recording() {
  recorder_ = std::make_unique<RecordingWriter>(names_, std::vector<std::string>{"odom_x_m", "odom_y_m", "odom_yaw_rad"});
  joystick_log_ = std::make_unique<JoystickLog>();
  extras_.assign(3, 0.0);
}

void Simulation::enable_learning(const LearnerConfig& config) { learner_ = std::make_unique<OnlineLearner>(names_, config); }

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

void Simulation::sense() {
  const double eps = 1e-9;
  perception_.time_s = time_s_;
  if (time_s_ + eps >= next_laser_s_) {
    const Eigen::Isometry3d X_WL = robot_->link_pose(laser_link_);
    laser_->scan(X_WL, time_s_, perception_.laser);
    finder_->find(perception_.laser, X_WL, perception_.fiducials);
    if (camera_id_) identify();
    next_laser_s_ += 1.0 / config_.sensors.laser.rate_hz;
    // clearance: laser hits against the footprint, in R
    const Pose2 X_WR = pose();
    const LaserScan& s = perception_.laser;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.range_m[i] >= s.max_range_m) continue;
      const Vec2 hit_W = s.origin_W.transform_point(Vec2::polar(s.bearing_rad[i], s.range_m[i]));
      const Vec2 p = X_WR.inverse_transform_point(hit_W);
      const double dx = std::max({footprint_R_.min().x() - p.x, 0.0, p.x - footprint_R_.max().x()});
      const double dy = std::max({footprint_R_.min().y() - p.y, 0.0, p.y - footprint_R_.max().y()});
      min_clearance_m_ = std::min(min_clearance_m_, std::hypot(dx, dy));
    }
  }
  if (time_s_ + eps >= next_sonar_s_) {
    for (std::size_t k = 0; k < sonar_links_.size(); ++k) X_W_sonar_[k] = robot_->link_pose(sonar_links_[k]);
    sonar_->scan(X_W_sonar_, time_s_, perception_.sonar);
    next_sonar_s_ += 1.0 / config_.sensors.sonar.rate_hz;
  }
  const Odometry& odo = drive_->odometry();
  perception_.odometry = odo.pose;
  perception_.odom_v_mps = odo.v_mps;
  perception_.odom_omega_radps = odo.omega_radps;
}

void Simulation::command() {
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
  }
}

void Simulation::set_start_velocity(double v_mps, double omega_radps) { drive_->start_moving(v_mps, omega_radps); }

void Simulation::step() {
  PhaseClock clock(time_phases_, phase_times_);
  // 1. sense
  sense();
  clock.lap(StepPhaseTimes::kSense);
  if (camera_id_) update_camera();
  // 2. behave
  for (std::size_t i = 0; i < behaviors_.size(); ++i) vectors_[i] = behaviors_[i]->compute(perception_);
  clock.lap(StepPhaseTimes::kBehave);
  // 3. command
  command();
  const std::optional<double> angle = mapping_.inverse(command_);
  const Pose2 X_WR = pose();
  const double v_meas = forward_speed_mps(), w_meas = turn_rate_radps();
  clock.lap(StepPhaseTimes::kCommand);
  // 4. learn
  if (learner_) learner_->add(Record{time_s_, command_.v_mps, command_.omega_radps, angle, vectors_});
  clock.lap(StepPhaseTimes::kLearn);
  // 5. record
  trajectory_.push_back(TrajectorySample{time_s_, X_WR, v_meas, w_meas});
  if (recorder_) {
    const Pose2& odo = drive_->odometry().pose;
    extras_[0] = odo.x;
    extras_[1] = odo.y;
    extras_[2] = odo.yaw;
    recorder_->append(RecordingRow{time_s_, X_WR, command_.v_mps, command_.omega_radps, angle, v_meas, w_meas}, vectors_,
                      extras_);
    joystick_log_->add(time_s_, axes_);
  }
  if (perception_log_) {
    const LaserScan& l = perception_.laser;
    if (perception_csv_.empty()) {
      perception_csv_ = "t_s";
      for (std::size_t i = 0; i < l.size(); ++i) perception_csv_ += ",r" + std::to_string(i);
      for (std::size_t i = 0; i < l.size(); ++i) perception_csv_ += ",i" + std::to_string(i);
      for (std::size_t i = 0; i < perception_.sonar.range_m.size(); ++i) perception_csv_ += ",s" + std::to_string(i);
      perception_csv_ += ",fiducials\n";
    }
    append_double(perception_csv_, time_s_);
    for (double r : l.range_m) perception_csv_ += ',', append_double(perception_csv_, r);
    for (double r : l.intensity) perception_csv_ += ',', append_double(perception_csv_, r);
    for (double r : perception_.sonar.range_m) perception_csv_ += ',', append_double(perception_csv_, r);
    perception_csv_ += ',';
    for (std::size_t k = 0; k < perception_.fiducials.size(); ++k) {
      const FiducialDetection& f = perception_.fiducials[k];
      if (k) perception_csv_ += ';';
      perception_csv_ += std::to_string(f.id) + ':';
      append_double(perception_csv_, f.range_m);
      perception_csv_ += ':';
      append_double(perception_csv_, f.bearing_rad);
    }
    perception_csv_ += '\n';
  }
  clock.lap(StepPhaseTimes::kRecord);
  // 6. actuate
  drive_->set_command(command_.v_mps, command_.omega_radps);
  clock.lap(StepPhaseTimes::kActuate);
  // 7. physics
  const int n = config_.physics.substeps();
  for (int i = 0; i < n; ++i) world_->step(config_.physics.dt_s);
  time_s_ = world_->time_s();
  clock.lap(StepPhaseTimes::kPhysics);
  bookkeeping();
  clock.lap(StepPhaseTimes::kBookkeeping);
  if (time_phases_) ++phase_times_.steps;
}

void Simulation::identify() {
  const Pose2 X_WR = pose();
  for (FiducialDetection& det : perception_.fiducials) {
    const Vec2 p_W = perception_.laser.origin_W.transform_point(Vec2::polar(det.bearing_rad, det.range_m));
    int id = -1;
    for (const Beacon& b : identified_)
      if ((b.p_W - p_W).norm() <= config_.identification.match_radius_m) id = b.id;
    det.id = id;
    det.id_from_camera = id >= 0;
    if (id < 0 && !pending_ && !camera_id_->busy()) {
      // the identifier wants the patch in R
      const Vec2 p_R = X_WR.inverse_transform_point(p_W);
      FiducialDetection req = det;
      req.bearing_rad = p_R.angle();
      req.range_m = p_R.norm();
      camera_id_->request(req);
      pending_p_W_ = p_W;
      pending_ = true;
    }
  }
}

void Simulation::update_camera() {
  camera_id_->update(config_.physics.control_period_s, camera_scene_, robot_->root_pose());
  for (const CameraIdResult& r : camera_id_->take_results()) {
    if (r.confident && r.detection.id >= 0) identified_.push_back(Beacon{pending_p_W_, r.detection.id});
    pending_ = false;
  }
  robot_->set_kinematic_position(pan_joint_, ptz_->pan_rad());
  robot_->set_kinematic_position(tilt_joint_, ptz_->tilt_rad());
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

void Simulation::bookkeeping() {
  const Pose2 p = pose();
  const Eigen::Isometry3d X = robot_->root_pose();
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw) || !std::isfinite(X.translation().z()))
    throw RunError("the simulation state is not finite at t = " + format_double(time_s_) + " s (physics blew up)");
  if (!trajectory_.empty()) {
    const Pose2& q = trajectory_.back().X_WR;
    distance_m_ += std::hypot(p.x - q.x, p.y - q.y);
  }
  const bool touching = in_contact();
  if (touching && !touching_) ++collisions_;
  touching_ = touching;
  if (touching) min_clearance_m_ = 0.0;

  // stall: moved less than stall_distance in the last stall_window (ticks recorded at the start of each step)
  stalled_ = false;
  if (time_s_ >= config_.outcome.stall_window_s - 1e-9) {
    double far = 0.0;
    for (auto it = trajectory_.rbegin(); it != trajectory_.rend(); ++it) {
      if (time_s_ - it->t_s > config_.outcome.stall_window_s + 1e-9) break;
      far = std::max(far, std::hypot(p.x - it->X_WR.x, p.y - it->X_WR.y));
    }
    stalled_ = far < config_.outcome.stall_distance_m;
  }
  if (goal_ && std::hypot(p.x - goal_->xy_W.x, p.y - goal_->xy_W.y) <= goal_->radius_m) reached_goal_ = true;

  // the guards end the run where they find the robot, which the trajectory's last sample then shows
  const bool tipped = X.linear()(2, 2) < std::cos(config_.outcome.tip_angle_rad);
  const bool outside = !world_->bounds().contains_xy(p.x, p.y);
  if (tipped || outside) trajectory_.push_back(TrajectorySample{time_s_, p, forward_speed_mps(), turn_rate_radps()});

  if (tipped) end_ = EndReason::kTippedOver;
  else if (outside) end_ = EndReason::kLeftWorld;
  else if (reached_goal_) end_ = EndReason::kGoal;
  else if (stop_when_stalled_ && stalled_) end_ = EndReason::kStalled;
  else if (source_ == Source::kJoystick && joystick_->finished()) end_ = EndReason::kSourceFinished;
  else if (time_s_ >= duration_s_ - 1e-9) end_ = EndReason::kDuration;
}

void Simulation::sense_now() {
  next_laser_s_ = next_sonar_s_ = time_s_;
  sense();
  for (std::size_t i = 0; i < behaviors_.size(); ++i) vectors_[i] = behaviors_[i]->compute(perception_);
}

nlohmann::json Simulation::perception_json() const {
  nlohmann::json j;
  j["laser"] = {{"bearing_rad", perception_.laser.bearing_rad}, {"max_range_m", perception_.laser.max_range_m}};
  nlohmann::json mounts = nlohmann::json::array();
  for (const Pose2& m : perception_.sonar.mount_R) mounts.push_back({m.x, m.y, m.yaw});
  j["sonar"] = {{"mount_R", mounts}, {"max_range_m", perception_.sonar.max_range_m}};
  return j;
}

const char* end_reason_name(EndReason r) {
  switch (r) {
    case EndReason::kRunning: return "running";
    case EndReason::kGoal: return "goal";
    case EndReason::kDuration: return "duration";
    case EndReason::kStalled: return "stalled";
    case EndReason::kSourceFinished: return "source_finished";
    case EndReason::kLeftWorld: return "left_world";
    case EndReason::kTippedOver: return "tipped_over";
  }
  return "running";
}

std::string Simulation::end_message() const {
  if (end_ != EndReason::kLeftWorld && end_ != EndReason::kTippedOver) return "";
  const Pose2 p = pose();
  return std::string(end_ == EndReason::kLeftWorld ? "the robot left the world" : "the robot tipped over") + " at t = " +
         format_double(time_s_) + " s (x " + format_double(p.x) + ", y " + format_double(p.y) + ")";
}

EndReason Simulation::run() {
  while (end_ == EndReason::kRunning) step();
  return end_;
}

Outcome Simulation::outcome() const {
  Outcome o;
  o.reached_goal = reached_goal_;
  o.stalled = stalled_;
  o.final_pose = pose();
  o.distance_m = distance_m_;
  o.duration_s = time_s_;
  o.collisions = collisions_;
  o.min_clearance_m = min_clearance_m_ > 1e299 ? config_.sensors.laser.max_range_m : min_clearance_m_;
  o.end = end_;
  return o;
}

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
