// A sweep into a folder through the module's API: the same bytes with one process and with three,
// shards that together hold the whole run's units, the manifest, and the errors of bad shard folders.
#include "experiment/sweep.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>

#include "core/error.h"
#include "core/files.h"

namespace fuselab {
namespace {

namespace fs = std::filesystem;
const std::string kSource = FUSELAB_SOURCE_DIR;

struct TempDir {
  fs::path p;
  explicit TempDir(const std::string& name) : p(fs::temp_directory_path() / ("fuselab_sweep_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(p);
    fs::create_directories(p);
  }
  ~TempDir() { fs::remove_all(p); }
  std::string str() const { return p.string(); }
};

// Every file under `dir`, by its relative path, with its bytes.
std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = read_file(e.path());
  return out;
}

// Scenario 2 at one repetition, without snapshots: 2 units (its demonstrations traverse and avoid).
std::vector<LoadedExperiment> scenario2(int jobs) {
  auto xs = load_experiments({kSource + "/config/scenario2.yaml"}, "", "", jobs, false);
  xs[0].experiment.repetitions = 1;
  return xs;
}

SweepOptions options(int jobs, const std::string& shard = "1/1") {
  SweepOptions o;
  o.jobs = jobs;
  o.snapshots = false;
  o.shard = shard;
  return o;
}

TEST(Sweep, ThreeProcessesWriteTheSameBytesAsOne) {
  TempDir one("one"), three("three");
  run_sweep(one.str(), scenario2(1), options(1));
  run_sweep(three.str(), scenario2(3), options(3));
  const auto a = files_of(one.p), b = files_of(three.p);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.count("units/scenario2_traverse_rep1.json") + a.count("units/scenario2_avoid_rep1.json"), 2u);
  EXPECT_EQ(a.count("manifest.json"), 1u);
  EXPECT_FALSE(fs::exists(three.p / ".parts"));  // the workers' parts are joined and gone
  for (const auto& [name, bytes] : a) {
    ASSERT_EQ(b.count(name), 1u) << name;
    EXPECT_TRUE(bytes == b.at(name)) << name << " differs";
  }
  const nlohmann::json m = read_manifest(one.str());
  EXPECT_EQ(m["kind"], "run");
  EXPECT_EQ(m["shard"], "1/1");
  EXPECT_EQ(m["experiments"][0]["name"], "scenario2");
  EXPECT_EQ(read_units(one.str()).size(), 2u);
}

TEST(Sweep, TwoShardsHoldTheWholeRunsUnits) {
  TempDir whole("whole"), s1("s1"), s2("s2");
  run_sweep(whole.str(), scenario2(1), options(1));
  run_sweep(s1.str(), scenario2(1), options(1, "1/2"));
  run_sweep(s2.str(), scenario2(1), options(1, "2/2"));
  const auto w = files_of(whole.p / "units"), a = files_of(s1.p / "units"), b = files_of(s2.p / "units");
  ASSERT_EQ(w.size(), 2u);
  ASSERT_EQ(a.size(), 1u);  // shard_units deals the units out, one each here
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NE(a.begin()->first, b.begin()->first);
  for (const auto* part : {&a, &b})
    for (const auto& [name, bytes] : *part) {
      ASSERT_EQ(w.count(name), 1u) << name;
      EXPECT_TRUE(bytes == w.at(name)) << name;
    }
  EXPECT_EQ(read_manifest(s2.str())["shard"], "2/2");
}

TEST(Sweep, ParseShardTakesIOverN) {
  int i = -1, n = -1;
  parse_shard("3/4", i, n);
  EXPECT_EQ(i, 2);
  EXPECT_EQ(n, 4);
  for (const char* bad : {"0/4", "5/4", "4", "a/b", "1/0", "/", ""}) {
    try {
      parse_shard(bad, i, n);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "--shard") << bad;
      EXPECT_EQ(e.message(), std::string("expected I/N with 1 <= I <= N, got '") + bad + "'");
    }
  }
}

TEST(Sweep, MergeRefusesAFolderThatIsNoShard) {
  TempDir d("merge");
  const std::string missing = d.str() + "/nothing";
  try {
    merge_sweeps({missing}, d.str() + "/out", false);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), missing);
    EXPECT_EQ(e.message(), "not a folder of shard outputs");
  }
  fs::create_directories(d.p / "broken");
  write_file_atomic(d.str() + "/broken/manifest.json", "{ not json");
  try {
    read_manifest(d.str() + "/broken");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), d.str() + "/broken/manifest.json");
    EXPECT_EQ(e.message().rfind("not a FuseLab manifest: ", 0), 0u) << e.message();
  }
  EXPECT_FALSE(fs::exists(d.p / "out"));
}

}  // namespace
}  // namespace fuselab
