// The world cache (world/world_cache.h): a hit gives bit for bit the world a parse gives, and only
// for the same text, path, code identity and mesh files; entries are bounded, whole under concurrent
// writers, and a corrupt, missing, read-only or full cache costs a parse, never a failure.
#include "world/world_cache.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/files.h"
#include "world/sdf_loader.h"
#include "world/world_codec.h"

namespace fuselab {
namespace {

namespace fs = std::filesystem;
const std::string kData = FUSELAB_TEST_DATA_DIR "/worlds";

std::string box_world(const std::string& name, double x) {
  return "<?xml version=\"1.0\"?>\n<sdf version=\"1.7\">\n  <world name=\"" + name +
         "\">\n    <model name=\"box\">\n      <static>true</static>\n      <pose>" + std::to_string(x) +
         " 0 0.5 0 0 0</pose>\n      <link name=\"l\">\n        <collision name=\"c\"><geometry><box><size>1 1 1</size></box></geometry></collision>\n"
         "      </link>\n    </model>\n  </world>\n</sdf>\n";
}

std::string mesh_world(const std::string& uri) {
  return "<?xml version=\"1.0\"?>\n<sdf version=\"1.7\">\n  <world name=\"m\">\n    <model name=\"mesh\">\n"
         "      <static>true</static>\n      <link name=\"l\">\n        <collision name=\"c\"><geometry><mesh><uri>" +
         uri + "</uri></mesh></geometry></collision>\n      </link>\n    </model>\n  </world>\n</sdf>\n";
}

class WorldCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fuselab_world_cache_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  WorldCacheSettings settings(const std::string& identity = "test identity", std::uint64_t max_bytes = 1u << 20) const {
    WorldCacheSettings s;
    s.dir = dir_ / "cache";
    s.identity = identity;
    s.max_bytes = max_bytes;
    return s;
  }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  /// Parses `path` and keeps it in `cache`; gives the parse's world as bytes.
  static std::string parse_and_store(WorldCache& cache, const std::string& path) {
    const std::string text = read_file(path);
    SdfInputs inputs;
    const WorldDesc w = parse_sdf_world(text, path, &inputs);
    cache.store(path, text, w, inputs);
    return encode_world(w);
  }
  std::vector<fs::path> files_in_cache() const {
    std::vector<fs::path> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir_ / "cache", ec)) out.push_back(e.path());
    return out;
  }
  fs::path dir_;
};

TEST_F(WorldCacheTest, AHitIsTheParsedWorldBitForBit) {
  const std::string features = (dir_ / "features.sdf").string();
  fs::copy_file(kData + "/features.sdf", features);
  fs::copy(kData + "/meshes", dir_ / "meshes", fs::copy_options::recursive);
  WorldCache cache(settings());
  const std::string text = read_file(features);
  EXPECT_FALSE(cache.lookup(features, text).has_value());
  const std::string parsed = parse_and_store(cache, features);
  ASSERT_TRUE(fs::is_regular_file(cache.entry_path(features, text)));
  const std::optional<WorldDesc> hit = cache.lookup(features, text);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(encode_world(*hit), parsed);
  // a second cache on the same folder (another process, a later run) is served the same
  WorldCache later(settings());
  const std::optional<WorldDesc> again = later.lookup(features, text);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(encode_world(*again), parsed);
  EXPECT_EQ(cache.stats().hits, 1);
  EXPECT_EQ(cache.stats().misses, 1);
  EXPECT_EQ(cache.stats().stores, 1);
}

// A generated world (in no file: calibration's passages, generalisation's corridors) goes through the
// process's cache under its name: parsed once, then served bit for bit, and another text under the
// same name is parsed again.
TEST_F(WorldCacheTest, AGeneratedWorldIsParsedOnceUnderItsName) {
  const WorldCacheSettings before = world_cache().settings();
  world_cache().reconfigure(settings());
  const std::string name = "generated corridor 1 m", text = box_world("g", 1.0);
  const std::string parsed = encode_world(parse_sdf_world(text, name));
  const WorldDesc first = load_sdf_text(text, name);
  EXPECT_EQ(encode_world(first), parsed);
  EXPECT_EQ(first.file, name);
  EXPECT_EQ(world_cache().stats().misses, 1);
  EXPECT_EQ(world_cache().stats().stores, 1);
  const WorldDesc second = load_sdf_text(text, name);
  EXPECT_EQ(encode_world(second), parsed);
  EXPECT_EQ(world_cache().stats().hits, 1);
  const WorldDesc other = load_sdf_text(box_world("g", 2.0), name);
  EXPECT_EQ(encode_world(other), encode_world(parse_sdf_world(box_world("g", 2.0), name)));
  EXPECT_NE(encode_world(other), parsed);
  EXPECT_EQ(world_cache().stats().misses, 2);
  world_cache().reconfigure(before);
}

