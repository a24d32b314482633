// fuselab paper through the binary when the snapshots cannot be drawn: an OSMesa that cannot be loaded
// fails the command with exit 1 and one line naming the library, whether the parent loads it before
// forking its workers (--jobs 2, runner.h's preload_snapshot_inputs) or the one process loads it at
// its first snapshot (--jobs 1); it writes no unit files. --no-snapshots never loads it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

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

TEST_F(MissingOsMesa, PaperWithWorkersFailsBeforeForkingWithOneLine) {
  TempDir dir;
  const Result r = run_fuselab({"paper", "--reps", "1", "--jobs", "2", "--out", "out"}, dir.path(), dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(kMissing), std::string::npos) << r.err;
  EXPECT_EQ(files_in(dir.path() / "out"), 0u);
}

TEST_F(MissingOsMesa, PaperInOneProcessFailsAtTheFirstSnapshotWithOneLine) {
  TempDir dir;
  const Result r = run_fuselab({"paper", "--reps", "1", "--jobs", "1", "--out", "out"}, dir.path(), dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(kMissing), std::string::npos) << r.err;
  EXPECT_EQ(files_in(dir.path() / "out"), 0u);
}

TEST_F(MissingOsMesa, PaperWithoutSnapshotsNeverLoadsIt) {
  TempDir dir;
  const Result r = run_fuselab({"paper", "--reps", "1", "--jobs", "2", "--no-snapshots", "--out", "out"}, dir.path(), dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "table1.json"));
}

}  // namespace
}  // namespace fuselab::test
