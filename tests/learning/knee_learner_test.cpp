// The knee learner: on a synthetic cliff the knee is the nearest-rank 90th percentile of the cliffs'
// positions; it scales with the vectors as a weight must; record order does not matter; the bound
// holds; records that say nothing give no estimate; exact fusion gives back known weights for 2, 3
// and 4 behaviors; separate cliffs per weight give each weight its own percentile; commands that
// drive backwards are left out.
#include "learning/knee_learner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/angles.h"
#include "core/error.h"
#include "core/rng.h"
#include "learning/lsq_learner.h"
#include "learning/online_learner.h"
#include "support/expect_input_error.h"
#include "support/learning_records.h"

namespace fuselab {
namespace {

std::vector<std::string> names_of(std::size_t n) {
  const std::vector<std::string> all = {"avoid", "wander", "attract", "sonar_avoid"};
  return {all.begin(), all.begin() + static_cast<long>(n)};
}

using test::record_of;

// The cliff: the teacher drives straight ahead (d = (1, 0)); the reference pushes back with A_t and
// the second behavior forward with 1, so a weight w explains record t iff w > A_t.
struct Cliff {
  std::vector<Record> records;
  std::vector<double> a;
};
Cliff make_cliff(int n, std::uint64_t seed, double lo = 4.0, double hi = 6.0) {
  Rng rng(seed);
  Cliff c;
  for (int i = 0; i < n; ++i) {
    const double a = rng.uniform(lo, hi);
    c.a.push_back(a);
    c.records.push_back(record_of(0.1 * i, {{-a, 0.01}, {1.0, 0.0}}, 0.0));
  }
  return c;
}

// The nearest-rank q-quantile: the ⌈q·N⌉-th smallest.
double nearest_rank(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[k - 1];
}

LearnerConfig margin_one() {
  LearnerConfig c;
  c.knee_margin = 1.0;
  c.bootstrap_resamples = 0;
  return c;
}

TEST(KneeLearner, CliffKneeIsTheNinetiethPercentile) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Cliff c = make_cliff(1000, seed);
    const double q90 = nearest_rank(c.a, 0.9);
    const LearnResult r = learn_knee(names_of(2), c.records, margin_one());
    ASSERT_TRUE(r.estimated) << r.no_estimate;
    EXPECT_EQ(r.knee[1].rule, KneeWeight::Rule::kKnee);
    EXPECT_NEAR(r.knee[1].w_raw, q90, 0.01 * q90) << "seed " << seed;
    EXPECT_EQ(r.weights[1], r.knee[1].w_raw);  // margin 1
    EXPECT_EQ(r.used_records, 1000u);
    // at w = 0 every record's fused vector (−A, 0.01) is atan2(0.01, −A) ≈ π off the teacher's
    double j0 = 0.0;
    for (double a : c.a) j0 += std::atan2(0.01, -a) * std::atan2(0.01, -a);
    EXPECT_NEAR(r.knee[1].j0, j0, 1e-9 * j0);
    EXPECT_DOUBLE_EQ(r.knee[1].lim, r.knee[1].j_min + 0.1 * (r.knee[1].j0 - r.knee[1].j_min));
  }
}

TEST(KneeLearner, TheMarginMultipliesTheKnee) {
  const Cliff c = make_cliff(1000, 4);
  LearnerConfig cfg = margin_one();
  const double raw = learn_knee(names_of(2), c.records, cfg).weights[1];
  cfg.knee_margin = 1.25;
  const LearnResult r = learn_knee(names_of(2), c.records, cfg);
  EXPECT_DOUBLE_EQ(r.weights[1], 1.25 * raw);
  EXPECT_EQ(r.knee[1].w_raw, raw);
}

TEST(KneeLearner, ScalesAsAWeight) {
  const Cliff c = make_cliff(1000, 5);
  LearnerConfig cfg;
  cfg.bootstrap_resamples = 0;
  const double w = learn_knee(names_of(2), c.records, cfg).weights[1];
  for (double k : {0.1, 10.0}) {
    std::vector<Record> v2 = c.records, v1 = c.records;
    for (auto& r : v2) r.vectors_R[1] = r.vectors_R[1] * k;
    for (auto& r : v1) r.vectors_R[0] = r.vectors_R[0] * k;
    EXPECT_NEAR(learn_knee(names_of(2), v2, cfg).weights[1], w / k, 1e-6 * w / k) << "v2 × " << k;
    EXPECT_NEAR(learn_knee(names_of(2), v1, cfg).weights[1], w * k, 1e-6 * w * k) << "v1 × " << k;
  }
}

