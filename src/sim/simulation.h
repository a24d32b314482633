#pragma once
/// \file One simulated run: a Bullet world, the robot, its sensors, the behaviors, a command source,
/// an online learner and a recorder, advanced by step().
///
/// Simulation::step() runs one control period, always in this order (docs/architecture.md):
///
///     1. sense        laser (+ intensity) and fiducial finder, sonar ring — each when its period is due
///                     (kTimeTolerance_s, sim/sim_time.h) — and the odometry
///     2. identify     camera mode only (CameraIdentification): after a laser scan, each fiducial takes
///                     the id of a beacon the camera has read, or −1, and an unidentified one is queued
///                     for a look; then the look advances by one control period and the PTZ joints follow
///     3. behave       every active behavior maps the latest perception to a vector in R
///     4. command      joystick source: stick → (v, ω) by the teleop mapping;
///                     controller: Σ wᵢ·vᵢ → (v, ω) by the command mapping; or a fixed (v, ω);
///                     then the mapping's inverse of (v, ω), and the measured pose and speeds
///     5. learn        the online learner takes (behavior vectors, command, its inverse)
///     6. record       one trajectory sample per control tick; when asked, the recording row and the
///                     joystick log's, and the perception row (PerceptionLog)
///     7. actuate      (v, ω) → the drive's target, ramped and turned into wheel motors at every physics tick
///     8. physics      control_period_s / dt_s fixed steps of dt (0.1 s / (1/30 s) = 3 by default; World::step:
///                     stepSimulation(dt, 0)); no wall clock anywhere
///     9. bookkeeping  OutcomeTracker: phase 1's laser scan, if one was taken, against the footprint
///                     (clearance); a non-finite state throws RunError; path length, contacts begun,
///                     the stall and goal tests; then the guards: a robot tipped over or outside the
///                     world's bounds ends the run there, and the trajectory gets one more sample, the
///                     pose where the guard found it; else the goal, a stall (when asked to stop), the
///                     joystick source finished or the duration ends it.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "behaviors/behavior.h"
#include "behaviors/command_mapping.h"
#include "demo/joystick_log.h"
#include "demo/joystick_source.h"
#include "learning/online_learner.h"
#include "learning/recording.h"
#include "robot/diff_drive.h"
#include "robot/robot.h"
#include "sensors/fiducial_finder.h"
#include "sensors/laser.h"
#include "sensors/sonar.h"
#include "sim/camera_identification.h"
#include "sim/outcome_tracker.h"
#include "sim/perception_log.h"
#include "sim/robot_config.h"
#include "world/world.h"

