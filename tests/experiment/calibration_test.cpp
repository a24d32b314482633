// The knee's margin, re-measured on three passages no experiment judges, checked from both sides:
// margin × knee gets the controller through the passage it was demonstrated in (ratio ≤ margin), and
// stays below the closed-loop threshold of the next narrower judged passage (the margin cannot simply
// grow). Real demonstrations and real drives.
#include "experiment/calibration.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace fuselab {
namespace {

const std::string kSource = FUSELAB_SOURCE_DIR;

struct Case {
  Passage passage;
  const char* judged_experiment;  // where the next narrower judged passage is
  const char* judged_start;       // its validation start
};

TEST(Calibration, TheShippedMarginHoldsFromBothSides) {
  const LoadedExperiment s1 = load_experiment_inputs(kSource + "/config/scenario1.yaml");
  const LoadedExperiment s2 = load_experiment_inputs(kSource + "/config/scenario2.yaml");
  const double margin = LearnerConfig{}.knee_margin;
  CalibrationOptions o;
  o.seeds = 2;
  const std::vector<Case> cases = {
      {{Passage::Kind::kCorridor, 0.85}, "scenario1", "narrow"},  // 0.7 m
      {{Passage::Kind::kCorridor, 1.45}, "scenario1", "medium"},  // 1.2 m
      {{Passage::Kind::kGap, 1.15}, "scenario2", "gap"},          // 1.0 m
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const bool corridor = c.passage.kind == Passage::Kind::kCorridor;
    const PassageCalibration p = calibrate_passage(corridor ? s1 : s2, c.passage, o, i);
    ASSERT_EQ(p.knees.size(), 2u);
    // the bracket is a real one: the weight below fails, the one above succeeds
    EXPECT_LT(p.threshold.lo, p.threshold.hi);
    EXPECT_LE(p.threshold.hi / p.threshold.lo, 1.0 + o.rel_tolerance + 1e-12);
    for (double r : p.ratios) EXPECT_LE(r, margin) << c.passage.name();
    const LoadedExperiment& judged = corridor ? s1 : s2;
    const auto& starts = judged.experiment.validation;
    const auto it = std::find_if(starts.begin(), starts.end(), [&](const ValidationStart& s) { return s.name == c.judged_start; });
    ASSERT_NE(it, starts.end());
    const double kmax = *std::max_element(p.knees.begin(), p.knees.end());
    const Threshold t = closed_loop_threshold(judged, *it, kmax, 4.0 * kmax, 0.01, 7);
    EXPECT_LT(margin * kmax, t.lo) << c.passage.name() << ": margin × knee " << margin * kmax << " enters the judged "
                                   << c.judged_start << " passage (threshold " << t.lo << "–" << t.hi << ")";
  }
}

// The thresholds the report draws (calibrated_thresholds) are what `fuselab calibrate` measures: with
// the drives' seed of each passage, the bracket's lower end fails and its upper end gets through.
TEST(Calibration, TheReportsThresholdsAreBracketsOfTheCalibrationsDrives) {
  const LoadedExperiment s1 = load_experiment_inputs(kSource + "/config/scenario1.yaml");
  const LoadedExperiment s2 = load_experiment_inputs(kSource + "/config/scenario2.yaml");
  const CalibrationOptions o;  // calibrate's seed
  const auto& table = calibrated_thresholds();
  ASSERT_EQ(table.size(), 9u);
  for (std::size_t i = 0; i < table.size(); ++i) {
    const MeasuredThreshold& t = table[i];
    const bool corridor = t.passage.kind == Passage::Kind::kCorridor;
    const LoadedExperiment x = passage_experiment(corridor ? s1 : s2, t.passage);
    const ValidationStart& start = x.experiment.validation.front();
    const std::string through = corridor ? "traversed" : "reached_goal";
    const std::uint64_t seed = passage_seed(o, i) + 1;
    EXPECT_NE(run_validation(x, start, {1.0, t.lo}, seed, false).observed.name(), through) << t.passage.name() << " at " << t.lo;
    EXPECT_EQ(run_validation(x, start, {1.0, t.hi}, seed, false).observed.name(), through) << t.passage.name() << " at " << t.hi;
  }
}

TEST(Calibration, APassageExperimentHasOnePassageOneRouteOneStart) {
  const LoadedExperiment s1 = load_experiment_inputs(kSource + "/config/scenario1.yaml");
  const LoadedExperiment x = passage_experiment(s1, {Passage::Kind::kCorridor, 0.95});
  ASSERT_EQ(x.experiment.demonstrations.size(), 1u);
  ASSERT_EQ(x.experiment.validation.size(), 1u);
  EXPECT_EQ(method_names(x.experiment.methods), std::vector<std::string>{"knee"});
  EXPECT_EQ(x.experiment.learning.knee_margin, 1.0);
  // the generator's one corridor: entrance x = 0, its axis y = 0; the start 0.6 m inside
  EXPECT_DOUBLE_EQ(x.experiment.validation[0].start.x, 0.6);
  EXPECT_DOUBLE_EQ(x.experiment.validation[0].start.y, 0.0);
}

}  // namespace
}  // namespace fuselab
