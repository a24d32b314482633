// Worlds parsed ahead by a WorldPrefetch: load_sdf_world gives the same world as without one, takes
// a file's new text when it changed, and reports a bad world exactly as without a prefetch.
#include "world/world_prefetch.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/files.h"
#include "world/sdf_loader.h"
#include "world/world_cache.h"
#include "world/world_codec.h"

namespace fuselab {
namespace {

namespace fs = std::filesystem;
const std::string kData = FUSELAB_TEST_DATA_DIR "/worlds";

class WorldPrefetchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fuselab_prefetch_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    fs::copy(kData + "/meshes", dir_ / "meshes", fs::copy_options::recursive);
    world_cache().set_enabled(false);  // what is tested here is the sharing of the parses themselves
  }
  void TearDown() override {
    world_cache().set_enabled(true);
    fs::remove_all(dir_);
  }
  std::string write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  fs::path dir_;
};

std::string world_text(const std::string& name, double x) {
  return "<?xml version=\"1.0\"?>\n<sdf version=\"1.7\">\n  <world name=\"" + name +
         "\">\n    <model name=\"box\">\n      <static>true</static>\n      <pose>" + std::to_string(x) +
         " 0 0.5 0 0 0</pose>\n      <link name=\"l\">\n        <collision name=\"c\"><geometry><box><size>1 1 1</size></box></geometry></collision>\n"
         "      </link>\n    </model>\n  </world>\n</sdf>\n";
}

TEST_F(WorldPrefetchTest, LoadsTheSameWorldsAsWithoutAPrefetch) {
  const std::string features = (dir_ / "features.sdf").string();
  fs::copy_file(kData + "/features.sdf", features);
  const std::string b = write("b.sdf", world_text("b", 2.5));
  const std::string direct_a = encode_world(load_sdf_world(features)), direct_b = encode_world(load_sdf_world(b));
  WorldPrefetch prefetch({features, b, features});
  ASSERT_TRUE(prefetch.helper_started());
  ASSERT_EQ(WorldPrefetch::active(), &prefetch);
  prefetch.parse_here();
  // held: both come back without libsdformat, bit for bit what a direct load gives
  const std::optional<WorldDesc> a = prefetch.take(features, read_file(features));
  ASSERT_TRUE(a.has_value()) << "the helper's world was not delivered";
  EXPECT_EQ(encode_world(*a), direct_a);
  EXPECT_TRUE(prefetch.take(b, read_file(b)).has_value()) << "this process's own world was not held";
  EXPECT_EQ(encode_world(load_sdf_world(features)), direct_a);
  EXPECT_EQ(encode_world(load_sdf_world(b)), direct_b);
}

TEST_F(WorldPrefetchTest, AFileChangedSinceIsParsedAgain) {
  const std::string a = write("a.sdf", world_text("a", 1.0));
  const std::string b = write("b.sdf", world_text("b", 2.0));
  WorldPrefetch prefetch({a, b});
  prefetch.parse_here();
  write("a.sdf", world_text("a", 7.0));
  write("b.sdf", world_text("b", 8.0));
  EXPECT_FALSE(prefetch.take(a, read_file(a)).has_value());
  EXPECT_DOUBLE_EQ(load_sdf_world(a).models[0].X_WM.translation().x(), 7.0);
  EXPECT_DOUBLE_EQ(load_sdf_world(b).models[0].X_WM.translation().x(), 8.0);
}