TEST_F(WorldCacheTest, OnlyTheSameTextPathAndCodeIdentityAreServed) {
  const std::string a = write("a.sdf", box_world("a", 1.0));
  WorldCache cache(settings());
  parse_and_store(cache, a);
  const std::string text = read_file(a);
  ASSERT_TRUE(cache.lookup(a, text).has_value());
  // the file's new text: another key, a miss; its parse is the new world
  const std::string changed = box_world("a", 2.0);
  EXPECT_FALSE(cache.lookup(a, changed).has_value());
  // the same text under another path (its WorldDesc names the file it came from)
  const std::string b = write("b.sdf", text);
  EXPECT_FALSE(cache.lookup(b, text).has_value());
  // the same folder read by other code (another build, another libsdformat)
  WorldCache other(settings("another identity"));
  EXPECT_NE(other.entry_path(a, text), cache.entry_path(a, text));
  EXPECT_FALSE(other.lookup(a, text).has_value());
  // an entry written by other code, found under this code's name (as a hash collision would): not served
  other.store(a, text, parse_sdf_world(text, a), SdfInputs{});
  fs::copy_file(other.entry_path(a, text), cache.entry_path(a, text), fs::copy_options::overwrite_existing);
  EXPECT_FALSE(cache.lookup(a, text).has_value());
  EXPECT_EQ(cache.stats().corrupt, 0) << "an intact entry of other code is a miss, not corruption";
}

TEST_F(WorldCacheTest, AMeshThatNowResolvesElsewhereIsParsedAgain) {
  // model://meshes/unit_cube.obj resolves under the first FUSELAB_RESOURCE_PATH folder that holds it
  const fs::path first = dir_ / "first", second = dir_ / "second";
  fs::create_directories(first);
  fs::create_directories(second / "meshes");
  fs::copy_file(kData + "/meshes/unit_cube.obj", second / "meshes" / "unit_cube.obj");
  const char* old = std::getenv("FUSELAB_RESOURCE_PATH");
  const std::string saved = old ? old : "";
  ::setenv("FUSELAB_RESOURCE_PATH", (first.string() + ":" + second.string()).c_str(), 1);
  const std::string w = write("m.sdf", mesh_world("model://meshes/unit_cube.obj"));
  WorldCache cache(settings());
  parse_and_store(cache, w);
  const std::string text = read_file(w);
  const std::optional<WorldDesc> hit = cache.lookup(w, text);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->models[0].links[0].collisions[0].geometry.mesh_path, (second / "meshes" / "unit_cube.obj").string());
  // a mesh of the same name appears in the first folder: the entry no longer holds
  fs::create_directories(first / "meshes");
  fs::copy_file(kData + "/meshes/unit_cube.obj", first / "meshes" / "unit_cube.obj");
  EXPECT_FALSE(cache.lookup(w, text).has_value());
  EXPECT_EQ(parse_sdf_world(text, w).models[0].links[0].collisions[0].geometry.mesh_path,
            (first / "meshes" / "unit_cube.obj").string());
  if (old) ::setenv("FUSELAB_RESOURCE_PATH", saved.c_str(), 1);
  else ::unsetenv("FUSELAB_RESOURCE_PATH");
}

