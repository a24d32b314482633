// lsq: a record whose fused direction cannot depend on the weights is left out and counted.
#include <gtest/gtest.h>

#include <cmath>

#include "learning/learn_result.h"

namespace fuselab {
namespace {

TEST(LsqInformation, AZeroReferenceWithOneOtherVectorCarriesNoInformation) {
  // w = 2.5 exactly: f = v1 + 2.5 v2 points along d for the informative records
  std::vector<Record> recs;
  const double w = 2.5;
  for (int i = 0; i < 20; ++i) {
    const Vec2 v1 = Vec2::polar(2.0 + 0.1 * i, 1.0 + 0.05 * i), v2 = Vec2::polar(0.3 * i - 2.0, 1.0);
    const Vec2 f = v1 + w * v2;
    recs.push_back(Record{0.1 * i, 0.3, 0.0, f.angle(), {v1, v2}});
  }
  // the open-space records of a demonstration: avoid is zero, only wander speaks
  for (int i = 0; i < 30; ++i) recs.push_back(Record{3.0 + 0.1 * i, 0.3, 0.1, 0.1, {Vec2(0, 0), Vec2(5.0, 0.4 * i - 6.0)}});
  LearnerConfig cfg;
  cfg.bootstrap_resamples = 0;
  const LearnResult r = learn(Method::kLsq, {"avoid", "wander"}, recs, cfg);
  EXPECT_EQ(r.used_records, 20u);
  EXPECT_EQ(r.dropped_by_reason[static_cast<std::size_t>(DropReason::kNoInformation)], 30u);
  EXPECT_NEAR(r.weights[1], w, 1e-6 * w);
}

}  // namespace
}  // namespace fuselab
