// Every kind of output FuseLab writes, tried on a full file system (a small tmpfs, filled up) and on a
// read-only bind mount, both made inside a mount namespace this test process creates: the run exits
// 1 with one line naming the file it could not write, leaves no temporary (*.tmp.*) and nothing
// half-written (every file it did leave is byte for byte the file an unhindered run writes). A paper
// run that fills its disk half way is resumed after the space is freed and ends with the unhindered
// run's bytes. Where the mount namespace cannot be made (not root, no CAP_SYS_ADMIN), the tests fail:
// they do not skip.
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "fuselab_process.h"

namespace fs = std::filesystem;
using namespace fuselab::test;

namespace {

const std::string kSrc = FUSELAB_SOURCE_DIR "/";
const std::string kBad = FUSELAB_TEST_DATA_DIR "/bad/";

// This process (and the fuselab processes it starts) in a mount namespace of its own, whose mounts
// propagate nowhere: what the tests mount is gone when the process ends. Empty when that worked.
std::string enter_mount_namespace() {
  static const std::string error = [] {
    if (::unshare(CLONE_NEWNS) != 0) return std::string("unshare(CLONE_NEWNS): ") + std::strerror(errno);
    if (::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0)
      return std::string("mount --make-rprivate /: ") + std::strerror(errno);
    return std::string();
  }();
  return error;
}

std::string mount_tmpfs(const fs::path& at, std::size_t bytes) {
  fs::create_directories(at);
  const std::string opts = "size=" + std::to_string(bytes) + ",mode=0755";
  if (::mount("fuselab-test", at.c_str(), "tmpfs", 0, opts.c_str()) != 0)
    return "mount tmpfs on " + at.string() + ": " + std::strerror(errno);
  return "";
}

// Fills the file system of `dir` with dir/filler until a write fails with ENOSPC.
std::string fill(const fs::path& dir) {
  std::FILE* f = std::fopen((dir / "filler").c_str(), "wb");
  if (!f) return std::string("cannot create the filler: ") + std::strerror(errno);
  const std::vector<char> block(4096, 'x');
  while (std::fwrite(block.data(), 1, block.size(), f) == block.size()) {
  }
  std::fclose(f);
  return "";
}

std::string mount_read_only(const fs::path& at) {
  fs::create_directories(at);
  if (::mount(at.c_str(), at.c_str(), nullptr, MS_BIND, nullptr) != 0) return std::string("bind mount: ") + std::strerror(errno);
  if (::mount(nullptr, at.c_str(), nullptr, MS_BIND | MS_REMOUNT | MS_RDONLY, nullptr) != 0)
    return std::string("remount read-only: ") + std::strerror(errno);
  return "";
}

// Every regular file below `dir` by relative path, with its bytes (hidden files included).
std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return out;
}

/// One output-writing command. "@out" in args stands for the output (folder or file) under test,
/// "@src/" for the source tree, "@bad/" for tests/data/bad/, "@pre" for a folder `pre` filled.
struct OutputCase {
  const char* name;
  std::vector<std::string> args;
  std::string out;                     ///< the output's name (a folder or a file)
  std::vector<std::string> pre = {};   ///< run first into "@pre" (e.g. the shard that merge joins)
};

void PrintTo(const OutputCase& c, std::ostream* os) { *os << c.name; }

