// The robot config file (src/sim/robot_config.h): the wheel contact threshold's key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/files.h"
#include "sim/robot_config.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

/// The shipped robot config with `robot.wheel_contact_threshold_m` set to `value`, in a file removed
/// at the end of the scope.
struct ConfigWithThreshold {
  std::filesystem::path path;
  int line = 0;
  explicit ConfigWithThreshold(const std::string& value) {
    std::string text = read_file(default_robot_config_path());
    const std::string key = "\n  wheel_contact_threshold_m: ";
    const auto at = text.find(key);
    if (at == std::string::npos) {
      ADD_FAILURE() << "config/pioneer3dx.yaml has no robot.wheel_contact_threshold_m";
      return;
    }
    const auto end = text.find_first_of(" \n", at + key.size());
    text.replace(at + key.size(), end - at - key.size(), value);
    line = 2 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
    path = std::filesystem::temp_directory_path() / ("fuselab_robot_config_" + std::to_string(::getpid()) + ".yaml");
    std::ofstream(path) << text;
  }
  ~ConfigWithThreshold() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

TEST(RobotConfig, TheShippedWheelContactThresholdIsTheBuildersDefault) {
  const RobotConfig c = load_robot_config(default_robot_config_path());
  EXPECT_DOUBLE_EQ(c.build.wheel_contact_threshold_m, 0.0005);
  EXPECT_DOUBLE_EQ(c.build.wheel_contact_threshold_m, RobotBuildOptions{}.wheel_contact_threshold_m);
}

TEST(RobotConfig, AWheelContactThresholdIsReadAndANegativeOneRefused) {
  {
    const ConfigWithThreshold f("0.002");
    EXPECT_DOUBLE_EQ(load_robot_config(f.path.string()).build.wheel_contact_threshold_m, 0.002);
  }
  const ConfigWithThreshold f("-0.001");
  EXPECT_INPUT_ERROR(load_robot_config(f.path.string()), f.path.string(), f.line, "wheel_contact_threshold_m");
}

}  // namespace
}  // namespace fuselab
