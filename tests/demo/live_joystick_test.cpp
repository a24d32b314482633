// Live joystick: a clear error without a device, and the event decoding (axes, inversion, deadzone,
// stop button), which needs no device.
#include "demo/live_joystick.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/files.h"
#include "core/yaml.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

using D = JoystickEventDecoder;

TEST(LiveJoystick, NoDeviceIsAClearInputError) {
  LiveJoystickConfig cfg;
  cfg.device = "/nonexistent/input/js0";
  EXPECT_FALSE(joystick_available(cfg.device));
  try {
    LiveJoystickSource src(cfg);
    FAIL() << "opened a joystick that does not exist";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--joystick");
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(std::string(e.what()).rfind("--joystick: no joystick device at /nonexistent/input/js0 (", 0), 0u)
        << e.what();
  }
}

TEST(LiveJoystick, AFileThatIsNotAJoystickIsRefused) {
  // /dev/null opens but does not answer the joystick axis query; so does a plain file
  EXPECT_FALSE(joystick_available("/dev/null"));
  const auto path = std::filesystem::temp_directory_path() / ("fuselab_demo_" + std::to_string(::getpid()) + "_js");
  write_file_atomic(path, "not a joystick");
  EXPECT_FALSE(joystick_available(path.string()));
  LiveJoystickConfig cfg;
  cfg.device = path.string();
  EXPECT_INPUT_ERROR(LiveJoystickSource src(cfg), "--joystick", 0, "not a joystick");
  std::filesystem::remove(path);
}

TEST(JoystickEventDecoder, MapsAxesWithInversion) {
  LiveJoystickConfig cfg;
  cfg.deadzone = 0.0;
  D d(cfg);
  EXPECT_EQ(d.axes().axis_lin, 0.0);
  d.apply(D::kAxis, 1, -32767);  // stick pushed fully forward: Linux reports negative
  d.apply(D::kAxis, 0, 32767);   // stick fully right
  EXPECT_EQ(d.axes().axis_lin, 1.0);
  EXPECT_EQ(d.axes().axis_ang, -1.0);  // right = clockwise = negative ω
  d.apply(D::kAxis, 1, -32768);  // the one value beyond 32767 clamps
  EXPECT_EQ(d.axes().axis_lin, 1.0);
  d.apply(D::kAxis, 2, 12345);  // an axis that is not mapped changes nothing
  EXPECT_EQ(d.axes().axis_lin, 1.0);
  EXPECT_EQ(d.axes().axis_ang, -1.0);
  d.apply(D::kAxis | D::kInit, 0, 0);  // initial-state events are ordinary values
  EXPECT_EQ(d.axes().axis_ang, 0.0);

  cfg.axis_ang = 3;  // right stick of a gamepad, not inverted
  cfg.invert_ang = false;
  D g(cfg);
  g.apply(D::kAxis, 0, 32767);
  g.apply(D::kAxis, 3, 16384);
  EXPECT_DOUBLE_EQ(g.axes().axis_ang, 16384.0 / 32767.0);
}

TEST(JoystickEventDecoder, DeadzoneIsRescaledToStayContinuous) {
  EXPECT_EQ(D::shape(3000, 0.1), 0.0);        // 0.0916: inside
  EXPECT_EQ(D::shape(-3276, 0.1), 0.0);       // −0.09998: inside
  EXPECT_DOUBLE_EQ(D::shape(16384, 0.1), (16384.0 / 32767.0 - 0.1) / 0.9);
  EXPECT_DOUBLE_EQ(D::shape(-16384, 0.1), -(16384.0 / 32767.0 - 0.1) / 0.9);
  EXPECT_EQ(D::shape(32767, 0.1), 1.0);
  EXPECT_EQ(D::shape(-32767, 0.1), -1.0);
  // just past the deadzone the output is just above 0 (no jump)
  EXPECT_LT(D::shape(3277, 0.1), 1e-4);
  EXPECT_GT(D::shape(3277, 0.1), 0.0);
}

TEST(JoystickEventDecoder, StopButtonFinishes) {
  LiveJoystickConfig cfg;
  cfg.stop_button = 2;
  D d(cfg);
  d.apply(D::kButton, 1, 1);
  EXPECT_FALSE(d.stop_pressed());
  d.apply(D::kButton, 2, 0);
  EXPECT_FALSE(d.stop_pressed());
  d.apply(D::kButton, 2, 1);
  EXPECT_TRUE(d.stop_pressed());
  d.apply(D::kButton, 2, 0);  // released: stays finished
  EXPECT_TRUE(d.stop_pressed());
}

TEST(LiveJoystickConfig, ReadsYamlStrictly) {
  const auto c = LiveJoystickConfig::from_yaml(
      load_yaml_string("device: /dev/input/js1\naxis_ang: 3\ninvert_ang: false\ndeadzone: 0.05\n", "r.yaml"), "r.yaml");
  EXPECT_EQ(c.device, "/dev/input/js1");
  EXPECT_EQ(c.axis_lin, 1);
  EXPECT_EQ(c.axis_ang, 3);
  EXPECT_FALSE(c.invert_ang);
  EXPECT_TRUE(c.invert_lin);
  EXPECT_EQ(c.deadzone, 0.05);
  EXPECT_INPUT_ERROR(LiveJoystickConfig::from_yaml(load_yaml_string("axis_ang: 3\ndead_zone: 0.1\n", "r.yaml"), "r.yaml"), "r.yaml",
                     2, "joystick.dead_zone");
  EXPECT_THROW(LiveJoystickConfig::from_yaml(load_yaml_string("axis_ang: 1\n", "r.yaml"), "r.yaml"), InputError);
}

}  // namespace
}  // namespace fuselab
