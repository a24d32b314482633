// `fuselab paper --resume` after SIGKILL: the run is killed at each kill point FUSELAB_KILL_AT selects
// (inside a demonstration, between a unit's files, during the join of the workers' parts, while the
// tables are written) and once at a random moment; each resumed run ends with the uninterrupted run's
// bytes, file for file. A resume over mismatched inputs exits 2 with one line.
#include <gtest/gtest.h>
#include <sys/prctl.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "../app/fuselab_process.h"

namespace fuselab {
namespace {

using test::Process;
using test::Result;
using test::TempDir;
namespace fs = std::filesystem;

const std::vector<std::string> kPaper = {"paper", "--jobs", "2", "--reps", "5", "--no-snapshots"};

std::vector<std::string> args(const fs::path& out, const std::vector<std::string>& more = {}) {
  std::vector<std::string> a = kPaper;
  a.push_back("--out");
  a.push_back(out.string());
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

// Every file below `dir` (hidden ones included), by relative path, with its bytes.
std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = test::slurp(e.path());
  return out;
}

// Reaps the killed run's workers, which this process adopts (it is their subreaper): none may still
// write into the folder when the resume starts.
void reap_orphans() {
  while (::waitpid(-1, nullptr, 0) > 0) {
  }
}

void expect_same_files(const std::map<std::string, std::string>& want, const fs::path& dir, const std::string& what) {
  const auto got = files_of(dir);
  for (const auto& [name, bytes] : want) {
    const auto it = got.find(name);
    if (it == got.end()) {
      ADD_FAILURE() << what << ": " << name << " is missing";
      continue;
    }
    EXPECT_TRUE(it->second == bytes) << what << ": " << name << " differs";
  }
  for (const auto& [name, bytes] : got) EXPECT_EQ(want.count(name), 1u) << what << ": " << name << " is extra";
}

TEST(Resume, EveryKillPointAndARandomKillResumeToTheUninterruptedBytes) {
  ASSERT_EQ(::prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  TempDir tmp;
  const fs::path whole = tmp.path() / "whole";
  const auto t0 = std::chrono::steady_clock::now();
  Process full(args(whole), tmp.path(), tmp.path());
  const Result r = full.wait();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double full_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto want = files_of(whole);
  ASSERT_GT(want.size(), 30u);
  ASSERT_EQ(want.count("table1.json"), 1u);
  ASSERT_EQ(want.count(".fuselab-run.json"), 1u);

  // kill point: the N-th pass in a process (scenario 1 has 3 demonstrations × 5 repetitions)
  for (const std::string point : {"demo:4", "unit_files:3", "join:7", "tables"}) {
    SCOPED_TRACE(point);
    const fs::path out = tmp.path() / ("killed_" + point.substr(0, point.find(':')));
    ::setenv("FUSELAB_KILL_AT", point.c_str(), 1);
    Process killed(args(out), tmp.path(), tmp.path());
    const Result k = killed.wait();
    ::unsetenv("FUSELAB_KILL_AT");
    reap_orphans();
    // the kill point's process got SIGKILL: the run's own (signal 9) or a worker (the run fails, exit 1)
    EXPECT_TRUE(k.signal == SIGKILL || k.exit_code == 1) << "exit " << k.exit_code << " signal " << k.signal << ": " << k.err;
    const Result res = Process(args(out, {"--resume"}), tmp.path(), tmp.path()).wait();
    ASSERT_EQ(res.exit_code, 0) << res.err;
    expect_same_files(want, out, point);
  }

  // a random moment: SIGKILL to the run's process after a share of the full run's time
  std::mt19937 rng(20261218);
  const double share = std::uniform_real_distribution<double>(0.15, 0.85)(rng);
  const fs::path out = tmp.path() / "killed_random";
  Process victim(args(out), tmp.path(), tmp.path());
  std::this_thread::sleep_for(std::chrono::duration<double>(share * full_s));
  victim.send(SIGKILL);
  const Result v = victim.wait();
  reap_orphans();
  RecordProperty("kill_after_share", std::to_string(share));
  if (v.exit_code == 0) GTEST_LOG_(INFO) << "the run finished before the kill at " << share << " of " << full_s << " s";
  const Result res = Process(args(out, {"--resume"}), tmp.path(), tmp.path()).wait();
  ASSERT_EQ(res.exit_code, 0) << res.err;
  expect_same_files(want, out, "random kill");

  // the inputs differ: refused with one line naming what differs, the folder left as it was
  const auto before = files_of(out);
  const Result mismatch = Process({"paper", "--jobs", "2", "--reps", "4", "--no-snapshots", "--out", out.string(), "--resume"},
                                  tmp.path(), tmp.path())
                              .wait();
  EXPECT_EQ(mismatch.exit_code, 2);
  EXPECT_EQ(mismatch.err, "fuselab: " + (out / ".fuselab-run.json").string() +
                              ": cannot resume a different run: experiments scenario1 repetitions: was 5, now 4\n");
  EXPECT_TRUE(files_of(out) == before);
}

}  // namespace
}  // namespace fuselab