std::vector<OutputCase> cases() {
  const std::vector<std::string> drive = {"drive", "@bad/good_small.sdf", "--start", "0,0,0", "--cmd", "0.2,0", "--duration", "1"};
  auto with = [](std::vector<std::string> a, const std::vector<std::string>& more) {
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  const std::vector<std::string> paper = {"paper", "--jobs", "2", "--reps", "1", "--no-snapshots"};
  return {
      {"drive", with(drive, {"--out", "@out"}), "run"},
      {"drive_snapshots", with(drive, {"--snapshot-every", "0.5", "--out", "@out"}), "run"},
      {"drive_video", with(drive, {"--out", "@out/run", "--video", "@out/run.mp4", "--fps", "5"}), "films"},
      {"demo", {"demo", "@src/config/scenario2.yaml", "--demo", "traverse", "--out", "@out"}, "demo"},
      {"paper", with(paper, {"--out", "@out"}), "paper"},
      {"paper_snapshots", {"paper", "--jobs", "1", "--reps", "1", "--out", "@out"}, "paper"},
      {"run", {"run", "@src/config/scenario1.yaml", "--shard", "1/15", "--no-snapshots", "--out", "@out"}, "run"},
      {"merge", {"merge", "@pre", "--out", "@out"}, "merged", with(paper, {"--shard", "1/1", "--out", "@pre"})},
      {"map", {"map", "@src/config/scenario3.yaml", "--start", "fork", "--weights-grid", "wander=1:2:2", "--weights", "attract=1",
               "--out", "@out"}, "m.csv"},
      {"render", {"render", "@src/worlds/scenario1.sdf", "--pose", "0.5,-3,0", "--overhead", "--out", "@out"}, "top.png"},
      {"world", {"world", "corridors", "--widths", "0.7,1.2", "--out", "@out"}, "w.sdf"},
  };
}

std::vector<std::string> expand(const std::vector<std::string>& args, const fs::path& out, const fs::path& pre) {
  std::vector<std::string> a;
  for (std::string s : args) {
    for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
             {"@out", out.string()}, {"@pre", pre.string()}, {"@src/", kSrc}, {"@bad/", kBad}})
      for (std::size_t at; (at = s.find(key)) != std::string::npos;) s.replace(at, key.size(), value);
    a.push_back(s);
  }
  return a;
}

