// `bench --paper`'s timing, with a stand-in for the fuselab binary (a script that writes the
// --timings file the paper writes): its figures are read from that file, the temporary folder is
// removed after, and a binary that fails or does not exist throws RunError.
#include "bench/paper.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "core/error.h"
#include "core/files.h"

namespace fuselab::bench {
namespace {

namespace fs = std::filesystem;

// A script standing in for `fuselab paper … --out DIR --timings FILE`: it writes FILE and notes its
// arguments (beside itself) so that the test can see them.
fs::path fake_fuselab(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path script = dir / "fake_fuselab.sh";
  std::ofstream(script) << "#!/bin/sh\n"
                           "echo \"$@\" > \"$(dirname \"$0\")/args.txt\"\n"
                           "out=\"\"; timings=\"\"\n"
                           "while [ $# -gt 0 ]; do case \"$1\" in --out) out=\"$2\";; --timings) timings=\"$2\";; esac; shift; done\n"
                           "mkdir -p \"$out\"\n"
                           "echo '{\"wall_s\": 1.5, \"jobs\": 2, \"process_s\": {\"learning\": 0.25, \"validation\": 2.0}}' > \"$timings\"\n";
  ::chmod(script.c_str(), 0755);
  return script;
}

TEST(MeasurePaper, ReadsTheRunsTimingsAndRemovesItsFolder) {
  const fs::path dir = fs::temp_directory_path() / ("fuselab-bench-paper-test-" + std::to_string(::getpid()));
  const fs::path exe = fake_fuselab(dir);
  const PaperFigures f = measure_paper(exe.string(), 3, 2);
  EXPECT_EQ(f.reps, 3);
  EXPECT_EQ(f.jobs, 2);
  EXPECT_EQ(f.wall_s, 1.5);
  ASSERT_EQ(f.process_s.size(), 2u);
  EXPECT_EQ(f.process_s.at("learning"), 0.25);
  EXPECT_EQ(f.process_total_s, 2.25);
  // it ran `paper --reps 3 --jobs 2 --out DIR/paper --timings DIR/timings.json`, and DIR is gone
  std::string args = read_file((dir / "args.txt").string());
  EXPECT_EQ(args.rfind("paper --reps 3 --jobs 2 --out ", 0), 0u) << args;
  const std::string out = args.substr(args.find("--out ") + 6, args.find(" --timings") - args.find("--out ") - 6);
  EXPECT_FALSE(fs::exists(fs::path(out).parent_path())) << out;

  const nlohmann::json j = to_json(f);
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  EXPECT_EQ(keys, (std::set<std::string>{"reps", "jobs", "wall_s", "process_s", "process_total_s"}));
  EXPECT_EQ(j["process_s"]["validation"].get<double>(), 2.0);
  fs::remove_all(dir);
}

TEST(MeasurePaper, AFailedOrMissingBinaryThrows) {
  EXPECT_THROW(measure_paper("/bin/false", 1, 1), RunError);
  EXPECT_THROW(measure_paper("/nonexistent/fuselab", 1, 1), RunError);
}

}  // namespace
}  // namespace fuselab::bench
