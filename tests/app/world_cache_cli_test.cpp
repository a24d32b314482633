// The world cache seen from the command line (docs/formats.md, "The world cache"): a run gives the
// same bytes with a cold cache, a warm one and --no-cache; --no-cache and FUSELAB_NO_CACHE neither
// read nor write it; a corrupt entry or a cache that cannot be written never shows.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fuselab_process.h"

namespace fuselab::test {
namespace {

const std::string kWorld = FUSELAB_SOURCE_DIR "/worlds/scenario1.sdf";

/// Sets an environment variable for the scope (the fuselab processes started inherit it).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    const char* old = std::getenv(name);
    if (old) saved_ = old, had_ = true;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (had_) ::setenv(name_, saved_.c_str(), 1);
    else ::unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::string saved_;
  bool had_ = false;
};

std::vector<std::string> drive(const std::string& out) {
  return {"drive", kWorld, "--start", "0.5,-3,0", "--weights", "avoid=1,wander=12", "--duration", "2", "--out", out};
}

/// The cache's entries (the files of its worlds folder).
std::vector<fs::path> entries(const fs::path& xdg) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(xdg / "fuselab" / "worlds", ec)) out.push_back(e.path());
  return out;
}

void expect_same_outputs(const fs::path& a, const fs::path& b) {
  ASSERT_EQ(listing(a), listing(b));
  for (const std::string& f : listing(a)) EXPECT_EQ(slurp(a / f), slurp(b / f)) << f << " differs";
}

TEST(WorldCacheCli, ColdWarmAndNoCacheRunsWriteTheSameBytes) {
  TempDir dir;
  const ScopedEnv xdg("XDG_CACHE_HOME", (dir.path() / "xdg").string());
  const ScopedEnv on("FUSELAB_NO_CACHE", "0");
  std::vector<std::string> args = drive("nocache");
  args.push_back("--no-cache");
  Result r = run_fuselab(args, dir.path(), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(entries(dir.path() / "xdg").empty()) << "--no-cache wrote the cache";
  r = run_fuselab(drive("cold"), dir.path(), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<fs::path> kept = entries(dir.path() / "xdg");
  ASSERT_EQ(kept.size(), 1u);
  const auto written = fs::last_write_time(kept[0]);
  r = run_fuselab(drive("warm"), dir.path(), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  expect_same_outputs(dir.path() / "nocache", dir.path() / "cold");
  expect_same_outputs(dir.path() / "cold", dir.path() / "warm");
  EXPECT_GE(fs::last_write_time(kept[0]), written) << "a hit did not mark its entry as used";
}

TEST(WorldCacheCli, TheEnvironmentTurnsItOffAsNoCacheDoes) {
  TempDir dir;
  const ScopedEnv xdg("XDG_CACHE_HOME", (dir.path() / "xdg").string());
  const ScopedEnv off("FUSELAB_NO_CACHE", "1");
  const Result r = run_fuselab(drive("run"), dir.path(), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(entries(dir.path() / "xdg").empty());
}

TEST(WorldCacheCli, ACorruptEntryIsRewrittenAndAnUnwritableCacheIsSilent) {
  TempDir dir;
  const ScopedEnv on("FUSELAB_NO_CACHE", "0");
  {
    const ScopedEnv xdg("XDG_CACHE_HOME", (dir.path() / "xdg").string());
    Result r = run_fuselab(drive("first"), dir.path(), dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<fs::path> kept = entries(dir.path() / "xdg");
    ASSERT_EQ(kept.size(), 1u);
    const std::string good = slurp(kept[0]);
    { std::ofstream(kept[0], std::ios::binary | std::ios::trunc) << good.substr(0, good.size() / 3); }
    r = run_fuselab(drive("second"), dir.path(), dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_EQ(slurp(kept[0]), good) << "the corrupt entry was not rewritten";
    expect_same_outputs(dir.path() / "first", dir.path() / "second");
  }
  // a cache folder that cannot be made (below /proc, read-only even for root)
  const ScopedEnv xdg("XDG_CACHE_HOME", "/proc/fuselab-no-cache");
  const Result r = run_fuselab(drive("third"), dir.path(), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  expect_same_outputs(dir.path() / "first", dir.path() / "third");
}

TEST(WorldCacheCli, EveryCommandThatLoadsAWorldTakesNoCache) {
  TempDir dir;
  for (const char* cmd : {"drive", "demo", "paper", "run", "render", "scan", "map", "bench", "calibrate", "teach", "view"}) {
    const Result r = run_fuselab({cmd, "--help"}, dir.path(), dir.path());
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("--no-cache"), std::string::npos) << cmd << " has no --no-cache";
  }
}

}  // namespace
}  // namespace fuselab::test
