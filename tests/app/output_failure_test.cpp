// Every kind of output FuseLab writes, tried on a full file system (a small tmpfs, filled up) and on a
// read-only bind mount, both made inside a mount namespace this test process creates: the run exits
// 1 with one line naming the file it could not write, leaves no temporary (*.tmp.*) and nothing
// half-written (every file it did leave is byte for byte the file an unhindered run writes). A paper
// run that fills its disk half way is resumed after the space is freed and ends with the unhindered
// run's bytes. As root the namespace is the process's own; as any other user it comes with a user
// namespace (support/mount_namespace.h). They skip, naming the kernel feature, only where the kernel
// refuses both (unprivileged user namespaces disabled, or a chroot entered by a non-root user).
#include <gtest/gtest.h>
#include <grp.h>
#include <sched.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "fuselab_process.h"
#include "support/mount_namespace.h"

namespace fs = std::filesystem;
using namespace fuselab::test;

namespace {

const std::string kSrc = FUSELAB_SOURCE_DIR "/";
const std::string kBad = FUSELAB_TEST_DATA_DIR "/bad/";

// The test's own folder `dir`, in this process's mount namespace (support/mount_namespace.h), with
// nothing mounted below it seen outside: "" when ready; the test skips with the missing kernel feature
// where no namespace can be made here, and fails on any other error.
#define ENTER_PRIVATE_SCOPE(dir)                                                          \
  do {                                                                                    \
    const MountNamespace& ns = enter_mount_namespace();                                   \
    if (!ns.skip.empty()) GTEST_SKIP() << "no mount namespace: " << ns.skip;              \
    ASSERT_EQ(ns.error, "") << "the test could not make its own mount namespace";         \
    ASSERT_EQ(private_scope(dir), "");                                                    \
  } while (false)

// Undoes the scope's bind mount, if one was needed, before the folder is removed.
struct ScopeGuard {
  fs::path dir;
  ~ScopeGuard() { unbind_scope(dir); }
};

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
  if (::mount(nullptr, at.c_str(), nullptr, MS_BIND | MS_REMOUNT | MS_RDONLY | kept_mount_flags(at), nullptr) != 0)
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
    ENTER_PRIVATE_SCOPE(tmp_.path());
    scoped_ = true;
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
  void TearDown() override {
    if (scoped_) unbind_scope(tmp_.path());
  }

  TempDir tmp_;
  bool scoped_ = false;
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
  TempDir tmp;
  ENTER_PRIVATE_SCOPE(tmp.path());
  const ScopeGuard unbind{tmp.path()};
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

namespace {

// What a normal user's test does where the kernel refuses it a user namespace, and which refusal it met.
struct Refused {
  Result result;
  std::string expected_skip;  ///< the skip line's reason that refusal must give
};

// Runs this test binary with `filter` as a normal user whom the kernel refuses a user namespace:
// - where this process can make one, in a user namespace of its own (this user mapped to root) whose
//   user.max_user_namespaces is 0: a machine whose administrator disabled them, made for the child
//   alone. FUSELAB_TEST_USER_NAMESPACE=1 has the child take the path of a user that is not root
//   (support/mount_namespace.h), which it would otherwise not, being root in its namespace;
// - in a chroot, where the kernel refuses CLONE_NEWUSER (EPERM), as user nobody (65534) there.
Refused run_without_user_namespaces(const fs::path& dir, const std::string& filter) {
  const fs::path out = dir / "out.txt";
  fs::permissions(dir, fs::perms::all);  // nobody writes out.txt in the chroot case
  const uid_t uid = ::geteuid();
  const gid_t gid = ::getegid();
  int ready[2], unshared[2];
  if (::pipe(ready) != 0 || ::pipe(unshared) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(ready[1]);
    ::close(unshared[0]);
    if (::unshare(CLONE_NEWUSER) == 0) {
      if (::write(unshared[1], "u", 1) != 1) ::_exit(125);  // the maps can be written now, not before
      char go;
      if (::read(ready[0], &go, 1) != 1) ::_exit(121);  // the parent has written the maps
      std::ofstream limit("/proc/sys/user/max_user_namespaces");
      limit << "0\n";
      limit.close();
      if (!limit) ::_exit(122);
      ::setenv("FUSELAB_TEST_USER_NAMESPACE", "1", 1);
    } else {
      if (errno != EPERM || ::write(unshared[1], "c", 1) != 1) ::_exit(120);
      if (::geteuid() == 0 && (::setgroups(0, nullptr) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(123);
    }
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0) ::_exit(124);
    ::dup2(o, 1);
    ::dup2(o, 2);
    const std::string f = "--gtest_filter=" + filter;
    ::execl("/proc/self/exe", "test_app", f.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(ready[0]);
  ::close(unshared[1]);
  char way = 0;
  (void)!::read(unshared[0], &way, 1);
  ::close(unshared[0]);
  Refused r;
  if (way == 'u') {
    const std::string proc = "/proc/" + std::to_string(pid);
    const bool mapped = static_cast<bool>(std::ofstream(proc + "/setgroups") << "deny") &&
                        static_cast<bool>(std::ofstream(proc + "/uid_map") << "0 " << uid << " 1\n") &&
                        static_cast<bool>(std::ofstream(proc + "/gid_map") << "0 " << gid << " 1\n");
    if (mapped) (void)!::write(ready[1], "x", 1);
    r.expected_skip = "user namespaces are disabled (sysctl user.max_user_namespaces = 0)";
  } else {
    r.expected_skip = "the kernel gives no user namespace inside a chroot (CLONE_NEWUSER: EPERM), and the test is not root";
  }
  ::close(ready[1]);
  int st = 0;
  ::waitpid(pid, &st, 0);
  if (WIFEXITED(st)) r.result.exit_code = WEXITSTATUS(st);
  r.result.out = slurp(out);
  return r;
}

}  // namespace

// Where the kernel gives no user namespace, a normal user's output-failure test skips, with the
// feature named in its output, and gtest counts it as skipped: it neither passes nor fails.
TEST(MountNamespaceSkip, WhereTheKernelRefusesUserNamespacesANormalUsersTestSkipsNamingWhy) {
  TempDir tmp;
  const Refused refused = run_without_user_namespaces(tmp.path(), "Outputs/OutputFailure.OnAReadOnlyMount*/world");
  const Result& r = refused.result;
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("[  SKIPPED ] Outputs/OutputFailure.OnAReadOnlyMountExitsOneNamingTheFileAndWritesNothing/world"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no mount namespace: " + refused.expected_skip), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[  SKIPPED ] 1 test"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("[  FAILED  ]"), std::string::npos) << r.out;
}