TEST(KneeLearner, RecordOrderDoesNotMatter) {
  const Cliff c = make_cliff(1000, 6);
  LearnerConfig cfg;
  cfg.bootstrap_resamples = 0;
  const double w = learn_knee(names_of(2), c.records, cfg).weights[1];
  std::vector<Record> shuffled = c.records;
  Rng rng(99);
  for (std::size_t i = shuffled.size() - 1; i > 0; --i) std::swap(shuffled[i], shuffled[rng.below(i + 1)]);
  EXPECT_NEAR(learn_knee(names_of(2), shuffled, cfg).weights[1], w, 1e-12 * w);
}

TEST(KneeLearner, TheBoundHolds) {
  const Cliff c = make_cliff(500, 7, 900.0, 990.0);
  LearnerConfig cfg;
  cfg.bootstrap_resamples = 20;
  const LearnResult r = learn_knee(names_of(2), c.records, cfg);
  ASSERT_TRUE(r.estimated);
  EXPECT_GT(cfg.knee_margin * r.knee[1].w_raw, cfg.lsq_bound);
  EXPECT_EQ(r.weights[1], cfg.lsq_bound);
}

// A teacher who stops now and then with a noisy stick: between the cliff's records, commands with a
// small negative v, whose θ (the inverse: ω/k − sign(ω)·π, here π) points behind the robot. Each is
// explained only below its own balance a (f points back there); with every a above the cliff (6.5–8),
// used they would bend J up past the cliff into a proper minimum, and the weight would be that
// minimum instead of the knee. As reversing commands they are left out: the knee is the cliff's own,
// bit for bit.
TEST(KneeLearner, ReversingCommandsAreLeftOutAndTheKneeIsTheCliffsOwn) {
  const Cliff c = make_cliff(1000, 21);
  std::vector<Record> with_reversing, read_forward;
  Rng rng(22);
  for (std::size_t i = 0; i < c.records.size(); ++i) {
    with_reversing.push_back(c.records[i]);
    read_forward.push_back(c.records[i]);
    if (i % 10 != 0) continue;
    const double a = rng.uniform(6.5, 8.0);
    Record r = record_of(c.records[i].t_s + 0.05, {{-a, 0.01}, {1.0, 0.0}}, kPi);
    r.cmd_v_mps = -0.02;
    with_reversing.push_back(r);
    r.cmd_v_mps = 0.02;  // the same direction, read as a forward command
    read_forward.push_back(r);
  }
  const LearnResult cliff = learn_knee(names_of(2), c.records, margin_one());
  const LearnResult lr = learn_knee(names_of(2), with_reversing, margin_one());
  ASSERT_TRUE(cliff.estimated && lr.estimated);
  EXPECT_EQ(lr.weights[1], cliff.weights[1]);
  EXPECT_EQ(lr.knee[1].j0, cliff.knee[1].j0);
  EXPECT_EQ(lr.used_records, 1000u);
  EXPECT_EQ(lr.dropped_by_reason[static_cast<std::size_t>(DropReason::kReversing)], 100u);
  std::size_t reversing = 0;
  for (std::size_t i = 0; i < with_reversing.size(); ++i)
    if (lr.per_record[i].reason == DropReason::kReversing) {
      EXPECT_LT(with_reversing[i].cmd_v_mps, 0.0);
      ++reversing;
    }
  EXPECT_EQ(reversing, 100u);
  EXPECT_EQ(lr.knee[1].rule, KneeWeight::Rule::kKnee);
  // the same 100 directions as forward commands are used, and make a minimum between the cliff's top
  // (6) and their lowest balance (6.5): the rule is what keeps the knee
  const LearnResult fwd = learn_knee(names_of(2), read_forward, margin_one());
  EXPECT_EQ(fwd.used_records, 1100u);
  EXPECT_EQ(fwd.knee[1].rule, KneeWeight::Rule::kArgmin);
  EXPECT_GT(fwd.weights[1], *std::max_element(c.a.begin(), c.a.end()));
  EXPECT_LT(fwd.weights[1], 6.5);
  // lsq's objective leaves them out too
  EXPECT_EQ(lsq_objective(with_reversing, {1.0, 5.5}), lsq_objective(c.records, {1.0, 5.5}));
}

