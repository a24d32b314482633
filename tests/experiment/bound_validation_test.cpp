// A knee weight that would reach the search bound (docs/learning.md "At the bound") reaches the
// validation as no estimate: not run, observed no_estimate, a failure with the start's expectation;
// the same unit's weights below the bound run and are judged as usual.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/rng.h"
#include "experiment/runner.h"
#include "learning/learn_result.h"

namespace fuselab {
namespace {

const std::string kSource = FUSELAB_SOURCE_DIR;

// The cliff (tests/learning/knee_learner_test.cpp): the teacher drives ahead, avoid pushes back with
// A ∈ [lo, hi], wander forward with 1; the knee is the 90th percentile of A, × the margin 1.25.
std::vector<Record> cliff(double lo, double hi) {
  Rng rng(5);
  std::vector<Record> out;
  for (int i = 0; i < 300; ++i) {
    Record r;
    r.t_s = 0.1 * i;
    r.cmd_v_mps = 0.3;
    r.cmd_angle_rad = 0.0;
    r.vectors_R = {{-rng.uniform(lo, hi), 0.01}, {1.0, 0.0}};
    out.push_back(r);
  }
  return out;
}

TEST(BoundValidation, AKneeWeightThatWouldReachTheBoundIsAFailedValidation) {
  const LoadedExperiment x = load_experiment_inputs(kSource + "/config/scenario1.yaml");
  LearnerConfig cfg = x.experiment.learning;
  cfg.bootstrap_resamples = 0;
  const std::size_t knee = static_cast<std::size_t>(
      std::find(x.experiment.methods.begin(), x.experiment.methods.end(), Method::kKnee) - x.experiment.methods.begin());
  ASSERT_LT(knee, x.experiment.methods.size());
  const std::size_t k = knee * x.experiment.validation.size();  // the knee's first validation start
  const LearnResult at = learn(Method::kKnee, x.experiment.behaviors, cliff(900.0, 990.0), cfg);
  ASSERT_FALSE(at.estimated);  // 1.25 × ≈ 981 is past the bound
  const ValidationResult v = run_unit_validation(x, "narrow", 0, 11, k, at.weights, false);
  EXPECT_EQ(v.observed.name(), "no_estimate");
  EXPECT_FALSE(v.success);
  EXPECT_TRUE(v.expected.has_value());  // it counts: a failure of an expectation
  // far below the bound the same start runs: the narrow-trained weight 12.6 traverses the narrow corridor
  const LearnResult below = learn(Method::kKnee, x.experiment.behaviors, cliff(9.0, 10.0), cfg);
  ASSERT_TRUE(below.estimated) << below.no_estimate;
  EXPECT_TRUE(below.at_bound.empty());
  const ValidationResult w = run_unit_validation(x, "narrow", 0, 11, k, below.weights, false);
  EXPECT_NE(w.observed.name(), "no_estimate");
}

}  // namespace
}  // namespace fuselab
