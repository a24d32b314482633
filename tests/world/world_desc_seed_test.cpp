// The world_desc fuzz harness's seed corpus is the shipped worlds in its byte format
// (tests/fuzz/world_desc_bytes.h): this test encodes each one and insists that the committed seed
// holds exactly those bytes, and that they decode into a desc that passes check_world_desc, builds
// a World and keeps the world's geometry. FUSELAB_WRITE_FUZZ_SEEDS=1 rewrites the seeds instead.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../fuzz/world_desc_bytes.h"
#include "core/error.h"
#include "world/sdf_loader.h"
#include "world/world.h"
#include "world/world_check.h"

namespace {

namespace fs = std::filesystem;
using namespace fuselab;

const fs::path kSeeds = fs::path(FUSELAB_SOURCE_DIR) / "tests/fuzz/corpus/world_desc";

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// The shipped worlds, and the loader's feature test world (a mesh, a dynamic body, a fiducial).
std::vector<std::pair<std::string, fs::path>> seed_worlds() {
  std::vector<std::pair<std::string, fs::path>> v;
  for (const char* n : {"scenario1", "scenario2", "scenario3", "arena100"})
    v.emplace_back(n, fs::path(FUSELAB_SOURCE_DIR) / "worlds" / (std::string(n) + ".sdf"));
  v.emplace_back("features", fs::path(FUSELAB_TEST_DATA_DIR) / "worlds/features.sdf");
  return v;
}

TEST(WorldDescSeeds, TheCommittedSeedsAreTheShippedWorldsEncoded) {
  const bool write = std::getenv("FUSELAB_WRITE_FUZZ_SEEDS") && std::string(std::getenv("FUSELAB_WRITE_FUZZ_SEEDS")) == "1";
  for (const auto& [name, path] : seed_worlds()) {
    SCOPED_TRACE(name);
    const WorldDesc w = load_sdf_world(path.string());
    const std::string bytes = fuzz::DescBytesWriter(FUSELAB_SOURCE_DIR).world(w);
    const fs::path seed = kSeeds / (name + ".bin");
    if (write) {
      fs::create_directories(kSeeds);
      std::ofstream(seed, std::ios::binary) << bytes;
    }
    const std::string committed = slurp(seed);
    EXPECT_TRUE(committed == bytes) << seed << " (" << committed.size() << " bytes) is not what the encoder writes (" << bytes.size()
                                    << " bytes); FUSELAB_WRITE_FUZZ_SEEDS=1 rewrites it";

    const WorldDesc back = fuzz::decode_desc_bytes(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), FUSELAB_SOURCE_DIR);
    EXPECT_NO_THROW(check_world_desc(back));
    ASSERT_EQ(back.models.size(), w.models.size());
    for (std::size_t m = 0; m < w.models.size(); ++m) {
      EXPECT_EQ(back.models[m].is_static, w.models[m].is_static);
      EXPECT_EQ(back.models[m].fiducial_id, w.models[m].fiducial_id);
      EXPECT_TRUE(back.models[m].X_WM.isApprox(w.models[m].X_WM, 1e-12));
      ASSERT_EQ(back.models[m].links.size(), w.models[m].links.size());
      for (std::size_t l = 0; l < w.models[m].links.size(); ++l) {
        const LinkDesc &a = w.models[m].links[l], &b = back.models[m].links[l];
        EXPECT_EQ(b.mass_kg, a.mass_kg);
        ASSERT_EQ(b.collisions.size(), a.collisions.size());
        ASSERT_EQ(b.visuals.size(), a.visuals.size());
        for (std::size_t c = 0; c < a.collisions.size(); ++c) {
          const Geometry &ga = a.collisions[c].geometry, &gb = b.collisions[c].geometry;
          EXPECT_EQ(gb.type, ga.type);
          EXPECT_EQ(gb.box_size, ga.box_size);
          EXPECT_EQ(gb.radius, ga.radius);
          EXPECT_EQ(gb.length, ga.length);
          EXPECT_EQ(gb.mesh_path, ga.mesh_path);
          EXPECT_EQ(b.collisions[c].laser_retro, a.collisions[c].laser_retro);
          EXPECT_EQ(b.collisions[c].friction, a.collisions[c].friction);
          EXPECT_TRUE(b.collisions[c].X_LC.isApprox(a.collisions[c].X_LC, 1e-12));
        }
        for (std::size_t v = 0; v < a.visuals.size(); ++v) EXPECT_EQ(b.visuals[v].color, a.visuals[v].color);
      }
    }
    World world(back);
    EXPECT_FALSE(world.bodies().empty());
  }
}

TEST(WorldDescSeeds, AnyBytesDecodeAndTheFormatReachesEveryKindOfNumber) {
  // Tags 1..11 are the special numbers; an empty input is the empty world.
  const std::uint8_t specials[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  fuzz::DescBytesReader r(specials, sizeof specials);
  EXPECT_TRUE(std::isnan(r.num()));
  EXPECT_EQ(r.num(), std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.num(), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.num(), 0.0);
  EXPECT_TRUE(std::signbit(r.num()));
  EXPECT_EQ(r.num(), 1e300);
  EXPECT_EQ(r.num(), -1e300);
  EXPECT_EQ(r.num(), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(r.num(), 1e4);
  EXPECT_EQ(r.num(), 1e-6);
  EXPECT_EQ(r.num(), 1.0);
  EXPECT_EQ(r.num(), 0.0);  // past the end
  EXPECT_TRUE(fuzz::decode_desc_bytes(nullptr, 0, FUSELAB_SOURCE_DIR).models.empty());
  // One dynamic model (flags 0), identity pose, one link with mass -2 (tag 128: i16 -2), so the
  // check refuses it.
  const std::uint8_t neg_mass[] = {1, 0, 0, 1, 0, 128, 0xfe, 0xff};
  const WorldDesc w = fuzz::decode_desc_bytes(neg_mass, sizeof neg_mass, FUSELAB_SOURCE_DIR);
  ASSERT_EQ(w.models.size(), 1u);
  ASSERT_EQ(w.models[0].links.size(), 1u);
  EXPECT_EQ(w.models[0].links[0].mass_kg, -2.0);
  EXPECT_THROW(check_world_desc(w), InputError);
}

}  // namespace
