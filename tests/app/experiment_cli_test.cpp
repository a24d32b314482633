// fuselab paper through the binary when the snapshots cannot be drawn: an OSMesa that cannot be loaded
// fails the command with exit 1 and one line naming the library, whether the parent loads it before
// forking its workers (--jobs 2, runner.h's preload_snapshot_inputs) or the one process loads it at
// its first snapshot (--jobs 1); it writes no unit files. --no-snapshots never loads it.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "fuselab_process.h"

namespace fuselab::test {
namespace {

constexpr const char* kMissing = "libfuselab-no-such-osmesa.so.8";

// Sets FUSELAB_OSMESA_LIBRARY for the processes this test starts, and restores it after.
class MissingOsMesa : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* v = std::getenv("FUSELAB_OSMESA_LIBRARY")) saved_ = v, had_ = true;
    setenv("FUSELAB_OSMESA_LIBRARY", kMissing, 1);
  }
  void TearDown() override {
    if (had_)
      setenv("FUSELAB_OSMESA_LIBRARY", saved_.c_str(), 1);
    else
      unsetenv("FUSELAB_OSMESA_LIBRARY");
  }

 private:
  std::string saved_;
  bool had_ = false;
};

std::size_t files_in(const fs::path& dir) {
  std::size_t n = 0;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) ++n;
  return n;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// paper --reps 1 with `jobs` fails with exit 1 and one line naming the library, and writes no file.
void expect_paper_fails_naming_the_library(const char* jobs) {
  TempDir dir;
  const Result r = run_fuselab({"paper", "--reps", "1", "--jobs", jobs, "--out", "out"}, dir.path(), dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(kMissing), std::string::npos) << r.err;
  EXPECT_EQ(files_in(dir.path() / "out"), 0u);
}

TEST_F(MissingOsMesa, PaperWithWorkersFailsBeforeForkingWithOneLine) { expect_paper_fails_naming_the_library("2"); }

TEST_F(MissingOsMesa, PaperInOneProcessFailsAtTheFirstSnapshotWithOneLine) { expect_paper_fails_naming_the_library("1"); }

TEST_F(MissingOsMesa, PaperWithoutSnapshotsNeverLoadsIt) {
  TempDir dir;
  const Result r = run_fuselab({"paper", "--reps", "1", "--jobs", "2", "--no-snapshots", "--out", "out"}, dir.path(), dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "table1.json"));
}

// The state and parent of a process: the 3rd and 4th fields of /proc/PID/stat, after the command
// name in parentheses. False when there is no such process.
bool state_and_parent(const std::string& pid, char& state, pid_t& ppid) {
  std::ifstream in("/proc/" + pid + "/stat");
  std::string stat;
  if (!std::getline(in, stat)) return false;
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return false;
  std::istringstream rest(stat.substr(close + 1));
  return static_cast<bool>(rest >> state >> ppid);
}

// The worker processes of `pid`: the processes whose parent it is.
std::vector<pid_t> children_of(pid_t pid) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    char state = 0;
    pid_t ppid = 0;
    if (state_and_parent(name, state, ppid) && ppid == pid) out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Waits (up to 60 s) until the `paper` run `p` in `dir` has forked its `n` workers, and returns them.
// A first child may be the helper that parses a world (WorldPrefetch): the workers come once the run
// has made out/.parts.
std::vector<pid_t> wait_for_workers(Process& p, const fs::path& dir, std::size_t n) {
  using namespace std::chrono_literals;
  std::vector<pid_t> workers;
  const auto until = std::chrono::steady_clock::now() + 60s;
  while ((!fs::exists(dir / "out" / ".parts") || (workers = children_of(p.pid())).size() < n) && p.running() &&
         std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(5ms);
  return workers;
}

// A worker that dies of a signal nobody sent through fuselab (SIGKILL here, as the kernel's OOM killer
// would) fails the run: exit 1, one line naming the worker and the signal, the other worker stopped
// rather than left waiting, and no temporary file of a half-written output, nor the finished runs'
// parts of units that will not be written, left behind.
TEST(PaperWorkers, AWorkerKilledMidRunFailsTheRunWithOneLine) {
  using namespace std::chrono_literals;
  TempDir dir;
  const fs::path capture = dir.path() / "capture";
  fs::create_directories(capture);
  // --jobs 3: this process and two worker processes it forks
  Process p({"paper", "--jobs", "3", "--out", "out"}, dir.path(), capture);
  ASSERT_TRUE(p.started());
  const std::vector<pid_t> workers = wait_for_workers(p, dir.path(), 2);
  ASSERT_EQ(workers.size(), 2u) << slurp(capture / "stderr");
  std::this_thread::sleep_for(400ms);  // into the demonstrations
  ASSERT_TRUE(p.running());
  ::kill(workers[0], SIGKILL);
  const Result r = p.wait(60s);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("worker process " + std::to_string(workers[0]) + " ended by signal 9"), std::string::npos) << r.err;
  for (pid_t w : workers) EXPECT_FALSE(fs::exists("/proc/" + std::to_string(w) + "/status")) << "worker " << w << " still there";
  for (const auto& e : fs::recursive_directory_iterator(dir.path() / "out"))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  EXPECT_FALSE(fs::exists(dir.path() / "out" / ".parts"));
}

