#pragma once
/// \file A live joystick through the Linux joystick API (/dev/input/js*, <linux/joystick.h>).
///
/// Reads are non-blocking: each next() drains the events that arrived since the last tick and
/// returns the latest stick. Pacing the step loop in real time is the caller's job. Axis mapping:
/// axis_lin from axis 1 (forward is negative on Linux: inverted), axis_ang from axis 0 (left stick)
/// or 3 (right stick of most gamepads), inverted too so that stick left = turn left (counter-
/// clockwise positive, docs/architecture.md); a deadzone around the centre, rescaled so the output is continuous.
#include <cstdint>
#include <string>

#include <yaml-cpp/yaml.h>

#include "demo/joystick_source.h"

namespace fuselab {

/// Which device and axes to read, and how.
struct LiveJoystickConfig {
  std::string device = "/dev/input/js0";  ///< joystick device path
  int axis_lin = 1;           ///< device axis for forward/back
  int axis_ang = 0;           ///< device axis for turning (3: right stick of most gamepads)
  bool invert_lin = true;     ///< Linux reports stick forward as negative
  bool invert_ang = true;     ///< Linux reports stick left as negative; left must turn counter-clockwise
  double deadzone = 0.1;      ///< |raw| below this reads 0; above, rescaled to reach 1 at full deflection (unit: stick, [0, 1))
  int stop_button = -1;       ///< pressing this button ends the source (finished()); −1: none

  /// Reads the fields above from a YAML map (null: defaults); strict: unknown keys are errors.
  static LiveJoystickConfig from_yaml(const YAML::Node& node, const std::string& file,
                                      const std::string& where = "joystick");
  /// Throws InputError naming the field for a value out of range.
  void validate() const;
};

/// Turns raw joystick events into stick axes (no device: testable on its own).
class JoystickEventDecoder {
 public:
  /// Linux js_event type bits.
  static constexpr std::uint8_t kButton = 0x01, kAxis = 0x02, kInit = 0x80;

  explicit JoystickEventDecoder(const LiveJoystickConfig& cfg) : cfg_(cfg) {}
  /// Applies one event (js_event.type, .number, .value); the init flag is ignored (initial state).
  void apply(std::uint8_t type, std::uint8_t number, std::int16_t value);
  /// The stick now, each axis in [−1, 1].
  StickAxes axes() const;
  /// True once the stop button has been pressed.
  bool stop_pressed() const { return stop_pressed_; }
  /// Deadzone and rescaling of one raw value (−32767…32767, −32768 clamps) to [−1, 1].
  static double shape(std::int16_t raw, double deadzone);

 private:
  LiveJoystickConfig cfg_;
  std::int16_t raw_lin_ = 0, raw_ang_ = 0;
  bool stop_pressed_ = false;
};

/// True when `path` opens as a Linux joystick device (readable, and answers the axis-count query).
bool joystick_available(const std::string& path);

/// A joystick device as a command source.
class LiveJoystickSource : public JoystickSource {
 public:
  /// Opens cfg.device. Without a device there: InputError("--joystick", 0, "no joystick device at
  /// PATH (reason) ..."); a device with too few axes for the configured ones is an InputError too.
  explicit LiveJoystickSource(const LiveJoystickConfig& cfg = {});
  ~LiveJoystickSource() override;
  LiveJoystickSource(const LiveJoystickSource&) = delete;
  LiveJoystickSource& operator=(const LiveJoystickSource&) = delete;

  /// Drains pending events (non-blocking) and returns the latest stick; the state is not used.
  /// A device that goes away throws RunError.
  StickAxes next(const DriveState& state) override;
  /// True once the configured stop button has been pressed.
  bool finished() const override { return decoder_.stop_pressed(); }

  /// The device's name as it reports it.
  const std::string& name() const { return name_; }
  /// Number of axes the device reports.
  int axis_count() const { return axis_count_; }

 private:
  LiveJoystickConfig cfg_;
  JoystickEventDecoder decoder_;
  int fd_ = -1;
  std::string name_;
  int axis_count_ = 0;
};

}  // namespace fuselab