namespace fuselab {

/// Wall-clock seconds spent in each phase of Simulation::step(): a benchmark instrument, off by default.
/// It is the only clock the simulation reads, and nothing the simulation decides depends on it.
/// Phase 2 (identify) is counted in kSense, the camera being a sensor.
struct StepPhaseTimes {
  enum Phase { kSense, kBehave, kCommand, kLearn, kRecord, kActuate, kPhysics, kBookkeeping, kCount };
  /// Lower-case name of a phase ("sense", …, "bookkeeping").
  static const char* name(int phase);
  double seconds[kCount] = {};  ///< per phase, summed over the timed steps (unit: s)
  std::uint64_t steps = 0;      ///< timed steps
};

class Simulation {
 public:
  /// Builds the world and the robot at `start` (ground truth pose of R in W).
  Simulation(const WorldDesc& world, const RobotModel& robot, const RobotConfig& config, const Pose2& start,
             std::uint64_t seed);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // --- set-up -------------------------------------------------------------------------------------
  /// Adds an active behavior with its weight (the controller's fusion weight; in a demonstration
  /// it only predicts). Behaviors keep the order they were added in: the recording's column order.
  void add_behavior(std::unique_ptr<Behavior> behavior, double weight);
  /// The command source: a fixed (v, ω) (unit: m/s, rad/s).
  void command_fixed(double v_mps, double omega_radps);
  /// The command source: a joystick (scripted teacher, timeline, replay, live).
  void command_joystick(std::unique_ptr<JoystickSource> source);
  /// The command source: the learned controller (fusion of the behaviors + the command mapping).
  void command_controller();
  /// A controller of the caller's in place of the fused one: asked every control tick, where the fused
  /// controller would be (after sensing and the behaviors, before the command moves the wheels), for
  /// the (v, ω) of this tick (unit: m/s, rad/s). A command that is not finite throws InputError("controller", …).
  using Controller = std::function<Command(const Simulation&)>;
  void command_callback(Controller controller);
  /// Records one row per tick (recording.csv and joystick.csv columns).
  void enable_recording();
  /// Also keeps the raw perception of every tick (laser ranges and intensities, sonar, fiducials) for
  /// `fuselab learn --recompute` (perception_csv(), perception_json()).
  void enable_perception_log();
  /// perception.csv (PerceptionLog::csv()): t_s, r0..r{N-1} (m), i0..i{N-1}, s0..s{M-1} (m), fiducials
  /// ("id:range_m:bearing_rad;…"); empty without enable_perception_log().
  const std::string& perception_csv() const;
  /// The scan geometry the CSV needs (PerceptionLog::geometry()): laser bearings and max range, sonar
  /// mounts and max range.
  nlohmann::json perception_json() const;
  /// Runs the online learner over the behaviors in their order (reference first).
  void enable_learning(const LearnerConfig& config);
  void set_goal(const Goal& goal) { outcome_.set_goal(goal); }
  /// The goal set_goal gave, if any.
  const std::optional<Goal>& goal() const { return outcome_.goal(); }
  /// Leaves out the sonar ring's scans while nothing reads them: no behavior reads the sonar
  /// (Behavior::reads_sonar) and no perception log is kept. perception().sonar's ranges then stay
  /// empty, so only a run whose callers do not look at them either may ask (the experiments'
  /// validation, generalisation and reproduction runs). The ring draws its noise from its own
  /// stream, so every other reading and the run itself are the same.
  void skip_unread_sonar() { skip_unread_sonar_ = true; }
  /// Ends the run when the robot has stalled (outcome config), as the controller's runs do.
  void set_stop_when_stalled(bool on) { outcome_.set_stop_when_stalled(on); }
  /// Ends the run after this many simulated seconds; without, the run has no duration (unit: s).
  void set_duration(double seconds) { outcome_.set_duration(seconds); }
  /// Starts the robot already driving at (v, omega) (DiffDrive::start_moving): call before the first
  /// step (unit: m/s, rad/s).
  void set_start_velocity(double v_mps, double omega_radps);

  // --- running ------------------------------------------------------------------------------------
  /// One control period (see the file comment). Throws RunError when the state is not finite (the
  /// physics blew up); a robot that tipped over or left the world ends the run instead (end_reason()),
  /// and the trajectory then ends with one more sample: the pose where the guard found it.
  void step();
  /// Takes every sensor reading and behavior vector now, without stepping (fuselab scan): phases 1 and
  /// 3, phase 2's ids without advancing a look, and the scan's clearance for outcome().
  void sense_now();
  /// Steps until the run ends (goal, duration, stall when asked, or the joystick source finished).
  EndReason run();
  EndReason end_reason() const { return outcome_.end(); }
  /// For a run that ended kLeftWorld or kTippedOver: "the robot left the world at t = T s (x X, y Y)"
  /// or "the robot tipped over at …"; "" for any other end.
  std::string end_message() const;
  /// Times every phase of step() with a steady clock from now on (on) or stops (off); resets the sums.
  void enable_phase_timer(bool on);
  /// The phase sums since enable_phase_timer(true).
  const StepPhaseTimes& phase_times() const { return phase_times_; }