TEST(KneeLearner, NoInformationGivesNoEstimate) {
  std::vector<Record> zero, parallel;
  Rng rng(8);
  for (int i = 0; i < 200; ++i) {
    const Vec2 v1 = Vec2::polar(rng.uniform(-kPi, kPi), rng.uniform(0.5, 2.0));
    const double angle = rng.uniform(-0.5, 0.5);
    zero.push_back(record_of(0.1 * i, {v1, {0.0, 0.0}}, angle));
    parallel.push_back(record_of(0.1 * i, {v1, v1 * rng.uniform(0.1, 3.0)}, angle));  // f's direction never changes
  }
  const LearnResult z = learn_knee(names_of(2), zero);
  EXPECT_FALSE(z.estimated);
  EXPECT_TRUE(std::isnan(z.weights[1]));
  EXPECT_EQ(z.dropped_by_reason[static_cast<std::size_t>(DropReason::kNoInformation)], 200u);
  const LearnResult p = learn_knee(names_of(2), parallel);
  EXPECT_FALSE(p.estimated);
  EXPECT_NE(p.no_estimate.find("flat"), std::string::npos) << p.no_estimate;
  EXPECT_TRUE(std::isnan(p.weights[1]));
  // a JSON without weights: null, and why
  const nlohmann::json j = learn_json(p);
  EXPECT_TRUE(j["weights"]["wander"].is_null());
  EXPECT_FALSE(j["estimated"].get<bool>());
}

TEST(KneeLearner, AFlatButInformativeDropBelowTheMinimumGivesNoEstimate) {
  const Cliff c = make_cliff(10, 9);
  LearnerConfig cfg;
  cfg.knee_min_drop = 1000.0;  // ten records can drop J by at most 10 π² ≈ 99 rad²
  EXPECT_FALSE(learn_knee(names_of(2), c.records, cfg).estimated);
  cfg.knee_min_drop = 1.0;
  EXPECT_TRUE(learn_knee(names_of(2), c.records, cfg).estimated);
}

// Exact fusion with noise: the teacher steers along Σ w_k v_k, the angle perturbed by 2° (σ). J has
// a proper minimum at the true weights, and the rule takes it.
std::vector<Record> fused_records(const std::vector<double>& w, int n, double sigma_rad, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Record> out;
  while (static_cast<int>(out.size()) < n) {
    std::vector<Vec2> v;
    Vec2 f;
    for (std::size_t k = 0; k < w.size(); ++k) {
      v.push_back(Vec2::polar(rng.uniform(-kPi, kPi), rng.uniform(0.2, 2.0) / w[k]));
      f += v.back() * w[k];
    }
    if (f.norm() < 0.3) continue;
    out.push_back(record_of(0.1 * static_cast<double>(out.size()), v, f.angle() + rng.normal(0.0, sigma_rad)));
  }
  return out;
}

TEST(KneeLearner, ExactFusionGivesBackKnownWeightsForTwoThreeFourBehaviors) {
  const std::vector<std::vector<double>> truths = {{1.0, 3.3}, {1.0, 0.5, 7.0}, {1.0, 2.0, 0.3, 12.0}};
  for (const auto& w : truths) {
    LearnerConfig cfg;
    cfg.bootstrap_resamples = 0;
    const LearnResult r = learn_knee(names_of(w.size()), fused_records(w, 1000, deg_to_rad(2.0), 17), cfg);
    ASSERT_TRUE(r.estimated) << r.no_estimate;
    for (std::size_t k = 1; k < w.size(); ++k) {
      EXPECT_EQ(r.knee[k].rule, KneeWeight::Rule::kArgmin) << w.size() << " behaviors, weight " << k;
      EXPECT_NEAR(r.weights[k], w[k], 0.02 * w[k]) << w.size() << " behaviors, weight " << k;
    }
  }
}

// A shallow proper minimum. The teacher drives straight ahead (d = (1, 0)) through three kinds of record:
// - 100 cliff records, in which the reference pushes back with A_t and the second behavior forward with
//   1, so w > A_t explains each (A_t uniform in [4, 6]);
// - 30 records in which the teacher drives on past the second behavior's sideways pull (0, 0.05): more
//   weight explains less, so J has a proper minimum just past the cliff;
// - 900 records that no weight explains: both vectors point back, a residual of π each, whatever w.
// J(0) ≈ 1030 π², the drop ≈ 100 π², about a tenth of J(0): shallow. The weight is the knee (about the
// cliff's 90th percentile) with the margin, never past the minimum; with knee_shallow_drop 0 the
// same J is an ordinary proper minimum and the weight is its argmin.
std::vector<Record> shallow_records(std::vector<double>& a) {
  Rng rng(31);
  std::vector<Record> rs;
  for (int i = 0; i < 100; ++i) {
    a.push_back(rng.uniform(4.0, 6.0));
    rs.push_back(record_of(0.1 * i, {{-a.back(), 0.01}, {1.0, 0.0}}, 0.0));
  }
  for (int i = 0; i < 30; ++i) rs.push_back(record_of(10.0 + 0.1 * i, {{1.0, 0.0}, {0.0, 0.05}}, 0.0));
  for (int i = 0; i < 900; ++i) rs.push_back(record_of(13.0 + 0.1 * i, {{-1.0, 0.0}, {-1.0, 0.0}}, 0.0));
  return rs;
}

