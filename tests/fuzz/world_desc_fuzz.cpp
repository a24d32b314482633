// libFuzzer harness: WorldDesc built straight from the bytes (world_desc_bytes.h) → check_world_desc;
// a desc it lets through is built into the Bullet World, stepped, and ray cast (Bullet's rayTest, and
// the laser's planar caster by its grid walk and by its fan, which must give the same ranges): whatever
// the check accepts must be safe for the engine. Bodies must stay finite over the steps; the rays'
// ranges must be finite and within the rays' length.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "fuzz_common.h"
#include "sensors/ray_caster.h"
#include "world/world.h"
#include "world/world_check.h"
#include "world_desc_bytes.h"

namespace {

void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz: a desc that passed check_world_desc broke the engine: %s\n", what);
  std::abort();
}

void exercise(const fuselab::WorldDesc& desc) {
  using namespace fuselab;
  WorldConfig config;
  config.collision_pool_size = 16;  // a World per input: the smallest pools
  World world(desc, config);
  const Aabb b = world.bounds();
  require(b.min.allFinite() && b.max.allFinite(), "bounds not finite");
  // Rays: a fan from the world's centre and one from a corner of its bounds, at one height (the planar
  // caster slices the static shapes once per height, and that slice is most of a cast's cost).
  const Eigen::Vector3d centre = 0.5 * (b.min + b.max);
  std::vector<Eigen::Vector2d> dirs;
  for (int k = 0; k < 8; ++k) dirs.emplace_back(std::cos(k * 0.7854), std::sin(k * 0.7854));
  PlanarRayCaster caster(world), fan_caster(world);
  std::vector<RayHit> hits, fan_hits;
  for (const Eigen::Vector3d& o : {Eigen::Vector3d(centre.x(), centre.y(), 0.2), Eigen::Vector3d(b.min.x(), b.min.y(), 0.2)}) {
    caster.cast(o, dirs, 8.0, hits);
    for (const RayHit& h : hits) require(std::isfinite(h.range_m) && h.range_m >= 0.0 && h.range_m <= 8.0 + 1e-9, "planar ray range");
    // the same rays as a fan (first 0, step 0.7854 rad): the same ranges (a tie may name another primitive)
    fan_caster.cast_fan(o, 0.0, 0.7854, dirs, 8.0, fan_hits);
    for (std::size_t k = 0; k < dirs.size(); ++k) require(fan_hits[k].range_m == hits[k].range_m, "fan range differs from the grid walk's");
    for (const Eigen::Vector2d& d : dirs) {
      const RayHit h = bullet_ray(world.bullet(), o, o + 8.0 * Eigen::Vector3d(d.x(), d.y(), 0.0));
      require(std::isfinite(h.range_m) && h.range_m >= 0.0 && h.range_m <= 8.0 + 1e-6, "rayTest range");
    }
  }
  for (int s = 0; s < 3; ++s) world.step(0.02);
  for (const WorldBody& body : world.bodies()) {
    const btTransform& X = body.object->getWorldTransform();
    require(std::isfinite(X.getOrigin().x()) && std::isfinite(X.getOrigin().y()) && std::isfinite(X.getOrigin().z()),
            "a body's position is not finite after 3 steps");
  }
  caster.cast(Eigen::Vector3d(centre.x(), centre.y(), 0.2), dirs, 8.0, hits);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fuselab::WorldDesc desc = fuselab::fuzz::decode_desc_bytes(data, size, FUSELAB_SOURCE_DIR);
  try {
    fuselab::check_world_desc(desc);
  } catch (const fuselab::InputError&) {
    return 0;
  }
  // A mesh file that is missing (kMeshFiles' last) is refused by load_mesh with an InputError.
  fuselab::fuzz::expect_input_error_only([&] { exercise(desc); });
  return 0;
}