TEST_F(WorldCacheTest, AWorldWithAnIncludeIsNeverKept) {
  // libsdformat reads an included model's files itself, so nothing the cache could check says they are
  // the same: such a world is parsed every time.
  fs::create_directories(dir_ / "models" / "crate");
  std::ofstream(dir_ / "models" / "crate" / "model.config")
      << "<?xml version=\"1.0\"?>\n<model><name>crate</name><version>1.0</version><sdf version=\"1.7\">model.sdf</sdf></model>\n";
  std::ofstream(dir_ / "models" / "crate" / "model.sdf")
      << "<?xml version=\"1.0\"?>\n<sdf version=\"1.7\"><model name=\"crate\"><static>true</static><link name=\"l\">"
         "<collision name=\"c\"><geometry><box><size>1 1 1</size></box></geometry></collision></link></model></sdf>\n";
  const std::string w = write("inc.sdf",
                              "<?xml version=\"1.0\"?>\n<sdf version=\"1.7\">\n  <world name=\"i\">\n"
                              "    <include><uri>models/crate</uri></include>\n  </world>\n</sdf>\n");
  const std::string text = read_file(w);
  SdfInputs inputs;
  const WorldDesc parsed = parse_sdf_world(text, w, &inputs);
  ASSERT_EQ(parsed.models.size(), 1u) << "the include was not followed";
  EXPECT_FALSE(inputs.complete);
  WorldCache cache(settings());
  cache.store(w, text, parsed, inputs);
  EXPECT_FALSE(fs::exists(cache.entry_path(w, text)));
  EXPECT_FALSE(cache.lookup(w, text).has_value());
}

TEST_F(WorldCacheTest, TheLeastRecentlyUsedEntriesGoFirstWhenTheFolderIsOverItsBound) {
  std::vector<std::string> paths;
  for (int i = 0; i < 4; ++i) paths.push_back(write("w" + std::to_string(i) + ".sdf", box_world("w", i)));
  std::vector<std::string> texts;
  for (const auto& p : paths) texts.push_back(read_file(p));
  // learn an entry's size, then bound the folder to three of them
  std::uintmax_t entry = 0;
  {
    WorldCache probe(settings());
    parse_and_store(probe, paths[0]);
    entry = fs::file_size(probe.entry_path(paths[0], texts[0]));
    fs::remove_all(dir_ / "cache");
  }
  WorldCache cache(settings("test identity", 3 * entry + entry / 2));
  auto age = [&](int i, int seconds_ago) {  // a use `seconds_ago` seconds back
    const fs::path e = cache.entry_path(paths[static_cast<std::size_t>(i)], texts[static_cast<std::size_t>(i)]);
    fs::last_write_time(e, fs::file_time_type::clock::now() - std::chrono::seconds(seconds_ago));
  };
  parse_and_store(cache, paths[0]);
  age(0, 300);
  parse_and_store(cache, paths[1]);
  age(1, 200);
  parse_and_store(cache, paths[2]);
  age(2, 100);
  // entry 0 is used again: now entry 1 is the least recently used
  ASSERT_TRUE(cache.lookup(paths[0], texts[0]).has_value());
  parse_and_store(cache, paths[3]);
  EXPECT_EQ(files_in_cache().size(), 3u);
  EXPECT_TRUE(cache.lookup(paths[0], texts[0]).has_value());
  EXPECT_FALSE(cache.lookup(paths[1], texts[1]).has_value()) << "the least recently used entry was kept";
  EXPECT_TRUE(cache.lookup(paths[2], texts[2]).has_value());
  EXPECT_TRUE(cache.lookup(paths[3], texts[3]).has_value());
  EXPECT_EQ(cache.stats().evicted, 1);
  // what a writer killed mid-write leaves: removed by a later write once an hour old, not before
  const fs::path stale = dir_ / "cache" / ".0123456789abcdef.world.tmp.99999.0";
  const fs::path fresh = dir_ / "cache" / ".0123456789abcdef.world.tmp.99998.0";
  std::ofstream(stale) << "half";
  std::ofstream(fresh) << "half";
  fs::last_write_time(stale, fs::file_time_type::clock::now() - std::chrono::hours(2));
  parse_and_store(cache, paths[1]);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(fresh)) << "a temporary another writer may still be writing was removed";
  fs::remove(fresh);
  // a bound below one entry keeps nothing
  WorldCache tiny(settings("test identity", entry / 2));
  parse_and_store(tiny, paths[1]);
  EXPECT_TRUE(files_in_cache().empty());
}