TEST(KneeLearner, AShallowMinimumTakesTheKneeNeverPastTheMinimum) {
  std::vector<double> a;
  const std::vector<Record> rs = shallow_records(a);
  const double a_max = *std::max_element(a.begin(), a.end());
  LearnerConfig one = margin_one();
  const LearnResult r = learn_knee(names_of(2), rs, one);
  ASSERT_TRUE(r.estimated) << r.no_estimate;
  const KneeWeight& k = r.knee[1];
  ASSERT_EQ(k.rule, KneeWeight::Rule::kShallow);
  EXPECT_LT(k.j0 - k.j_min, 0.4 * k.j0);
  EXPECT_GT(k.j0 - k.j_min, 0.05 * k.j0);
  // the minimum lies just past the cliff: every cliff record explained, the sideways pull still small
  EXPECT_GT(k.w_raw, a_max);
  EXPECT_LT(k.w_raw, a_max + 0.5);
  // the knee: the cliff's 90th percentile within two records (near its own A_t a record's residual is
  // between 0 and π, the reference's 0.01 sideways; the 30 sideways records add a little)
  std::vector<double> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_GE(k.w_knee, sorted[87]);
  EXPECT_LE(k.w_knee, sorted[91]);
  EXPECT_EQ(r.weights[1], k.w_knee);  // margin 1: the knee, below the minimum
  // the shipped margin would put it past the minimum (1.25 × 5.8 > 6): the minimum caps it
  LearnerConfig shipped;
  shipped.bootstrap_resamples = 0;
  const LearnResult m = learn_knee(names_of(2), rs, shipped);
  ASSERT_EQ(m.knee[1].rule, KneeWeight::Rule::kShallow);
  ASSERT_GT(shipped.knee_margin * m.knee[1].w_knee, m.knee[1].w_raw);
  EXPECT_EQ(m.weights[1], m.knee[1].w_raw);
  // with the rule off, the same J is an ordinary proper minimum, taken as it is
  LearnerConfig off = margin_one();
  off.knee_shallow_drop = 0.0;
  const LearnResult o = learn_knee(names_of(2), rs, off);
  ASSERT_EQ(o.knee[1].rule, KneeWeight::Rule::kArgmin);
  EXPECT_EQ(o.weights[1], o.knee[1].w_raw);
  EXPECT_EQ(o.knee[1].w_raw, k.w_raw);
  EXPECT_GT(o.weights[1], r.weights[1]);
}

// Exact fusion's minima are sharp: the drop is nearly all of J(0), so the shallow rule leaves them.
TEST(KneeLearner, ExactFusionMinimaAreNotShallow) {
  for (const auto& w : std::vector<std::vector<double>>{{1.0, 3.3}, {1.0, 0.5, 7.0}}) {
    LearnerConfig cfg;
    cfg.bootstrap_resamples = 0;
    const LearnResult r = learn_knee(names_of(w.size()), fused_records(w, 1000, deg_to_rad(2.0), 17), cfg);
    ASSERT_TRUE(r.estimated) << r.no_estimate;
    for (std::size_t k = 1; k < w.size(); ++k) {
      EXPECT_GT(r.knee[k].j0 - r.knee[k].j_min, 0.9 * r.knee[k].j0) << w.size() << " behaviors, weight " << k;
      EXPECT_EQ(r.weights[k], r.knee[k].w_raw);
    }
  }
}

