// A demonstration route through a wall is an error of the experiment, with its line.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/files.h"
#include "experiment/runner.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

TEST(RouteCheck, ALegThroughABlockIsRejectedWithItsDemonstrationsLine) {
  const std::string src = FUSELAB_SOURCE_DIR;
  std::string text = read_file(src + "/config/scenario1.yaml");
  // the narrow route moved 1.5 m north: from x = 0 to 5 it runs inside the solid block between corridors
  const std::string from = "[[-1.5, -3.0], [5.5, -3.0], [6.5, -1.0]]", to = "[[-1.5, -1.5], [5.5, -1.5], [6.5, -1.0]]";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), to);
  const std::string world = "world: worlds/scenario1.sdf";
  text.replace(text.find(world), world.size(), "world: " + src + "/worlds/scenario1.sdf");
  const auto dir = std::filesystem::temp_directory_path() / ("fuselab_route_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "bad.yaml").string();
  write_file_atomic(path, text);
  // the line of `- name: narrow`
  std::istringstream ss(text);
  std::string line;
  int n = 0, demo_line = 0;
  while (std::getline(ss, line)) {
    ++n;
    if (line.find("- name: narrow") != std::string::npos && demo_line == 0) demo_line = n;
  }
  ASSERT_GT(demo_line, 0);
  EXPECT_INPUT_ERROR(load_experiment_inputs(path), path, demo_line,
                     "demonstration 'narrow': the route from (-1.5, -1.5) to (5.5, -1.5) goes through")
      << "accepted a route through a wall";
  // the committed experiments' routes are clear
  EXPECT_NO_THROW(load_experiment_inputs(src + "/config/scenario1.yaml"));
  EXPECT_NO_THROW(load_experiment_inputs(src + "/config/scenario2.yaml"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fuselab
