// The online learner equals the offline learners bit for bit on the same records.
#include "learning/online_learner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/rng.h"

namespace fuselab {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::vector<Record> noisy_pair_records(int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Record> out;
  for (int i = 0; i < n; ++i) {
    Record r;
    r.t_s = 0.1 * i;
    const Vec2 v1 = Vec2::polar(rng.uniform(-3.0, 3.0), rng.uniform(0.1, 30.0));
    const Vec2 v2 = Vec2::polar(rng.uniform(-1.5, 1.5), rng.uniform(0.1, 10.0));
    r.vectors_R = {v1, v2};
    if (i % 7 == 3) {
      r.cmd_v_mps = 0.0;  // turning in place now and then
    } else {
      r.cmd_v_mps = 0.3;
      r.cmd_angle_rad = (v1 + v2 * 3.7).angle() + rng.normal(0.0, 0.05);
    }
    out.push_back(r);
  }
  return out;
}

TEST(OnlineLearner, RunningPaperEstimateEqualsOfflineMeanBitForBit) {
  const std::vector<std::string> names = {"avoid", "wander"};
  const std::vector<Record> records = noisy_pair_records(400, 3);
  OnlineLearner online(names);
  EXPECT_FALSE(online.paper_estimate());
  std::vector<Record> prefix;
  LearnerConfig no_bootstrap;
  no_bootstrap.bootstrap_resamples = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    online.add(records[i]);
    prefix.push_back(records[i]);
    if (i % 37 == 36) {
      const LearnResult offline = learn_paper(names, prefix, no_bootstrap);
      ASSERT_TRUE(online.paper_estimate());
      EXPECT_TRUE(same_bits(*online.paper_estimate(), offline.weights[1])) << i;
      EXPECT_EQ(online.paper_counts().used, offline.used_records);
    }
  }
  EXPECT_EQ(online.size(), records.size());
  EXPECT_EQ(online.last_outcome().t_s, records.back().t_s);
}

TEST(OnlineLearner, FinishEqualsOfflineForEveryMethod) {
  const std::vector<std::string> names = {"avoid", "wander"};
  const std::vector<Record> records = noisy_pair_records(300, 4);
  LearnerConfig cfg;
  cfg.bootstrap_resamples = 50;
  OnlineLearner online(names, cfg);
  for (const Record& r : records) online.add(r);
  for (Method m : {Method::kPaper, Method::kMedian, Method::kLsq}) {
    const LearnResult a = online.finish(m), b = learn(m, names, records, cfg);
    ASSERT_EQ(a.weights.size(), b.weights.size());
    for (std::size_t k = 0; k < a.weights.size(); ++k) {
      EXPECT_TRUE(same_bits(a.weights[k], b.weights[k])) << method_name(m);
      EXPECT_TRUE(same_bits(a.spread[k], b.spread[k])) << method_name(m);
    }
    EXPECT_EQ(a.used_records, b.used_records);
    EXPECT_EQ(a.dropped_by_reason, b.dropped_by_reason);
  }
  EXPECT_TRUE(same_bits(*online.paper_estimate(), online.finish(Method::kPaper).weights[1]));
  // and the estimate is near the weight the teacher used
  EXPECT_NEAR(online.finish(Method::kLsq).weights[1], 3.7, 0.2);
}

TEST(OnlineLearner, KneeAndLsqShareLsqsOptimumAndEachEqualsOfflineBitForBit) {
  // three behaviors: the knee starts from lsq's optimum, which finish() keeps for the next method until
  // the next record; in either order, and after a record arrives in between, each result is learn()'s
  const std::vector<std::string> names = {"avoid", "wander", "attract"};
  Rng rng(8);
  std::vector<Record> records;
  for (int i = 0; i < 260; ++i) {
    Record r;
    r.t_s = 0.1 * i;
    r.vectors_R = {Vec2::polar(rng.uniform(-3.0, 3.0), rng.uniform(0.1, 3.0)), Vec2::polar(rng.uniform(-1.5, 1.5), 1.0),
                   Vec2::polar(rng.uniform(-1.0, 1.0), 0.05)};
    r.cmd_v_mps = 0.3;
    r.cmd_angle_rad = (r.vectors_R[0] + r.vectors_R[1] * 1.7 + r.vectors_R[2] * 40.0).angle() + rng.normal(0.0, 0.1);
    records.push_back(r);
  }
  LearnerConfig cfg;
  cfg.bootstrap_resamples = 20;
  const auto expect_offline = [&](const LearnResult& a, Method m, std::size_t n, const char* when) {
    const std::vector<Record> prefix(records.begin(), records.begin() + static_cast<long>(n));
    const LearnResult b = learn(m, names, prefix, cfg);
    ASSERT_EQ(a.weights.size(), b.weights.size()) << when;
    for (std::size_t k = 0; k < a.weights.size(); ++k) {
      EXPECT_TRUE(same_bits(a.weights[k], b.weights[k])) << method_name(m) << " " << when;
      EXPECT_TRUE(same_bits(a.spread[k], b.spread[k])) << method_name(m) << " " << when;
    }
    EXPECT_TRUE(same_bits(*a.objective, *b.objective)) << method_name(m) << " " << when;
  };
  for (const auto& order : {std::vector<Method>{Method::kKnee, Method::kLsq}, std::vector<Method>{Method::kLsq, Method::kKnee}}) {
    OnlineLearner online(names, cfg);
    for (std::size_t i = 0; i < 200; ++i) online.add(records[i]);
    for (Method m : order) expect_offline(online.finish(m), m, 200, "200 records");
    online.add(records[200]);  // the kept optimum is the old records': dropped
    for (Method m : order) expect_offline(online.finish(m), m, 201, "one more record");
  }
}

TEST(OnlineLearner, ThreeBehaviorsHaveNoPaperEstimate) {
  OnlineLearner online({"avoid", "wander", "attract"});
  Record r;
  r.vectors_R = {{1.0, 0.0}, {0.0, 1.0}, {1.0, 1.0}};
  r.cmd_angle_rad = 0.5;
  online.add(r);
  EXPECT_FALSE(online.paper_estimate());
}

}  // namespace
}  // namespace fuselab
