#pragma once
/// \file The behavior interface: a pure function of the perception snapshot to one vector in the
/// robot frame R (x forward, y left). Behaviors predict; they never command motors. Fusion
/// (fusion.h) weighs and adds their vectors, the command mapping (command_mapping.h) turns the sum
/// into (v, ω).
#include <cstdint>
#include <string>

#include "core/vec2.h"
#include "sensors/perception.h"

namespace fuselab {

/// A schema-based behavior: one potential-field vector per perception snapshot.
class Behavior {
 public:
  /// \param name the behavior's name as used in `--behaviors` and recordings ("avoid", "wander", ...)
  explicit Behavior(std::string name) : name_(std::move(name)) {}
  virtual ~Behavior() = default;
  Behavior(const Behavior&) = delete;
  Behavior& operator=(const Behavior&) = delete;

  /// The behavior's vector v_R for this snapshot, in the robot frame R (unit: dimensionless field
  /// strength). The zero vector when the behavior is inactive.
  virtual Vec2 compute(const Perception& perception) = 0;
  /// Restarts any internal state from `seed` (only stateful behaviors such as `random` use it).
  virtual void reset(std::uint64_t seed) { (void)seed; }
  /// Whether compute() reads perception.sonar (Simulation::skip_unread_sonar).
  virtual bool reads_sonar() const { return false; }
  /// The behavior's name.
  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

}  // namespace fuselab