void expect_one_line_naming(const Result& r, const fs::path& where) {
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("fuselab: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line: " << r.err;
  EXPECT_NE(r.err.find(where.string()), std::string::npos) << "names no file under " << where << ": " << r.err;
  EXPECT_EQ(r.err.find("terminate called"), std::string::npos) << r.err;
}

void expect_no_temporaries(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "left behind: " << e.path();
}

class OutputFailure : public ::testing::TestWithParam<OutputCase> {
 protected:
  void SetUp() override {
    const std::string ns = enter_mount_namespace();
    ASSERT_EQ(ns, "") << "the test needs its own mount namespace (root or CAP_SYS_ADMIN)";
    const OutputCase& c = GetParam();
    fs::create_directories(tmp_.path() / "cwd");
    fs::create_directories(tmp_.path() / "capture");
    if (!c.pre.empty()) {
      const Result p = run_fuselab(expand(c.pre, {}, pre()), cwd(), capture());
      ASSERT_EQ(p.exit_code, 0) << p.err;
    }
    // what the command writes where nothing stops it
    const fs::path ref_dir = tmp_.path() / "reference";
    fs::create_directories(ref_dir);
    const Result r = run_fuselab(expand(c.args, ref_dir / c.out, pre()), cwd(), capture());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    reference_ = files_of(ref_dir);
    ASSERT_FALSE(reference_.empty());
  }
  fs::path cwd() const { return tmp_.path() / "cwd"; }
  fs::path capture() const { return tmp_.path() / "capture"; }
  fs::path pre() const { return tmp_.path() / "pre"; }

  TempDir tmp_;
  std::map<std::string, std::string> reference_;
};

TEST_P(OutputFailure, OnAFullDiskExitsOneNamingTheFileAndLeavesOnlyWholeFiles) {
  const OutputCase& c = GetParam();
  const fs::path disk = tmp_.path() / "full";
  ASSERT_EQ(mount_tmpfs(disk, 256 * 1024), "");
  ASSERT_EQ(fill(disk), "");
  const Result r = run_fuselab(expand(c.args, disk / c.out, pre()), cwd(), capture());
  expect_one_line_naming(r, disk);
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  expect_no_temporaries(disk);
  for (const auto& [name, bytes] : files_of(disk)) {
    if (name == "filler") continue;
    const auto it = reference_.find(name);
    ASSERT_NE(it, reference_.end()) << name << " is no file of the run";
    EXPECT_TRUE(it->second == bytes) << name << " is half-written (" << bytes.size() << " of " << it->second.size() << " bytes)";
  }
  EXPECT_EQ(::umount(disk.c_str()), 0) << std::strerror(errno);
}

TEST_P(OutputFailure, OnAReadOnlyMountExitsOneNamingTheFileAndWritesNothing) {
  const OutputCase& c = GetParam();
  const fs::path ro = tmp_.path() / "ro";
  ASSERT_EQ(mount_read_only(ro), "");
  const Result r = run_fuselab(expand(c.args, ro / c.out, pre()), cwd(), capture());
  expect_one_line_naming(r, ro);
  EXPECT_NE(r.err.find("Read-only file system"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(ro)) << "the run wrote into the read-only mount";
  EXPECT_EQ(::umount(ro.c_str()), 0) << std::strerror(errno);
}

INSTANTIATE_TEST_SUITE_P(Outputs, OutputFailure, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<OutputCase>& i) { return std::string(i.param.name); });

// A paper run whose disk fills half way fails with one line and keeps what it finished; once space is
// freed (the tmpfs grown), --resume completes it with the bytes of a run that never ran short.
TEST(OutputFailureResume, APaperRunThatFilledItsDiskResumesOnceSpaceIsFreed) {
  ASSERT_EQ(enter_mount_namespace(), "") << "the test needs its own mount namespace (root or CAP_SYS_ADMIN)";
  TempDir tmp;
  // one process: its units are finished one after the other, so a disk that fills half way has some
  const std::vector<std::string> paper = {"paper", "--jobs", "1", "--reps", "2", "--no-snapshots", "--out"};
  auto args = [&](const fs::path& out, const std::vector<std::string>& more = {}) {
    std::vector<std::string> a = paper;
    a.push_back(out.string());
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  const Result whole = run_fuselab(args(tmp.path() / "whole"), tmp.path(), tmp.path());
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const auto want = files_of(tmp.path() / "whole");
  std::size_t pages = 0;  // what the finished run takes on a tmpfs: whole 4 KiB pages per file
  for (const auto& [name, bytes] : want) pages += (bytes.size() + 4095) / 4096;

  const fs::path disk = tmp.path() / "disk";
  ASSERT_EQ(mount_tmpfs(disk, pages / 2 * 4096), "");
  const fs::path out = disk / "paper";
  const Result cut = run_fuselab(args(out), tmp.path(), tmp.path());
  expect_one_line_naming(cut, disk);
  EXPECT_NE(cut.err.find("No space left on device"), std::string::npos) << cut.err;
  expect_no_temporaries(disk);
  const auto kept = files_of(out);
  EXPECT_EQ(kept.count(".fuselab-run.json"), 1u) << "the failed run kept no run record";
  for (const auto& [name, bytes] : kept)
    if (name.rfind(".parts/", 0) != 0 && name != ".fuselab-run.json") {
      ASSERT_EQ(want.count(name), 1u) << name;
      EXPECT_TRUE(want.at(name) == bytes) << name << " is half-written";
    }

  std::size_t units_kept = 0;
  for (const auto& [name, bytes] : kept) units_kept += name.rfind("units/", 0) == 0;
  EXPECT_GT(units_kept, 0u) << "the disk filled before any unit was finished: nothing for --resume to keep";
  RecordProperty("units_kept", static_cast<int>(units_kept));

  const std::string bigger = "size=" + std::to_string(pages * 4 * 4096);
  ASSERT_EQ(::mount(nullptr, disk.c_str(), nullptr, MS_REMOUNT, bigger.c_str()), 0) << std::strerror(errno);
  const Result resumed = run_fuselab(args(out, {"--resume"}), tmp.path(), tmp.path());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto got = files_of(out);
  for (const auto& [name, bytes] : want) {
    ASSERT_EQ(got.count(name), 1u) << name << " is missing";
    EXPECT_TRUE(got.at(name) == bytes) << name << " differs from the uninterrupted run";
  }
  for (const auto& [name, bytes] : got) EXPECT_EQ(want.count(name), 1u) << name << " is extra";
  EXPECT_EQ(::umount(disk.c_str()), 0) << std::strerror(errno);
}

}  // namespace