TEST_F(WorldCacheTest, ACorruptEntryIsIgnoredAndRewritten) {
  const std::string a = write("a.sdf", box_world("a", 1.0));
  const std::string text = read_file(a);
  WorldCache cache(settings());
  const std::string parsed = parse_and_store(cache, a);
  const fs::path entry = cache.entry_path(a, text);
  const std::string good = read_file(entry);
  std::string flipped = good;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x10);
  // the lowest bit of the box's x (1.0) in the encoded world: still a WorldDesc's bytes, a world 2e-16 m
  // off, caught only by the entry's checksum
  std::string flipped_number = good;
  {
    const double one = 1.0;
    const std::string bits(reinterpret_cast<const char*>(&one), sizeof one);
    const std::size_t at = good.find(bits, good.find("</sdf>"));
    ASSERT_NE(at, std::string::npos);
    flipped_number[at] = static_cast<char>(flipped_number[at] ^ 0x01);
  }
  const std::vector<std::string> corrupt = {"", "garbage", good.substr(0, good.size() / 2), good.substr(0, good.size() - 1),
                                            flipped, flipped_number, good + "x"};
  int expected = 0;
  for (const std::string& bytes : corrupt) {
    { std::ofstream(entry, std::ios::binary | std::ios::trunc) << bytes; }
    EXPECT_FALSE(cache.lookup(a, text).has_value()) << "served a corrupt entry of " << bytes.size() << " bytes";
    EXPECT_EQ(cache.stats().corrupt, ++expected);
    EXPECT_EQ(parse_and_store(cache, a), parsed);
    const std::optional<WorldDesc> hit = cache.lookup(a, text);
    ASSERT_TRUE(hit.has_value()) << "the parse after a corrupt entry did not rewrite it";
    EXPECT_EQ(encode_world(*hit), parsed);
  }
  // a directory where the entry should be: a miss, and the store leaves it (and fails quietly)
  fs::remove(entry);
  fs::create_directories(entry);
  EXPECT_FALSE(cache.lookup(a, text).has_value());
  parse_and_store(cache, a);
  EXPECT_TRUE(fs::is_directory(entry));
}

TEST_F(WorldCacheTest, AMissingUnwritableOrFullCacheCostsAParseAndNothingElse) {
  const std::string a = write("a.sdf", box_world("a", 1.0));
  const std::string text = read_file(a);
  const std::string parsed = encode_world(parse_sdf_world(text, a));
  // a folder that cannot be made: below a regular file, and below /proc (read-only even for root)
  std::ofstream(dir_ / "file") << "x";
  for (const fs::path& where : {dir_ / "file" / "cache", fs::path("/proc/self/fuselab-cache")}) {
    WorldCacheSettings s = settings();
    s.dir = where;
    WorldCache cache(s);
    EXPECT_FALSE(cache.lookup(a, text).has_value());
    EXPECT_NO_THROW(parse_and_store(cache, a));
    EXPECT_FALSE(cache.lookup(a, text).has_value());
    EXPECT_EQ(cache.stats().stores, 0);
  }
  // a full disk, as a file size limit makes it for one process: the write fails, nothing is left
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    struct rlimit lim{64, 64};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    WorldCache cache(settings());
    const std::string got = parse_and_store(cache, a);
    const bool ok = got == parsed && cache.stats().stores == 0 && !cache.lookup(a, text).has_value();
    ::_exit(ok ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "a store that hit the file size limit was counted or served";
  EXPECT_TRUE(files_in_cache().empty()) << "a write cut short left a file in the cache";
  // a disabled cache reads and writes nothing
  WorldCacheSettings off = settings();
  off.enabled = false;
  WorldCache disabled(off);
  parse_and_store(disabled, a);
  EXPECT_TRUE(files_in_cache().empty());
}

TEST_F(WorldCacheTest, ConcurrentWritersLeaveOnlyWholeEntries) {
  // Processes storing and reading the same worlds at once, with a bound that keeps evicting: every hit
  // is the parsed world, and the folder ends with whole entries and no temporaries.
  std::vector<std::string> paths, parsed;
  for (int i = 0; i < 3; ++i) {
    paths.push_back(write("w" + std::to_string(i) + ".sdf", box_world("w", i)));
    parsed.push_back(encode_world(parse_sdf_world(read_file(paths.back()), paths.back())));
  }
  std::uintmax_t entry = 0;
  {
    WorldCache probe(settings());
    parse_and_store(probe, paths[0]);
    entry = fs::file_size(probe.entry_path(paths[0], read_file(paths[0])));
  }
  std::vector<pid_t> children;
  for (int c = 0; c < 6; ++c) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      WorldCache cache(settings("test identity", 2 * entry + entry / 2));
      bool ok = true;
      for (int round = 0; round < 40 && ok; ++round) {
        const std::size_t i = static_cast<std::size_t>((round + c) % 3);
        const std::string text = read_file(paths[i]);
        if (const std::optional<WorldDesc> w = cache.lookup(paths[i], text)) ok = encode_world(*w) == parsed[i];
        else ok = parse_and_store(cache, paths[i]) == parsed[i];
      }
      ::_exit(ok && cache.stats().corrupt == 0 ? 0 : 1);
    }
    children.push_back(pid);
  }
  for (const pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "a writer read a wrong or corrupt entry";
  }
  WorldCache after(settings());
  for (const fs::path& f : files_in_cache()) {
    EXPECT_EQ(f.extension(), ".world") << f << " left behind";
    EXPECT_EQ(f.filename().string()[0] == '.', false) << f << " left behind";
  }
  for (std::size_t i = 0; i < paths.size(); ++i)
    if (const std::optional<WorldDesc> w = after.lookup(paths[i], read_file(paths[i]))) {
      EXPECT_EQ(encode_world(*w), parsed[i]);
    }
  EXPECT_EQ(after.stats().corrupt, 0);
}