// A task that fails (here: a recording that cannot be written, as on a full disk), in whichever
// process runs it, fails the run as with one job: exit 1, the one line naming the file, no unit and
// no half-written file, no worker left.
TEST(PaperWorkers, AFailedWriteFailsTheRunWithOneLineWhicheverProcessHasIt) {
  using namespace std::chrono_literals;
  for (const char* jobs : {"1", "2", "3"}) {
    TempDir dir;
    const fs::path capture = dir.path() / "capture";
    fs::create_directories(capture);
    // every demonstration's recording is larger than 64 KB (scenario 2's shortest: ~90 KB); every
    // unit's result smaller (~8 KB)
    Process p({"paper", "--reps", "1", "--jobs", jobs, "--out", "out"}, dir.path(), capture, 64 << 10);
    ASSERT_TRUE(p.started());
    std::vector<pid_t> seen;
    const auto until = std::chrono::steady_clock::now() + 60s;
    while (p.running() && std::chrono::steady_clock::now() < until) {  // note every worker it forks
      for (pid_t w : children_of(p.pid()))
        if (std::find(seen.begin(), seen.end(), w) == seen.end()) seen.push_back(w);
      std::this_thread::sleep_for(2ms);
    }
    const Result r = p.wait(60s);
    EXPECT_EQ(r.exit_code, 1) << "--jobs " << jobs << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << "--jobs " << jobs << ": " << r.err;
    EXPECT_EQ(r.err.rfind("fuselab: run failed: cannot write out/recordings/", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
    for (pid_t w : seen) EXPECT_FALSE(fs::exists("/proc/" + std::to_string(w) + "/status")) << "worker " << w << " still there";
    for (const auto& e : fs::recursive_directory_iterator(dir.path() / "out")) {
      EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
      EXPECT_NE(e.path().parent_path().filename(), "units") << "--jobs " << jobs << ": " << e.path();
    }
    EXPECT_FALSE(fs::exists(dir.path() / "out" / ".parts"));
  }
}

bool gone(pid_t pid) {  // ended (reaped, or a zombie its new parent has yet to reap)
  char state = 0;
  pid_t ppid = 0;
  return !state_and_parent(std::to_string(pid), state, ppid) || state == 'Z';
}

// The run's own process is one of the workers, and may be running the demonstration that a worker's
// validation waits for: when it is killed outright, its worker processes end too instead of waiting.
TEST(PaperWorkers, ARunKilledOutrightTakesItsWorkersWithIt) {
  using namespace std::chrono_literals;
  TempDir dir;
  const fs::path capture = dir.path() / "capture";
  fs::create_directories(capture);
  Process p({"paper", "--jobs", "2", "--out", "out"}, dir.path(), capture);
  ASSERT_TRUE(p.started());
  const std::vector<pid_t> workers = wait_for_workers(p, dir.path(), 1);
  ASSERT_EQ(workers.size(), 1u) << slurp(capture / "stderr");
  std::this_thread::sleep_for(300ms);  // into the demonstrations
  ASSERT_TRUE(p.running());
  ::kill(p.pid(), SIGKILL);
  p.wait(60s);
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (!gone(workers[0]) && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
  EXPECT_TRUE(gone(workers[0])) << "worker " << workers[0] << " outlived its run";
  // a process killed outright cannot clean up; its worker, ended by SIGTERM, can
  for (const auto& e : fs::recursive_directory_iterator(dir.path() / "out"))
    EXPECT_EQ(e.path().filename().string().find(".tmp." + std::to_string(workers[0])), std::string::npos) << e.path();
}

// With --jobs 2 the worlds are parsed two at a time (a helper process parses one, WorldPrefetch): a
// bad world, whichever of the two parses it, fails `run` exactly as with --jobs 1, with exit 2, the
// same one line naming the file and line, and no output folder.
TEST(RunPrefetch, ABadWorldFailsAsWithOneJob) {
  const std::string scenario = slurp(FUSELAB_SOURCE_DIR "/config/scenario1.yaml");
  const std::string bad = slurp(FUSELAB_TEST_DATA_DIR "/bad/box_negative.sdf");
  ASSERT_FALSE(scenario.empty());
  ASSERT_FALSE(bad.empty());
  for (const bool bad_is_validation_world : {false, true}) {
    TempDir dir;
    std::ofstream(dir.path() / "bad.sdf") << bad;
    std::string yaml = scenario;
    const std::string good = FUSELAB_SOURCE_DIR "/worlds/scenario1.sdf";
    yaml.replace(yaml.find("world: worlds/scenario1.sdf"), 27, "world: " + (bad_is_validation_world ? good : std::string("bad.sdf")));
    yaml.replace(yaml.find("validation:\n"), 12, "validation:\n  world: " + (bad_is_validation_world ? std::string("bad.sdf") : good) + "\n");
    std::ofstream(dir.path() / "exp.yaml") << yaml;
    std::string first_err;
    for (const char* jobs : {"1", "2"}) {
      const Result r = run_fuselab({"run", "exp.yaml", "--jobs", jobs, "--out", "out"}, dir.path(), dir.path());
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_EQ(lines(r.err), 1) << r.err;
      EXPECT_NE(r.err.find("bad.sdf:9:"), std::string::npos) << r.err;
      EXPECT_FALSE(fs::exists(dir.path() / "out")) << "--jobs " << jobs;
      if (first_err.empty()) first_err = r.err;
      EXPECT_EQ(r.err, first_err) << "--jobs " << jobs;
    }
  }
}

}  // namespace
}  // namespace fuselab::test
