// `bench --paper`'s timing, with a stand-in for the fuselab binary (a script that writes the
// --timings file the paper writes, and two unit files): its figures are read from those files, the
// temporary folder is removed after, and a binary that fails or does not exist throws RunError.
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

// Two unit files with the fields a unit file must have (experiment/report.h, UnitRecord): a
// demonstration that arrived after 30 s with two validations (one stalled) and a generalisation run,
// and one that did not arrive, with two reproduction rollouts of 3 s.
constexpr const char* kUnitA =
    R"({"experiment": "e", "demo": "a", "rep": 0, "learned": [], "arrived": true,
 "outcome": {"duration_s": 30.0, "stalled": false},
 "validations": [{"method": "knee", "start": "s", "expected": "traversed", "observed": "traversed", "success": true,
                  "outcome": {"duration_s": 16.25, "stalled": false}},
                 {"method": "knee", "start": "t", "expected": "refused", "observed": "refused", "success": true,
                  "outcome": {"duration_s": 7.5, "stalled": true}}],
 "generalization": [{"width_m": 1.0, "method": "knee", "expected": "traversed", "observed": "traversed", "success": true,
                     "judged": true, "outcome": {"duration_s": 16.0, "stalled": false}}],
 "reproduction": {"method": "knee", "successes": 0, "horizon_s": 3.0, "starts": []}})";
constexpr const char* kUnitB =
    R"({"experiment": "e", "demo": "b", "rep": 0, "learned": [], "arrived": false,
 "outcome": {"duration_s": 60.0, "stalled": false},
 "validations": [{"method": "knee", "start": "s", "expected": "traversed", "observed": "traversed", "success": true,
                  "outcome": {"duration_s": 16.75, "stalled": false}}],
 "reproduction": {"method": "knee", "successes": 2, "horizon_s": 3.0, "starts": [{"t_s": 0.0}, {"t_s": 5.0}]}})";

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
                           "echo '{\"wall_s\": 1.5, \"jobs\": 2, \"process_s\": {\"learning\": 0.25, \"validation\": 2.0}}' > \"$timings\"\n"
                           "mkdir -p \"$out/units\"\n"
                           "cat > \"$out/units/a_rep1.json\" <<EOF\n" + std::string(kUnitA) + "\nEOF\n"
                           "cat > \"$out/units/b_rep1.json\" <<EOF\n" + std::string(kUnitB) + "\nEOF\n";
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

  // the unit files' simulated time, by part and outcome
  ASSERT_EQ(f.simulated.size(), 4u);
  EXPECT_EQ(f.simulated.at("demonstrations").at("arrived").runs, 1);
  EXPECT_EQ(f.simulated.at("demonstrations").at("not_arrived").sim_s, 60.0);
  EXPECT_EQ(f.simulated.at("validation").at("traversed").runs, 2);
  EXPECT_EQ(f.simulated.at("validation").at("traversed").sim_s, 33.0);
  EXPECT_EQ(f.simulated.at("validation").at("refused").stalled, 1);
  EXPECT_EQ(f.simulated.at("generalization").at("traversed").sim_s, 16.0);
  EXPECT_EQ(f.simulated.at("diagnostics").at("rollout").runs, 2);
  EXPECT_EQ(f.simulated.at("diagnostics").at("rollout").sim_s, 6.0);

  const nlohmann::json j = to_json(f);
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  EXPECT_EQ(keys, (std::set<std::string>{"reps", "jobs", "wall_s", "process_s", "process_total_s", "simulated"}));
  EXPECT_EQ(j["process_s"]["validation"].get<double>(), 2.0);
  const nlohmann::json& v = j["simulated"]["validation"];
  EXPECT_EQ(v["runs"].get<int>(), 3);
  EXPECT_EQ(v["sim_s"].get<double>(), 40.5);
  EXPECT_EQ(v["stalled"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(v["process_ms_per_sim_s"].get<double>(), 1000.0 * 2.0 / 40.5);
  EXPECT_TRUE(j["simulated"]["generalization"]["process_ms_per_sim_s"].is_null());  // no time of its own in the fake
  EXPECT_EQ(v["by_outcome"]["refused"]["sim_s"].get<double>(), 7.5);
  fs::remove_all(dir);
}

TEST(MeasurePaper, AFolderThatIsNotAPapersThrowsAndIsRemovedAll) {
  const fs::path dir = fs::temp_directory_path() / ("fuselab-bench-paper-bad-" + std::to_string(::getpid()));
  fs::create_directories(dir / "units");
  std::ofstream(dir / "units" / "x.json") << "{\"arrived\": true}";
  PaperFigures f;
  EXPECT_THROW(read_simulated(dir.string(), f), RunError);
  fs::remove_all(dir);
}

TEST(MeasurePaper, AFailedOrMissingBinaryThrows) {
  EXPECT_THROW(measure_paper("/bin/false", 1, 1), RunError);
  EXPECT_THROW(measure_paper("/nonexistent/fuselab", 1, 1), RunError);
}

}  // namespace
}  // namespace fuselab::bench
