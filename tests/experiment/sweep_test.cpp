// A sweep into a folder through the module's API: the same bytes with one process and with three,
// shards that together hold the whole run's units, the manifest, and the errors of bad shard folders.
#include "experiment/sweep.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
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

ino_t inode(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_ino;
}

SweepOptions resuming(int jobs) {
  SweepOptions o = options(jobs);
  o.resume = true;
  return o;
}

TEST(SweepResume, KeepsTheFinishedUnitRunsTheOtherAndRemovesStaleTemporaries) {
  TempDir whole("rw"), cut("rc");
  run_sweep(whole.str(), scenario2(1), options(1));
  run_sweep(cut.str(), scenario2(1), options(1));
  // as if killed after the first unit: the second's unit file gone, a temporary left behind
  fs::remove(cut.p / "units/scenario2_avoid_rep1.json");
  fs::remove(cut.p / "manifest.json");
  write_file_atomic(cut.str() + "/recordings/scenario2_avoid_rep1.csv.tmp.4242", "half a row");
  const ino_t kept = inode(cut.p / "units/scenario2_traverse_rep1.json");
  run_sweep(cut.str(), scenario2(1), resuming(1));
  EXPECT_EQ(inode(cut.p / "units/scenario2_traverse_rep1.json"), kept) << "the finished unit was written again";
  EXPECT_FALSE(fs::exists(cut.p / "recordings/scenario2_avoid_rep1.csv.tmp.4242"));
  const auto a = files_of(whole.p), b = files_of(cut.p);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) EXPECT_TRUE(b.count(name) && b.at(name) == bytes) << name;
}

TEST(SweepResume, AUnitWhoseBytesDoNotMatchItsRecordedHashRunsAgain) {
  TempDir whole("hw"), cut("hc");
  run_sweep(whole.str(), scenario2(1), options(1));
  run_sweep(cut.str(), scenario2(1), options(1));
  const fs::path unit = cut.p / "units/scenario2_traverse_rep1.json";
  const std::string bytes = read_file(unit);
  write_file_atomic(unit, bytes.substr(0, bytes.size() / 2));  // a unit cut short
  run_sweep(cut.str(), scenario2(2), resuming(2));
  EXPECT_TRUE(read_file(unit) == read_file(whole.p / "units/scenario2_traverse_rep1.json"));
  EXPECT_TRUE(read_file(cut.p / ".fuselab-run.json") == read_file(whole.p / ".fuselab-run.json"));
}

TEST(SweepResume, RefusesAFolderOfAnotherRunNamingWhatDiffers) {
  TempDir d("rf");
  run_sweep(d.str(), scenario2(1), options(1));
  auto xs = scenario2(1);
  xs[0].experiment.seed = 9;
  try {
    run_sweep(d.str(), xs, resuming(1));
    ADD_FAILURE() << "resumed another run";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), d.str() + "/.fuselab-run.json");
    EXPECT_EQ(e.message(), "cannot resume a different run: experiments scenario2 seed: was 2, now 9");
  }
  SweepOptions other = resuming(1);
  other.shard = "1/2";
  try {
    run_sweep(d.str(), scenario2(1), other);
    ADD_FAILURE() << "resumed another shard";
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "cannot resume a different run: shard: was \"1/1\", now \"1/2\"");
  }
}

TEST(SweepResume, TheFolderRules) {
  TempDir d("fr");
  try {
    prepare_sweep_dir(d.str(), true, true);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--resume");
  }
  prepare_sweep_dir(d.str() + "/new", false, true);  // missing: a fresh run
  EXPECT_TRUE(fs::is_directory(d.p / "new"));
  fs::create_directories(d.p / "other");
  write_file_atomic(d.str() + "/other/notes.txt", "mine");
  try {
    prepare_sweep_dir(d.str() + "/other", false, true);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--out");
    EXPECT_EQ(e.message(), d.str() + "/other holds no FuseLab run to resume (no .fuselab-run.json)");
  }
  EXPECT_TRUE(fs::exists(d.p / "other/notes.txt"));
}

}  // namespace
}  // namespace fuselab