  // --- state --------------------------------------------------------------------------------------
  double time_s() const { return time_s_; }
  Pose2 pose() const;  ///< ground-truth X_WR
  double forward_speed_mps() const;
  double turn_rate_radps() const;
  const Perception& perception() const { return perception_; }
  const std::vector<Vec2>& behavior_vectors() const { return vectors_; }
  const std::vector<std::string>& behavior_names() const { return names_; }
  const std::vector<double>& weights() const { return weights_; }
  const Command& last_command() const { return command_; }
  const std::vector<TrajectorySample>& trajectory() const { return trajectory_; }
  Outcome outcome() const;
  const RecordingWriter* recording() const { return recorder_.get(); }
  const JoystickLog* joystick_log() const { return joystick_log_.get(); }
  const OnlineLearner* learner() const { return learner_.get(); }
  /// Camera mode: the PTZ state, the beacons identified so far, the last frame (null in laser mode).
  const PtzCamera* ptz() const { return camera_ ? &camera_->ptz() : nullptr; }
  const CameraIdentifier* camera_identifier() const { return camera_ ? &camera_->identifier() : nullptr; }
  std::size_t identified_beacons() const { return camera_ ? camera_->beacons().size() : 0; }
  World& world() { return *world_; }
  Robot& robot() { return *robot_; }
  const RobotConfig& config() const { return config_; }
  /// Hash of the state rounded to 1e-9 (poses, velocities, time): equal runs give equal hashes.
  std::uint64_t state_hash() const;

 private:
  /// What phase 4 measured for phases 5, 6 and 9: the command mapping's inverse of the command, and the
  /// ground-truth pose and speeds before the physics.
  struct ControlTick {
    std::optional<double> cmd_angle_rad;
    Pose2 X_WR;
    double v_mps = 0.0, omega_radps = 0.0;
  };
  // the phases of step(), in its order
  bool sense();                                // true when the laser scanned
  void identify(bool scanned);                 // camera mode only
  void behave();
  ControlTick command();
  void learn(const ControlTick& tick);
  void record(const ControlTick& tick);
  void physics();
  void bookkeeping(bool scanned, const ControlTick& tick);
  Pose2 planar(const Eigen::Isometry3d& X) const;
  bool in_contact() const;

  RobotConfig config_;
  std::unique_ptr<World> world_;
  std::unique_ptr<Robot> robot_;
  std::unique_ptr<DiffDrive> drive_;
  std::unique_ptr<Laser> laser_;
  std::unique_ptr<FiducialFinder> finder_;
  std::unique_ptr<SonarRing> sonar_;
  int laser_link_ = -1;
  std::vector<int> sonar_links_;
  std::vector<Eigen::Isometry3d> X_W_sonar_;
  double next_laser_s_ = 0.0, next_sonar_s_ = 0.0;
  Perception perception_;
  std::unique_ptr<CameraIdentification> camera_;  // camera identification mode only

  std::vector<std::unique_ptr<Behavior>> behaviors_;
  std::vector<std::string> names_;
  std::vector<double> weights_;
  std::vector<Vec2> vectors_;
  CommandMapping mapping_;

  enum class Source { kFixed, kJoystick, kController, kCallback } source_ = Source::kFixed;
  Controller callback_;
  Command fixed_;
  std::unique_ptr<JoystickSource> joystick_;
  StickAxes axes_{0.0, 0.0};
  Command command_;

  std::unique_ptr<OnlineLearner> learner_;
  std::unique_ptr<RecordingWriter> recorder_;
  std::unique_ptr<JoystickLog> joystick_log_;
  std::vector<TrajectorySample> trajectory_;
  std::optional<PerceptionLog> perception_log_;
  bool skip_unread_sonar_ = false;
  bool sonar_read_ = false;  // a behavior reads the sonar
  std::vector<double> extras_;

  OutcomeTracker outcome_;
  double time_s_ = 0.0;
  bool time_phases_ = false;
  StepPhaseTimes phase_times_;
};

}  // namespace fuselab