// One cliff per free weight: records of group k move only behavior k (forward, 1) against the
// reference (backward, A_t). J separates into one cliff per weight; each weight's knee is its own
// group's 90th percentile, none at the bound.
TEST(KneeLearner, SeparateCliffsGiveEachWeightItsOwnPercentile) {
  for (std::size_t n : {3u, 4u}) {
    Rng rng(10 + n);
    std::vector<Record> records;
    std::vector<std::vector<double>> a(n);
    const std::vector<std::pair<double, double>> ranges = {{0, 0}, {4.0, 6.0}, {40.0, 80.0}, {15.0, 25.0}};
    for (int i = 0; i < 600 * static_cast<int>(n - 1); ++i) {
      const std::size_t k = 1 + static_cast<std::size_t>(i) % (n - 1);
      const double ak = rng.uniform(ranges[k].first, ranges[k].second);
      a[k].push_back(ak);
      std::vector<Vec2> v(n, Vec2{0.0, 0.0});
      v[0] = {-ak, 0.01};
      v[k] = {1.0, 0.0};
      records.push_back(record_of(0.1 * i, v, 0.0));
    }
    const LearnResult r = learn_knee(names_of(n), records, margin_one());
    ASSERT_TRUE(r.estimated) << r.no_estimate;
    for (std::size_t k = 1; k < n; ++k) {
      const double q90 = nearest_rank(a[k], 0.9);
      EXPECT_EQ(r.knee[k].rule, KneeWeight::Rule::kKnee) << n << " behaviors, weight " << k;
      EXPECT_NEAR(r.knee[k].w_raw, q90, 0.01 * q90) << n << " behaviors, weight " << k;
      EXPECT_LT(r.weights[k], 1000.0);
    }
  }
}

TEST(KneeLearner, TheSpreadComesFromTheBootstrap) {
  const Cliff c = make_cliff(1000, 11);
  LearnerConfig cfg;
  cfg.bootstrap_resamples = 100;
  const LearnResult r = learn_knee(names_of(2), c.records, cfg);
  // the 90th percentile of N uniform draws on [4, 6] has a standard error of about
  // (6 − 4) · sqrt(0.9 · 0.1 / N) = 0.019, times the margin
  EXPECT_GT(r.spread[1], 0.3 * 0.019 * cfg.knee_margin);
  EXPECT_LT(r.spread[1], 3.0 * 0.019 * cfg.knee_margin);
  EXPECT_EQ(r.spread[0], 0.0);
}

TEST(KneeLearner, OnlineEqualsOfflineBitForBit) {
  const Cliff c = make_cliff(300, 12);
  LearnerConfig cfg;
  cfg.bootstrap_resamples = 30;
  OnlineLearner online(names_of(2), cfg);
  for (const Record& r : c.records) online.add(r);
  const LearnResult a = online.finish(Method::kKnee), b = learn_knee(names_of(2), c.records, cfg);
  EXPECT_EQ(a.weights, b.weights);
  EXPECT_EQ(a.spread, b.spread);
}

TEST(KneeLearner, TheGridIsLogSpacedFromItsMinimumToTheBound) {
  LearnerConfig cfg;
  const std::vector<double> g = knee_grid(cfg);
  ASSERT_EQ(g.size(), 1202u);
  EXPECT_EQ(g[0], 0.0);
  EXPECT_DOUBLE_EQ(g[1], 1e-3);
  EXPECT_NEAR(g.back(), 1000.0, 1e-9);
  EXPECT_NEAR(g[2] / g[1], std::pow(10.0, 6.0 / 1200.0), 1e-12);
}

}  // namespace
}  // namespace fuselab

namespace fuselab {
namespace {

LearnerConfig config_of(const std::string& yaml) { return LearnerConfig::from_yaml(YAML::Load(yaml), "exp.yaml"); }

TEST(KneeConfig, KeysAreReadAndBadValuesNameTheirLine) {
  const LearnerConfig c = config_of("knee_fraction: 0.2\nknee_margin: 1.5\nknee_kappa: 0.1\nknee_grid_steps: 600\nknee_shallow_drop: 0.25\n");
  EXPECT_EQ(c.knee_fraction, 0.2);
  EXPECT_EQ(c.knee_margin, 1.5);
  EXPECT_EQ(c.knee_kappa, 0.1);
  EXPECT_EQ(c.knee_grid_steps, 600);
  EXPECT_EQ(c.knee_shallow_drop, 0.25);
  for (const char* bad : {"knee_fraction: 0\n", "knee_fraction: 1\n", "knee_fraction: 1.5\n", "knee_margin: 0.9\n",
                          "knee_kappa: -1\n", "knee_shallow_drop: 1.5\n", "knee_shallow_drop: -0.1\n", "knee_grid_steps: 5\n", "knee_tolerance: 0\n", "knee_grid_min: 0\n"}) {
    const std::string key(bad, std::string(bad).find(':'));
    EXPECT_INPUT_ERROR(config_of(std::string("outlier_bound: 1000\n") + bad), "exp.yaml", 2, key) << bad;
  }
}

TEST(KneeConfig, UnknownMethodNamesTheKnownOnes) {
  EXPECT_EQ(parse_method("knee"), Method::kKnee);
  EXPECT_INPUT_ERROR(parse_method("kneee"), "--method", 0, "known: paper, median, lsq, knee");
}

}  // namespace
}  // namespace fuselab
