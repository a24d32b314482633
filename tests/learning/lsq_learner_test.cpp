// The N-behavior least-squares learner: known weights come back (exactly without noise, within 2%
// with angle noise) for 2, 3 and 4 behaviors; records without information are counted and left out.
#include "learning/lsq_learner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"
#include "core/error.h"
#include "core/rng.h"
#include "learning/pair_learner.h"

namespace fuselab {
namespace {

std::vector<std::string> names_of(std::size_t n) {
  const std::vector<std::string> all = {"avoid", "wander", "attract", "sonar_avoid"};
  return {all.begin(), all.begin() + static_cast<long>(n)};
}

// A teacher steering along Σ w_k v_k, its angle perturbed by Gaussian noise of `sigma_rad`. Every
// behavior's contribution w_k·|v_k| is of the same order, so that every weight matters.
std::vector<Record> make_records(const std::vector<double>& w, int n, double sigma_rad, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Record> out;
  while (static_cast<int>(out.size()) < n) {
    Record r;
    Vec2 f;
    for (std::size_t k = 0; k < w.size(); ++k) {
      const Vec2 v = Vec2::polar(rng.uniform(-kPi, kPi), rng.uniform(0.2, 2.0) / w[k]);
      r.vectors_R.push_back(v);
      f += v * w[k];
    }
    if (f.norm() < 0.3) continue;  // a nearly balanced field says little about the angle
    r.t_s = 0.1 * static_cast<double>(out.size());
    r.cmd_v_mps = 0.3;
    r.cmd_angle_rad = f.angle() + (sigma_rad > 0.0 ? rng.normal(0.0, sigma_rad) : 0.0);
    out.push_back(r);
  }
  return out;
}

TEST(LsqLearner, OneFreeWeightNoiseFreeIsExact) {
  for (double w : {0.4, 3.3, 14.4, 195.5}) {
    const std::vector<Record> r = make_records({1.0, w}, 200, 0.0, 3);
    const LearnResult res = learn_lsq(names_of(2), r);
    EXPECT_NEAR(res.weights[1], w, 1e-9 * w) << w;
    EXPECT_LT(*res.objective, 1e-20);
    EXPECT_EQ(res.used_records, 200u);
    EXPECT_LT(res.spread[1], 1e-8 * w);
  }
}

TEST(LsqLearner, NoisyWeightsWithinTwoPercentForTwoThreeFourBehaviors) {
  const std::vector<std::vector<double>> truths = {{1.0, 3.3}, {1.0, 0.5, 7.0}, {1.0, 2.0, 0.3, 12.0}};
  for (const auto& w : truths) {
    const std::vector<Record> r = make_records(w, 1000, deg_to_rad(2.0), 17);
    const LearnResult res = learn_lsq(names_of(w.size()), r);
    ASSERT_EQ(res.weights.size(), w.size());
    EXPECT_EQ(res.weights[0], 1.0);
    for (std::size_t k = 1; k < w.size(); ++k) {
      EXPECT_NEAR(res.weights[k], w[k], 0.02 * w[k]) << "behaviors " << w.size() << " weight " << k;
      // the bootstrap spread is small but not zero, and the truth is within a few spreads
      EXPECT_GT(res.spread[k], 0.0);
      EXPECT_LT(std::abs(res.weights[k] - w[k]), 5.0 * res.spread[k] + 1e-12);
    }
    // J at the optimum is near n·σ² and no worse than at the truth
    EXPECT_LE(*res.objective, lsq_objective(r, w) + 1e-12);
    EXPECT_NEAR(*res.objective / 1000.0, std::pow(deg_to_rad(2.0), 2), 0.3 * std::pow(deg_to_rad(2.0), 2));
  }
}

// J of a bootstrap resample (records by index, repeats counted) at full weights w
double resample_j(const std::vector<Record>& records, const std::vector<std::size_t>& sample, const std::vector<double>& w) {
  double j = 0.0;
  for (std::size_t t : sample) j += lsq_objective({records[t]}, w);
  return j;
}

// Golden-section minimum of f on [lo, hi], to 1e-12 of the bracket's size
template <class F>
double golden_search(F f, double lo, double hi) {
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  const double tol = 1e-12 * (hi - lo);
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo), f1 = f(x1), f2 = f(x2);
  while (hi - lo > tol) {
    if (f1 <= f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - phi * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + phi * (hi - lo), f2 = f(x2);
    }
  }
  return 0.5 * (lo + hi);
}

double sample_sd(const std::vector<double>& v) {
  double mean = 0.0, ss = 0.0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

TEST(LsqLearner, TheSpreadIsTheStandardDeviationOfEveryResamplesMinimum) {
  // A noisy teacher (20°: residuals large enough that JᵀJ alone misjudges J's curvature). Each
  // resample is drawn as learn_lsq draws it (LearnerConfig's seed, one index below the row count per
  // row; every record here is a row) and minimised here by golden-section search, nested for two
  // free weights; the spread is their standard deviation.
  LearnerConfig cfg;
  cfg.bootstrap_resamples = 12;
  for (const std::vector<double>& w : {std::vector<double>{1.0, 3.3}, std::vector<double>{1.0, 0.5, 7.0}}) {
    const std::vector<Record> records = make_records(w, 150, deg_to_rad(20.0), 29);
    const LearnResult res = learn_lsq(names_of(w.size()), records, cfg);
    Rng rng(cfg.seed);
    std::vector<std::vector<double>> minima(w.size());
    std::vector<std::size_t> sample(records.size());
    for (int b = 0; b < cfg.bootstrap_resamples; ++b) {
      for (std::size_t& t : sample) t = static_cast<std::size_t>(rng.below(records.size()));
      std::vector<double> x = res.weights;
      const auto along = [&](std::size_t k) {
        return golden_search([&](double v) { x[k] = v; return resample_j(records, sample, x); }, 0.25 * res.weights[k], 4.0 * res.weights[k]);
      };
      if (w.size() == 2) {
        x[1] = along(1);
      } else {
        x[1] = golden_search([&](double v) { x[1] = v; x[2] = along(2); return resample_j(records, sample, x); },
                             0.25 * res.weights[1], 4.0 * res.weights[1]);
        x[2] = along(2);
      }
      for (std::size_t k = 1; k < w.size(); ++k) minima[k].push_back(x[k]);
    }
    for (std::size_t k = 1; k < w.size(); ++k) {
      const double sd = sample_sd(minima[k]);
      EXPECT_GT(sd, 0.01 * w[k]) << "behaviors " << w.size() << " weight " << k;
      EXPECT_NEAR(res.spread[k], sd, 1e-6 * sd) << "behaviors " << w.size() << " weight " << k;
    }
  }
}

TEST(LsqLearner, ThreeBehaviorsNoiseFreeIsExact) {
  const std::vector<double> w = {1.0, 0.5, 7.0};
  const LearnResult res = learn_lsq(names_of(3), make_records(w, 300, 0.0, 8));
  EXPECT_NEAR(res.weights[1], 0.5, 1e-8);
  EXPECT_NEAR(res.weights[2], 7.0, 1e-7);
}

TEST(LsqLearner, AgreesWithThePaperOnNoiseFreePairs) {
  const std::vector<Record> r = make_records({1.0, 8.4}, 100, 0.0, 21);
  EXPECT_NEAR(learn_lsq(names_of(2), r).weights[1], learn_paper(names_of(2), r).weights[1], 1e-8);
}

TEST(LsqLearner, RecordsWithoutInformationAreCountedAndLeftOut) {
  std::vector<Record> r = make_records({1.0, 3.3}, 50, 0.0, 4);
  Record no_info;  // wander sees nothing: f = avoid whatever the weight
  no_info.vectors_R = {{1.0, 0.3}, {0.0, 0.0}};
  no_info.cmd_angle_rad = 2.0;  // and the teacher went elsewhere: would bias J if counted
  r.push_back(no_info);
  Record zero;  // every vector zero
  zero.vectors_R = {{0.0, 0.0}, {0.0, 0.0}};
  zero.cmd_angle_rad = 0.0;
  r.push_back(zero);
  Record turning;  // turning in place
  turning.vectors_R = {{1.0, 0.0}, {0.0, 1.0}};
  r.push_back(turning);
  const LearnResult res = learn_lsq(names_of(2), r);
  EXPECT_NEAR(res.weights[1], 3.3, 1e-9);
  EXPECT_EQ(res.used_records, 50u);
  EXPECT_EQ(res.dropped_records, 3u);
  EXPECT_EQ(res.dropped_by_reason[static_cast<std::size_t>(DropReason::kNoInformation)], 2u);
  EXPECT_EQ(res.dropped_by_reason[static_cast<std::size_t>(DropReason::kAngleUnknown)], 1u);
  EXPECT_EQ(res.per_record[50].reason, DropReason::kNoInformation);
  EXPECT_TRUE(std::isnan(res.per_record[52].value));
}

TEST(LsqLearner, WeightsStayInTheBox) {
  // a teacher who steers against the second behavior: its best weight is 0, not negative
  std::vector<Record> r;
  Rng rng(9);
  for (int i = 0; i < 100; ++i) {
    Record x;
    const Vec2 v1 = Vec2::polar(rng.uniform(-1.0, 1.0));
    const Vec2 v2 = Vec2::polar(rng.uniform(-3.0, 3.0));
    x.vectors_R = {v1, v2};
    x.cmd_angle_rad = (v1 - v2 * 0.5).angle();
    r.push_back(x);
  }
  const LearnResult res = learn_lsq(names_of(2), r);
  EXPECT_EQ(res.weights[1], 0.0);
  LearnerConfig cfg;
  cfg.lsq_bound = 2.0;  // and a weight beyond the bound stops at it
  const LearnResult capped = learn_lsq(names_of(2), make_records({1.0, 5.0}, 100, 0.0, 2), cfg);
  EXPECT_EQ(capped.weights[1], 2.0);
}

TEST(LsqLearner, NothingUsableThrows) {
  Record turning;
  turning.vectors_R = {{1.0, 0.0}, {0.0, 1.0}};
  EXPECT_THROW(learn_lsq(names_of(2), {turning}), RunError);
  EXPECT_THROW(learn_lsq({"avoid"}, {}), InputError);
}

}  // namespace
}  // namespace fuselab
