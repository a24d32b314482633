// SIGINT and SIGTERM during a long `fuselab drive` (a simulated day in worlds/arena100.sdf, stopped after 1.5 s):
// the process ends with 128 + the signal, says in one line where the run was, and leaves no file in
// its output folder (no half-written trajectory, no temporary).
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <string>
#include <thread>
#include <vector>

#include "fuselab_process.h"

namespace {

using namespace fuselab::test;
using namespace std::chrono_literals;

const std::vector<std::string> kLongDrive = {"drive", FUSELAB_SOURCE_DIR "/worlds/arena100.sdf", "--start", "0,0,0",
                                             "--cmd", "0.2,0.4", "--duration", "86400", "--out", "out"};

void interrupt_while_driving(int sig, const std::string& said) {
  TempDir tmp;
  const fs::path cwd = tmp.path() / "cwd", capture = tmp.path() / "capture";
  fs::create_directories(cwd);
  fs::create_directories(capture);
  Process p(kLongDrive, cwd, capture);
  ASSERT_TRUE(p.started());
  // The output folder is made once the inputs are loaded, just before the robot starts driving.
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (!fs::exists(cwd / "out") && p.running() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(fs::exists(cwd / "out")) << slurp(capture / "stderr");
  std::this_thread::sleep_for(1500ms);
  ASSERT_TRUE(p.running()) << "the day-long run ended before the signal: " << slurp(capture / "stderr");
  p.send(sig);
  const Result r = p.wait(60s);
  EXPECT_EQ(r.exit_code, 128 + sig) << r.err;
  EXPECT_EQ(r.err, "fuselab: " + said + " while driving; no partial output file was left\n");
  EXPECT_TRUE(listing(cwd / "out").empty()) << "left " << listing(cwd / "out").size() << " files";
  EXPECT_EQ(listing(cwd), std::vector<std::string>{"out"});
}

TEST(Signals, SigintDuringADriveLeavesNoFile) { interrupt_while_driving(SIGINT, "interrupted (SIGINT)"); }

TEST(Signals, SigtermDuringADriveLeavesNoFile) { interrupt_while_driving(SIGTERM, "terminated (SIGTERM)"); }

// A signal at any moment, also while the outputs are being written: whatever is in the folder then is
// a whole file (trajectory.csv with every row of its trajectory.json's count), never a temporary.
TEST(Signals, AtAnyMomentEveryFileLeftIsWhole) {
  const std::vector<std::string> drive = {"drive", FUSELAB_SOURCE_DIR "/worlds/scenario1.sdf", "--start", "0,0,0",
                                          "--cmd", "0.2,0.4", "--duration", "60", "--out", "out"};
  for (int delay_ms : {300, 600, 900, 1200, 1500, 1800}) {
    TempDir tmp;
    const fs::path cwd = tmp.path() / "cwd", capture = tmp.path() / "capture";
    fs::create_directories(cwd);
    fs::create_directories(capture);
    Process p(drive, cwd, capture);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    p.send(SIGTERM);
    const Result r = p.wait(60s);
    // Done, stopped by its handler, or (on a slow machine) killed before main() installed the handler,
    // when nothing can have been written yet.
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 128 + SIGTERM || r.signal == SIGTERM)
        << delay_ms << " ms: " << r.exit_code << " " << r.err;
    if (!fs::exists(cwd / "out")) continue;
    for (const auto& f : listing(cwd / "out")) {
      EXPECT_EQ(f.find(".tmp"), std::string::npos) << delay_ms << " ms: a temporary was left: " << f;
      const std::string text = slurp(cwd / "out" / f);
      ASSERT_FALSE(text.empty()) << f;
      EXPECT_EQ(text.back(), '\n') << delay_ms << " ms: " << f << " is cut short";
    }
    if (fs::exists(cwd / "out" / "trajectory.csv") && fs::exists(cwd / "out" / "trajectory.json")) {
      const std::string csv = slurp(cwd / "out" / "trajectory.csv"), json = slurp(cwd / "out" / "trajectory.json");
      const long rows = std::count(csv.begin(), csv.end(), '\n') - 1;
      EXPECT_NE(json.find("\"rows\": " + std::to_string(rows)), std::string::npos) << delay_ms << " ms";
    }
  }
}

}  // namespace
