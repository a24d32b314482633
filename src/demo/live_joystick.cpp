#include "demo/live_joystick.h"

#include <fcntl.h>
#include <linux/joystick.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "core/format.h"
#include "core/yaml.h"
#include "demo/teleop.h"

namespace fuselab {

LiveJoystickConfig LiveJoystickConfig::from_yaml(const YAML::Node& node, const std::string& file,
                                                 const std::string& where) {
  LiveJoystickConfig c;
  YamlMap m(node, file, where);
  m.get("device", c.device);
  m.get("axis_lin", c.axis_lin, 0, 255);
  m.get("axis_ang", c.axis_ang, 0, 255);
  m.get("invert_lin", c.invert_lin);
  m.get("invert_ang", c.invert_ang);
  m.get("deadzone", c.deadzone, 0.0, 0.95);
  m.get("stop_button", c.stop_button, -1, 255);
  m.finish();
  if (c.axis_lin == c.axis_ang) throw m.error("axis_ang", "must differ from axis_lin");
  c.validate();
  return c;
}

void LiveJoystickConfig::validate() const {
  if (device.empty()) throw InputError("joystick.device: must name a device such as /dev/input/js0");
  if (axis_lin < 0 || axis_lin > 255) throw InputError("joystick.axis_lin: must be in [0, 255], got " + std::to_string(axis_lin));
  if (axis_ang < 0 || axis_ang > 255) throw InputError("joystick.axis_ang: must be in [0, 255], got " + std::to_string(axis_ang));
  if (axis_lin == axis_ang) throw InputError("joystick.axis_ang: must differ from axis_lin");
  if (!(deadzone >= 0.0 && deadzone < 0.95))
    throw InputError("joystick.deadzone: must be in [0, 0.95], got " + format_double(deadzone));
  if (stop_button < -1 || stop_button > 255)
    throw InputError("joystick.stop_button: must be −1 (none) or in [0, 255], got " + std::to_string(stop_button));
}

double JoystickEventDecoder::shape(std::int16_t raw, double deadzone) {
  const double r = clamp_axis(static_cast<double>(raw) / 32767.0);
  const double mag = std::fabs(r);
  if (mag <= deadzone) return 0.0;
  const double out = (mag - deadzone) / (1.0 - deadzone);
  return r < 0.0 ? -out : out;
}

void JoystickEventDecoder::apply(std::uint8_t type, std::uint8_t number, std::int16_t value) {
  const std::uint8_t kind = type & static_cast<std::uint8_t>(~kInit);
  if (kind == kAxis) {
    if (number == cfg_.axis_lin) raw_lin_ = value;
    if (number == cfg_.axis_ang) raw_ang_ = value;
  } else if (kind == kButton) {
    // the initial state of a held button (init flag) counts as a press too: it is held
    if (cfg_.stop_button >= 0 && number == cfg_.stop_button && value != 0) stop_pressed_ = true;
  }
}

StickAxes JoystickEventDecoder::axes() const {
  const double lin = shape(raw_lin_, cfg_.deadzone), ang = shape(raw_ang_, cfg_.deadzone);
  return {clamp_axis(cfg_.invert_lin ? -lin : lin), clamp_axis(cfg_.invert_ang ? -ang : ang)};
}

namespace {

// Opens a joystick device; returns the fd, or -1 with `why` set.
int open_joystick(const std::string& path, std::string& why, int& axes, std::string& name) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    why = std::strerror(errno);
    return -1;
  }
  std::uint8_t n_axes = 0;
  if (::ioctl(fd, JSIOCGAXES, &n_axes) < 0) {
    why = std::string("not a joystick: ") + std::strerror(errno);
    ::close(fd);
    return -1;
  }
  axes = n_axes;
  char buf[128] = {};
  if (::ioctl(fd, JSIOCGNAME(sizeof buf - 1), buf) >= 0) name = buf;
  return fd;
}

}  // namespace

bool joystick_available(const std::string& path) {
  std::string why, name;
  int axes = 0;
  const int fd = open_joystick(path, why, axes, name);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

LiveJoystickSource::LiveJoystickSource(const LiveJoystickConfig& cfg) : cfg_(cfg), decoder_(cfg) {
  cfg_.validate();
  std::string why;
  fd_ = open_joystick(cfg_.device, why, axis_count_, name_);
  if (fd_ < 0)
    throw InputError("--joystick", 0,
                     "no joystick device at " + cfg_.device + " (" + why +
                         "): connect one (and check read permission), or drive from a file with --joystick FILE.csv");
  const int needed = std::max(cfg_.axis_lin, cfg_.axis_ang) + 1;
  if (axis_count_ < needed) {
    ::close(fd_);
    fd_ = -1;
    throw InputError("--joystick", 0,
                     "joystick at " + cfg_.device + " has " + std::to_string(axis_count_) + " axes; axis_lin " +
                         std::to_string(cfg_.axis_lin) + " and axis_ang " + std::to_string(cfg_.axis_ang) +
                         " need " + std::to_string(needed));
  }
}

LiveJoystickSource::~LiveJoystickSource() {
  if (fd_ >= 0) ::close(fd_);
}

StickAxes LiveJoystickSource::next(const DriveState& /*state*/) {
  js_event ev;
  for (;;) {
    const ssize_t n = ::read(fd_, &ev, sizeof ev);
    if (n == static_cast<ssize_t>(sizeof ev)) {
      decoder_.apply(ev.type, ev.number, ev.value);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;  // drained
    throw RunError("joystick at " + cfg_.device + " stopped answering" +
                   (n < 0 ? std::string(": ") + std::strerror(errno) : std::string(" (short read)")));
  }
  return decoder_.axes();
}

}  // namespace fuselab
