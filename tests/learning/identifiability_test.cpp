// What each weight is known to (learning/identifiability.h) and the bound rule (learn(), docs/learning.md
// "At the bound"), on synthetic recordings with known answers: an exact fusion at a sharp balance with
// 2° noise pins the weight (interval around the truth, ≤ 20 % of it, not weak); a weight J does not
// depend on is known only to [0, bound] and is weak; a flat J gives no estimate, not the bound; a knee
// weight that would reach the bound is no estimate, lsq's is kept and listed in at_bound.
#include "learning/identifiability.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "core/angles.h"
#include "core/rng.h"
#include "learning/knee_learner.h"
#include "learning/lsq_learner.h"
#include "learning/online_learner.h"
#include "support/learning_records.h"

namespace fuselab {
namespace {

using test::record_of;

// Exact fusion at a balance, as in a passage: the teacher steers along f = v₁ + w·v₂ (angle perturbed
// by 2°, σ), where the reference v₁ = f − w·v₂ all but cancels the free behavior (|f| is 5–30 % of
// |w·v₂|), so f's angle turns quickly with w. `zero_third`: a third behavior whose vector is always 0.
std::vector<Record> balance_records(double w, int n, std::uint64_t seed, bool zero_third = false) {
  Rng rng(seed);
  std::vector<Record> out;
  for (int i = 0; i < n; ++i) {
    const Vec2 v2 = Vec2::polar(rng.uniform(-kPi, kPi), 1.0);
    const Vec2 f = Vec2::polar(rng.uniform(-kPi, kPi), rng.uniform(0.05, 0.3) * w);
    std::vector<Vec2> v = {f - v2 * w, v2};
    if (zero_third) v.push_back({0.0, 0.0});
    out.push_back(record_of(0.1 * i, v, f.angle() + rng.normal(0.0, deg_to_rad(2.0))));
  }
  return out;
}

// The cliff of knee_learner_test.cpp: straight ahead, the reference pushes back with A_t ∈ [lo, hi],
// the free behavior forward with 1, so w explains record t iff w > A_t; J falls to a plateau that
// slopes down to the bound (lsq's minimum is the bound).
std::vector<Record> cliff(int n, std::uint64_t seed, double lo, double hi, std::vector<double>* a = nullptr) {
  Rng rng(seed);
  std::vector<Record> out;
  for (int i = 0; i < n; ++i) {
    const double x = rng.uniform(lo, hi);
    if (a) a->push_back(x);
    out.push_back(record_of(0.1 * i, {{-x, 0.01}, {1.0, 0.0}}, 0.0));
  }
  return out;
}

// J along wander's axis computed by lsq's own objective (not identifiability's code).
double j_at(const std::vector<Record>& r, double x) { return lsq_objective(r, {1.0, x}); }

LearnerConfig no_bootstrap() {
  LearnerConfig c;
  c.bootstrap_resamples = 0;
  return c;
}

TEST(Identifiability, ExactFusionWithTwoDegreeNoisePinsTheWeight) {
  for (const double w : {3.3, 12.0, 150.0}) {
    const std::vector<Record> recs = balance_records(w, 1000, 17);
    LearnResult r = learn(Method::kKnee, {"avoid", "wander"}, recs, no_bootstrap());
    ASSERT_TRUE(r.estimated) << r.no_estimate;
    identify(r, recs);
    ASSERT_EQ(r.identifiability.size(), 2u);
    ASSERT_TRUE(r.identifiability[1].has_value());
    const WeightIdentifiability& x = *r.identifiability[1];
    EXPECT_LT(x.lo, w) << w;
    EXPECT_GT(x.hi, w) << w;
    EXPECT_LE(x.hi - x.lo, 0.2 * w) << "[" << x.lo << ", " << x.hi << "] for " << w;
    EXPECT_FALSE(x.weak) << x.drop;
    std::cerr << "[measured] true weight " << w << ": interval [" << x.lo << ", " << x.hi << "], width "
              << (x.hi - x.lo) / w << " of it, drop " << x.drop << " rad²\n";
    // the ends are where lsq's J crosses J_min + 10 % of the drop, J_min at most J(w true)
    const double lim_upper = (j_at(recs, w) + 0.1 * x.drop) * (1.0 + 1e-12);
    EXPECT_LE(j_at(recs, x.lo), lim_upper);
    EXPECT_LE(j_at(recs, x.hi), lim_upper);
    const double j_max = std::max(j_at(recs, 0.0), j_at(recs, 1000.0));
    EXPECT_GE(x.drop, j_max - j_at(recs, w) - 1e-9 * j_max);
    EXPECT_GT(j_at(recs, 0.99 * x.lo), j_at(recs, x.lo));  // J still falls into the interval
    EXPECT_GT(j_at(recs, 1.01 * x.hi), j_at(recs, x.hi));  // and rises out of it
    // with two behaviors the axis is the same whatever the learned weight
    const WeightIdentifiability y = weight_identifiability(recs, {1.0, 123.0}, 1);
    EXPECT_EQ(y.lo, x.lo);
    EXPECT_EQ(y.hi, x.hi);
    EXPECT_EQ(y.drop, x.drop);
  }
}

TEST(Identifiability, AWeightJDoesNotDependOnIsKnownOnlyToTheWholeRangeAndIsWeak) {
  const std::vector<Record> recs = balance_records(5.0, 500, 18, true);
  LearnResult r = learn(Method::kLsq, {"avoid", "wander", "attract"}, recs, no_bootstrap());
  r.weights[2] = 7.0;  // whatever it is: J does not depend on it
  identify(r, recs);
  ASSERT_TRUE(r.identifiability[2].has_value());
  EXPECT_EQ(r.identifiability[2]->lo, 0.0);
  EXPECT_EQ(r.identifiability[2]->hi, LearnerConfig{}.lsq_bound);
  EXPECT_EQ(r.identifiability[2]->drop, 0.0);
  EXPECT_TRUE(r.identifiability[2]->weak);
  // the weight J does depend on is still pinned
  ASSERT_TRUE(r.identifiability[1].has_value());
  EXPECT_LT(r.identifiability[1]->lo, 5.0);
  EXPECT_GT(r.identifiability[1]->hi, 5.0);
  EXPECT_FALSE(r.identifiability[1]->weak);
  const nlohmann::json j = learn_json(r);
  EXPECT_EQ(j["identifiability"]["attract"]["interval"], nlohmann::json({0.0, 1000.0}));
  EXPECT_EQ(j["identifiability"]["attract"]["weak"], true);
  EXPECT_FALSE(j["identifiability"].contains("avoid"));
}

TEST(Identifiability, AnUndefinedAxisIsNull) {
  const std::vector<Record> recs = balance_records(5.0, 100, 19, true);
  LearnResult r = learn(Method::kLsq, {"avoid", "wander", "attract"}, recs, no_bootstrap());
  r.weights[2] = std::nan("");
  identify(r, recs);
  EXPECT_FALSE(r.identifiability[1].has_value());  // its axis holds attract at NaN
  EXPECT_TRUE(r.identifiability[2].has_value());   // its own NaN is not read
  EXPECT_TRUE(learn_json(r)["identifiability"]["wander"].is_null());
}

TEST(Identifiability, AFlatJGivesNoEstimateNotTheBound) {
  std::vector<Record> parallel;
  Rng rng(8);
  for (int i = 0; i < 200; ++i) {
    const Vec2 v1 = Vec2::polar(rng.uniform(-kPi, kPi), rng.uniform(0.5, 2.0));
    parallel.push_back(record_of(0.1 * i, {v1, v1 * rng.uniform(0.1, 3.0)}, rng.uniform(-0.5, 0.5)));
  }
  LearnResult r = learn(Method::kKnee, {"avoid", "wander"}, parallel);
  EXPECT_FALSE(r.estimated);
  EXPECT_NE(r.no_estimate.find("flat"), std::string::npos) << r.no_estimate;
  EXPECT_TRUE(std::isnan(r.weights[1]));
  EXPECT_TRUE(r.at_bound.empty());  // not the bound: nothing was learned, not "everything"
  identify(r, parallel);
  ASSERT_TRUE(r.identifiability[1].has_value());
  EXPECT_TRUE(r.identifiability[1]->weak);
  EXPECT_LT(r.identifiability[1]->drop, 1e-6);
}

TEST(AtBound, AKneeWeightThatWouldReachTheBoundIsNoEstimate) {
  // margin 1: the knee is the nearest-rank 90th percentile of the cliffs (knee_learner_test.cpp)
  LearnerConfig cfg = no_bootstrap();
  cfg.knee_margin = 1.0;
  struct Case {
    double lo, hi;
  };
  // the knee at the bound, within 1 % of it (q90 ≈ 995), and clear of it (q90 ≈ 954)
  for (const Case c : {Case{992.0, 999.0}, Case{990.5, 996.0}, Case{900.0, 960.0}}) {
    std::vector<double> a;
    const std::vector<Record> recs = cliff(500, 7, c.lo, c.hi, &a);
    std::sort(a.begin(), a.end());
    const double q90 = a[static_cast<std::size_t>(std::ceil(0.9 * 500.0)) - 1];
    const bool reaches = q90 >= 990.0;  // within 1 % of lsq_bound 1000
    const LearnResult raw = learn_knee({"avoid", "wander"}, recs, cfg);  // the rule before the bound's
    ASSERT_TRUE(raw.estimated);
    EXPECT_NEAR(raw.weights[1], q90, 0.002 * q90);  // the cliffs are 0.01 wide: the knee is q90
    const LearnResult r = learn(Method::kKnee, {"avoid", "wander"}, recs, cfg);
    EXPECT_EQ(r.estimated, !reaches) << q90;
    EXPECT_EQ(std::isnan(r.weights[1]), reaches) << q90;
    EXPECT_EQ(r.at_bound, reaches ? std::vector<std::string>{"wander"} : std::vector<std::string>{}) << q90;
    if (reaches) {
      EXPECT_NE(r.no_estimate.find("wander's weight would reach the search bound"), std::string::npos) << r.no_estimate;
      EXPECT_TRUE(std::isnan(r.spread[1]));
      const nlohmann::json j = learn_json(r);
      EXPECT_TRUE(j["weights"]["wander"].is_null());
      EXPECT_EQ(j["at_bound"], nlohmann::json({"wander"}));
      EXPECT_FALSE(j["estimated"].get<bool>());
    } else {
      EXPECT_EQ(r.weights[1], raw.weights[1]);
    }
  }
  // with the shipped margin (1.25) the knee of a 900–990 cliff is capped at the bound: no estimate
  const std::vector<Record> recs = cliff(500, 7, 900.0, 990.0);
  LearnerConfig shipped;
  shipped.bootstrap_resamples = 20;
  EXPECT_EQ(learn_knee({"avoid", "wander"}, recs, shipped).weights[1], 1000.0);
  const LearnResult r = learn(Method::kKnee, {"avoid", "wander"}, recs, shipped);
  EXPECT_FALSE(r.estimated);
  EXPECT_TRUE(std::isnan(r.weights[1]));
}

TEST(AtBound, TheOnlineLearnerAppliesTheSameRule) {
  const std::vector<Record> recs = cliff(300, 9, 900.0, 990.0);
  OnlineLearner online({"avoid", "wander"}, no_bootstrap());
  for (const Record& rec : recs) online.add(rec);
  for (const Method m : {Method::kKnee, Method::kLsq}) {
    const LearnResult a = online.finish(m), b = learn(m, {"avoid", "wander"}, recs, no_bootstrap());
    EXPECT_EQ(a.at_bound, b.at_bound);
    EXPECT_EQ(a.estimated, b.estimated);
    EXPECT_EQ(learn_json(a).dump(), learn_json(b).dump());
  }
}

TEST(AtBound, LsqKeepsItsNumberAndListsIt) {
  const std::vector<Record> recs = cliff(300, 10, 4.0, 6.0);
  const LearnResult r = learn(Method::kLsq, {"avoid", "wander"}, recs, no_bootstrap());
  ASSERT_TRUE(r.estimated);
  // J along the cliff's plateau falls all the way: lsq's minimum is the bound itself
  EXPECT_LT(j_at(recs, 1000.0), j_at(recs, 990.0));
  EXPECT_GE(r.weights[1], 990.0);
  EXPECT_LE(r.weights[1], 1000.0);
  EXPECT_EQ(r.at_bound, std::vector<std::string>{"wander"});
  const nlohmann::json j = learn_json(r);
  EXPECT_EQ(j["weights"]["wander"].get<double>(), r.weights[1]);
  EXPECT_EQ(j["at_bound"], nlohmann::json({"wander"}));
  // a weight clear of the bound is not listed
  const std::vector<Record> bal = balance_records(5.0, 300, 11);
  const LearnResult b = learn(Method::kLsq, {"avoid", "wander"}, bal, no_bootstrap());
  EXPECT_LT(b.weights[1], 10.0);
  EXPECT_TRUE(b.at_bound.empty());
  EXPECT_EQ(learn_json(b)["at_bound"], nlohmann::json::array());
}

TEST(AtBound, ReachesMeansAtOrWithinOnePercent) {
  const LearnerConfig cfg;
  EXPECT_TRUE(reaches_bound(1000.0, cfg));
  EXPECT_TRUE(reaches_bound(990.0, cfg));
  EXPECT_FALSE(reaches_bound(989.99, cfg));
  EXPECT_FALSE(reaches_bound(std::nan(""), cfg));
}

}  // namespace
}  // namespace fuselab
