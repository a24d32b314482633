// The step loop's steady state allocates nothing but what it keeps: with recording and the online
// learner on, one block a tick (the learner keeps each record's behavior vectors for median and lsq
// at the end), amortised growth of the kept buffers aside. Counted with a replacement operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "behaviors/behavior_factory.h"
#include "learning/learner_config.h"
#include "robot/robot_model.h"
#include "sim/robot_config.h"
#include "sim/simulation.h"
#include "world/sdf_loader.h"

#if defined(__SANITIZE_ADDRESS__)
#define FUSELAB_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FUSELAB_SANITIZED 1
#endif
#endif

#ifndef FUSELAB_SANITIZED
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_blocks{0};
}  // namespace

// Replaces the global allocation functions of this test binary (the sanitizers bring their own, so
// these are left out of sanitized builds).
void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_blocks.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace fuselab {
namespace {

std::unique_ptr<Simulation> corridor_run(const WorldDesc& w, const RobotModel& m, const RobotConfig& cfg, bool learn) {
  auto sim = std::make_unique<Simulation>(w, m, cfg, Pose2{0.5, -3, 0}, 1);
  sim->add_behavior(make_behavior("avoid", YAML::Node(), "test"), 1.0);
  sim->add_behavior(make_behavior("wander", YAML::Node(), "test"), 12.0);
  sim->command_controller();
  sim->enable_recording();
  if (learn) sim->enable_learning(LearnerConfig{});
  sim->set_duration(40.0);
  return sim;
}

TEST(StepLoop, SteadyStateAllocatesOnlyWhatItKeeps) {
#ifdef FUSELAB_SANITIZED
  GTEST_SKIP() << "the sanitizers replace operator new themselves";
#else
  const WorldDesc w = load_sdf_world(std::string(FUSELAB_SOURCE_DIR) + "/worlds/scenario1.sdf");
  const RobotConfig cfg = load_robot_config(std::string(FUSELAB_SOURCE_DIR) + "/config/pioneer3dx.yaml");
  const RobotModel m = load_urdf(std::string(FUSELAB_SOURCE_DIR) + "/" + cfg.urdf);
  for (bool learn : {false, true}) {
    auto sim = corridor_run(w, m, cfg, learn);
    for (int i = 0; i < 20; ++i) sim->step();  // buffers reach their working size
    constexpr int kTicks = 100;
    g_blocks = 0;
    g_counting = true;
    for (int i = 0; i < kTicks; ++i) sim->step();
    g_counting = false;
    ASSERT_EQ(sim->end_reason(), EndReason::kRunning);
    // the kept buffers (trajectory, recording text, records) double when full: a handful of growths
    const long growth_allowance = 12;
    EXPECT_LE(g_blocks.load(), (learn ? kTicks : 0) + growth_allowance) << (learn ? "learner on" : "learner off");
  }
#endif
}

}  // namespace
}  // namespace fuselab