TEST(WorldCacheSettings, TheFolderFollowsTheXdgRulesAndTheEnvironmentCanTurnItOff) {
  struct Saved {
    std::string name;
    std::optional<std::string> value;
  };
  std::vector<Saved> saved;
  for (const char* n : {"XDG_CACHE_HOME", "HOME", "FUSELAB_NO_CACHE", "FUSELAB_CACHE_MAX_BYTES"}) {
    const char* v = std::getenv(n);
    saved.push_back({n, v ? std::optional<std::string>(v) : std::nullopt});
  }
  ::setenv("HOME", "/home/someone", 1);
  ::unsetenv("FUSELAB_NO_CACHE");
  ::unsetenv("FUSELAB_CACHE_MAX_BYTES");
  ::setenv("XDG_CACHE_HOME", "/var/cache/me", 1);
  WorldCacheSettings s = world_cache_settings_from_environment();
  EXPECT_EQ(s.dir, fs::path("/var/cache/me/fuselab/worlds"));
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.max_bytes, 64u << 20);
  EXPECT_NE(s.identity.find("fuselab " + fuselab_version() + " "), std::string::npos) << s.identity;
  ::setenv("XDG_CACHE_HOME", "relative/cache", 1);  // not absolute: ignored, as the XDG rules say
  EXPECT_EQ(world_cache_settings_from_environment().dir, fs::path("/home/someone/.cache/fuselab/worlds"));
  ::unsetenv("XDG_CACHE_HOME");
  EXPECT_EQ(world_cache_settings_from_environment().dir, fs::path("/home/someone/.cache/fuselab/worlds"));
  ::setenv("FUSELAB_CACHE_MAX_BYTES", "1000", 1);
  EXPECT_EQ(world_cache_settings_from_environment().max_bytes, 1000u);
  ::setenv("FUSELAB_NO_CACHE", "0", 1);
  EXPECT_TRUE(world_cache_settings_from_environment().enabled);
  ::setenv("FUSELAB_NO_CACHE", "1", 1);
  EXPECT_FALSE(world_cache_settings_from_environment().enabled);
  ::unsetenv("FUSELAB_NO_CACHE");
  ::unsetenv("HOME");
  EXPECT_FALSE(world_cache_settings_from_environment().enabled) << "no folder to name, yet on";
  for (const Saved& v : saved) {
    if (v.value) ::setenv(v.name.c_str(), v.value->c_str(), 1);
    else ::unsetenv(v.name.c_str());
  }
}

}  // namespace
}  // namespace fuselab