TEST_F(WorldPrefetchTest, ABadWorldIsReportedAsWithoutAPrefetch) {
  const std::string good = write("good.sdf", world_text("good", 1.0));
  std::string text = world_text("bad", 1.0);
  text.replace(text.find("<size>1 1 1</size>"), 18, "<size>1 -1 1</size>");
  const std::string bad_first = write("bad1.sdf", text);
  std::string expected;
  try {
    load_sdf_world(bad_first);
  } catch (const InputError& e) {
    expected = e.what();
  }
  ASSERT_FALSE(expected.empty());
  for (const std::vector<std::string>& order : {std::vector<std::string>{bad_first, good}, std::vector<std::string>{good, bad_first}}) {
    WorldPrefetch prefetch(order);  // the bad world in the helper, then in this process
    prefetch.parse_here();
    EXPECT_FALSE(prefetch.take(bad_first, read_file(bad_first)).has_value());
    try {
      load_sdf_world(bad_first);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), expected);
    }
    EXPECT_EQ(load_sdf_world(good).name, "good");
  }
}

TEST_F(WorldPrefetchTest, OneWorldNeedsNoHelperAndTheLastPrefetchEndsItsTurn) {
  const std::string a = write("a.sdf", world_text("a", 1.0));
  {
    WorldPrefetch prefetch({a, a});
    EXPECT_FALSE(prefetch.helper_started());
    prefetch.parse_here();
    EXPECT_FALSE(prefetch.take(a, read_file(a)).has_value());  // nothing to share: parsed where asked
    EXPECT_EQ(load_sdf_world(a).name, "a");
  }
  EXPECT_EQ(WorldPrefetch::active(), nullptr);
}

TEST_F(WorldPrefetchTest, ADestroyedPrefetchLeavesNoHelperBehind) {
  const std::string a = write("a.sdf", world_text("a", 1.0));
  const std::string b = write("b.sdf", world_text("b", 2.0));
  pid_t helper = 0;
  {
    WorldPrefetch prefetch({a, b});  // never asked: the helper is ended and reaped
    ASSERT_TRUE(prefetch.helper_started());
    helper = prefetch.helper_pid();
  }
  EXPECT_NE(::kill(helper, 0), 0) << "helper " << helper << " still exists";
}

TEST_F(WorldPrefetchTest, WorldsTheCacheHoldsAreTakenFromItAndOnlyTheOthersParsed) {
  WorldCacheSettings s;
  s.dir = dir_ / "cache";
  s.identity = code_identity();
  ASSERT_FALSE(s.identity.empty()) << "this build has no build ids";
  const WorldCacheSettings before = world_cache().settings();
  world_cache().reconfigure(s);
  const std::string a = write("a.sdf", world_text("a", 1.5)), b = write("b.sdf", world_text("b", 2.5));
  const std::string direct_a = encode_world(load_sdf_world(a)), direct_b = encode_world(load_sdf_world(b));
  ASSERT_EQ(world_cache().stats().stores, 2);
  {
    WorldPrefetch prefetch({a, b});
    EXPECT_FALSE(prefetch.helper_started()) << "a helper parsed worlds the cache holds";
    EXPECT_EQ(world_cache().stats().hits, 2);
    const std::optional<WorldDesc> held = prefetch.take(a, read_file(a));
    ASSERT_TRUE(held.has_value());
    EXPECT_EQ(encode_world(*held), direct_a);
    EXPECT_EQ(encode_world(load_sdf_world(b)), direct_b);
  }
  // one world changed: the other still comes from the cache, and the changed one is parsed (and kept)
  const std::string c = write("c.sdf", world_text("c", 3.5));
  std::ofstream(a) << world_text("a", 4.5);
  {
    WorldPrefetch prefetch({a, b, c});
    EXPECT_TRUE(prefetch.helper_started()) << "two worlds to parse, yet no helper";
    prefetch.parse_here();
    EXPECT_EQ(encode_world(load_sdf_world(a)), encode_world(parse_sdf_world(read_file(a), a)));
    EXPECT_EQ(encode_world(load_sdf_world(b)), direct_b);
  }
  const std::optional<WorldDesc> kept = world_cache().lookup(a, read_file(a));
  EXPECT_TRUE(kept.has_value()) << "the helper's parse was not kept";
  world_cache().reconfigure(before);
  world_cache().set_enabled(false);  // as SetUp left it
}

}  // namespace
}  // namespace fuselab
