// The paper's pairwise learner: per-record weights by hand, degenerate records dropped and counted,
// and a known weight given back from records built with it.
#include "learning/pair_learner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/rng.h"

namespace fuselab {
namespace {

const std::vector<std::string> kPair = {"avoid", "wander"};

Record rec(Vec2 v1, Vec2 v2, std::optional<double> theta, double t = 0.0) {
  Record r;
  r.t_s = t;
  r.cmd_v_mps = theta ? 0.3 : 0.0;
  r.cmd_angle_rad = theta;
  r.vectors_R = {v1, v2};
  return r;
}

// Records of a teacher who steers exactly along v1 + w·v2.
std::vector<Record> noise_free(double w, int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Record> out;
  for (int i = 0; i < n; ++i) {
    const Vec2 v1 = Vec2::polar(rng.uniform(-3.0, 3.0), rng.uniform(0.5, 20.0));
    const Vec2 v2 = Vec2::polar(rng.uniform(-1.5, 1.5), rng.uniform(0.5, 20.0) / w);
    const Vec2 f = v1 + v2 * w;
    if (f.x <= 0.0) continue;  // the teacher drives forward
    out.push_back(rec(v1, v2, f.angle(), 0.1 * i));
  }
  return out;
}

TEST(PairLearner, OneRecordByHand) {
  // v1 = (1, 0), v2 = (0, 1), teacher at atan 2: v1 + 2·v2 = (1, 2)
  const RecordOutcome o = pair_weight(rec({1.0, 0.0}, {0.0, 1.0}, std::atan(2.0)), LearnerConfig{});
  EXPECT_EQ(o.reason, DropReason::kNone);
  EXPECT_NEAR(o.value, 2.0, 1e-14);
  // avoid pushing back-left, wander ahead-right: (-1, 1) + w (1, -0.5) at 0° needs w = 2
  const RecordOutcome p = pair_weight(rec({-1.0, 1.0}, {1.0, -0.5}, 0.0), LearnerConfig{});
  EXPECT_EQ(p.reason, DropReason::kNone);
  EXPECT_NEAR(p.value, 2.0, 1e-15);
}

TEST(PairLearner, DegenerateRecordsAreDroppedWithTheirReason) {
  const LearnerConfig cfg;
  // v2 parallel to d: the rays never meet
  EXPECT_EQ(pair_weight(rec({0.0, 1.0}, {1.0, 0.0}, 0.0), cfg).reason, DropReason::kParallel);
  EXPECT_EQ(pair_weight(rec({0.0, 1.0}, {0.0, 0.0}, 0.3), cfg).reason, DropReason::kParallel);
  // w = -1: v1 = (-1, 0) + w (0, 1) can never point at 45°
  EXPECT_EQ(pair_weight(rec({-1.0, 0.0}, {0.0, 1.0}, M_PI / 4), cfg).reason, DropReason::kNonPositive);
  // w = 1 but v1 + v2 = (-2, 0) points backward along d = (1, 0)
  EXPECT_EQ(pair_weight(rec({-2.0, -1.0}, {0.0, 1.0}, 0.0), cfg).reason, DropReason::kBackward);
  // w = 1e4 > 1000
  const RecordOutcome o = pair_weight(rec({1.0, 1.0}, {0.0, -1e-4}, 0.0), cfg);
  EXPECT_EQ(o.reason, DropReason::kOutlier);
  EXPECT_TRUE(std::isnan(o.value));
  // turning in place: θ unknown
  EXPECT_EQ(pair_weight(rec({1.0, 1.0}, {0.0, 1.0}, std::nullopt), cfg).reason, DropReason::kAngleUnknown);
}

TEST(PairLearner, MeanAndMedianOfTheKeptOnesWithCounts) {
  std::vector<Record> r = {
      rec({1.0, 0.0}, {0.0, 1.0}, std::atan(1.0)),   // w = 1
      rec({1.0, 0.0}, {0.0, 1.0}, std::atan(2.0)),   // w = 2
      rec({0.0, 1.0}, {1.0, 0.0}, 0.0),              // parallel
      rec({1.0, 0.0}, {0.0, 1.0}, std::atan(10.0)),  // w = 10
      rec({-1.0, 0.0}, {0.0, 1.0}, M_PI / 4),        // non-positive
      rec({1.0, 1.0}, {0.0, 1.0}, std::nullopt),     // angle unknown
      rec({-2.0, -1.0}, {0.0, 1.0}, 0.0),            // backward
      rec({1.0, 1.0}, {0.0, -1e-4}, 0.0),            // outlier
  };
  const LearnResult paper = learn_paper(kPair, r);
  EXPECT_NEAR(paper.weights[1], 13.0 / 3.0, 1e-13);
  EXPECT_EQ(paper.weights[0], 1.0);
  EXPECT_EQ(paper.used_records, 3u);
  EXPECT_EQ(paper.dropped_records, 5u);
  for (DropReason d : {DropReason::kParallel, DropReason::kNonPositive, DropReason::kAngleUnknown,
                       DropReason::kBackward, DropReason::kOutlier})
    EXPECT_EQ(paper.dropped_by_reason[static_cast<std::size_t>(d)], 1u) << drop_reason_name(d);
  ASSERT_EQ(paper.per_record.size(), r.size());
  EXPECT_EQ(paper.per_record[2].reason, DropReason::kParallel);
  EXPECT_NEAR(paper.per_record[1].value, 2.0, 1e-14);
  const LearnResult median = learn_median(kPair, r);
  EXPECT_NEAR(median.weights[1], 2.0, 1e-14);
  EXPECT_EQ(median.used_records, 3u);
  EXPECT_EQ(median_of({4.0, 1.0, 3.0, 2.0}), 2.5);
}

TEST(PairLearner, KnownWeightComesBackFromNoiseFreeRecords) {
  for (double w : {0.4, 3.3, 14.4, 195.5}) {
    const std::vector<Record> r = noise_free(w, 300, 11);
    ASSERT_GT(r.size(), 100u);
    const LearnResult paper = learn_paper(kPair, r);
    EXPECT_NEAR(paper.weights[1], w, 1e-10 * w);
    EXPECT_NEAR(learn_median(kPair, r).weights[1], w, 1e-10 * w);
    EXPECT_LT(paper.spread[1], 1e-9 * w);  // every record agrees
    EXPECT_EQ(paper.dropped_records, 0u);
  }
}

TEST(PairLearner, NoisyRecordsGiveTheWeightAndASpread) {
  // The teacher's angle carries 1° of noise. A per-record weight is a ratio of cross products, so
  // records where d is nearly parallel to v2 give large weights: the distribution is heavy-tailed to
  // the right and the paper's mean is pulled up; the median stays at the weight.
  Rng rng(5);
  std::vector<Record> r = noise_free(3.3, 2000, 12);
  for (Record& x : r) *x.cmd_angle_rad += rng.normal(0.0, 0.0175);
  const LearnResult paper = learn_paper(kPair, r);
  const LearnResult median = learn_median(kPair, r);
  std::printf("noisy pair, truth 3.3: paper %.4f ± %.4f, median %.4f ± %.4f, used %zu of %zu\n", paper.weights[1],
              paper.spread[1], median.weights[1], median.spread[1], paper.used_records, r.size());
  EXPECT_NEAR(median.weights[1], 3.3, 0.02 * 3.3);
  EXPECT_GT(paper.weights[1], median.weights[1]);
  EXPECT_GT(median.spread[1], 0.0);
  EXPECT_LT(median.spread[1], paper.spread[1]);
  EXPECT_LT(std::abs(median.weights[1] - 3.3), 4.0 * median.spread[1]);
  // same seed, same spread; another seed, another
  EXPECT_EQ(learn_paper(kPair, r).spread[1], paper.spread[1]);
  LearnerConfig other;
  other.seed = 2;
  EXPECT_NE(learn_paper(kPair, r, other).spread[1], paper.spread[1]);
}

TEST(PairLearner, BadInput) {
  const std::vector<Record> r = noise_free(2.0, 10, 1);
  EXPECT_THROW(learn_paper({"avoid", "wander", "attract"}, r), InputError);
  EXPECT_THROW(learn_paper({"avoid"}, r), InputError);
  std::vector<Record> useless = {rec({1.0, 0.0}, {0.0, 1.0}, std::nullopt)};
  try {
    learn_paper(kPair, useless);
    FAIL();
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("1 angle_unknown"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fuselab
