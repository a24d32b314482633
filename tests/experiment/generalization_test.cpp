// Generalisation: the expected outcome of every width against the demonstrated one and the band;
// widths the robot cannot fit are refused at load; the runs themselves drive in generated corridors
// (a weight far above a corridor's threshold traverses it, one far below does not).
#include "experiment/generalization.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace fuselab {
namespace {

const std::string kSource = FUSELAB_SOURCE_DIR;

TEST(Generalization, ExpectedTraverseFromTheDemonstratedWidthRefuseBelowTheBand) {
  Generalization g;
  g.enabled = true;
  g.band_m = 0.1;
  g.demonstrated_width_m = {{"medium", 1.2}};
  EXPECT_EQ(outcome_name(generalization_expected(g, "medium", 1.2)), "traversed");
  EXPECT_EQ(outcome_name(generalization_expected(g, "medium", 2.4)), "traversed");
  EXPECT_EQ(outcome_name(generalization_expected(g, "medium", 1.2 - 0.1)), "");  // 1.0999…: inside the band
  EXPECT_EQ(outcome_name(generalization_expected(g, "medium", 1.15)), "");
  EXPECT_EQ(outcome_name(generalization_expected(g, "medium", 1.0)), "refused");
  EXPECT_EQ(outcome_name(generalization_expected(g, "medium", 0.6)), "refused");
  g.band_m = 0.0;
  EXPECT_EQ(outcome_name(generalization_expected(g, "medium", 1.1)), "refused");
}

TEST(Generalization, ScenarioOneRunsEveryTenthOfAMetreFromPointSixToTwoPointFour) {
  const LoadedExperiment x = load_experiment_inputs(kSource + "/config/scenario1.yaml");
  const Generalization& g = x.experiment.generalization;
  ASSERT_TRUE(g.enabled);
  ASSERT_EQ(g.widths_m.size(), 19u);
  EXPECT_DOUBLE_EQ(g.widths_m.front(), 0.6);
  EXPECT_DOUBLE_EQ(g.widths_m.back(), 2.4);
  EXPECT_EQ(g.demonstrated("medium"), 1.2);
  EXPECT_EQ(generalizations_per_unit(x.experiment), 19u);
  EXPECT_EQ(x.experiment.methods[default_method_index(x.experiment)], x.experiment.default_method);
}

TEST(Generalization, AWidthTheRobotCannotFitIsBadInput) {
  LoadedExperiment x = load_experiment_inputs(kSource + "/config/scenario1.yaml");
  const Eigen::AlignedBox2d fp = x.robot.footprint();
  const double across = fp.max().y() - fp.min().y();
  EXPECT_NEAR(across, 0.381, 0.001);  // the Pioneer's wheels, outer faces (docs/robot.md)
  x.experiment.generalization.widths_m = {across + 2 * 0.05 + 0.001};
  EXPECT_NO_THROW(check_generalization_widths(x));
  x.experiment.generalization.widths_m = {1.0, across + 2 * 0.05 - 0.001};
  EXPECT_THROW(check_generalization_widths(x), InputError);
}

TEST(Generalization, FarAboveTheThresholdTraversesFarBelowRefuses) {
  // a 1.0 m corridor: its threshold is about 4.7 (between the calibrated 0.95 m and 1.05 m ones)
  LoadedExperiment x = load_experiment_inputs(kSource + "/config/scenario1.yaml");
  x.experiment.generalization.widths_m = {1.0};
  const GeneralizationResult hi = run_unit_generalization(x, "medium", 0, 11, 0, {1.0, 12.0});
  const GeneralizationResult lo = run_unit_generalization(x, "medium", 0, 11, 0, {1.0, 1.5});
  EXPECT_EQ(hi.observed.name(), "traversed");
  EXPECT_EQ(lo.observed.name(), "refused");
  EXPECT_EQ(outcome_name(lo.expected), "refused");  // demonstrated 1.2, band 0.1
  EXPECT_TRUE(lo.success);
  EXPECT_FALSE(hi.success);
  const GeneralizationResult none = run_unit_generalization(x, "medium", 0, 11, 0, {1.0, std::nan("")});
  EXPECT_EQ(none.observed.name(), "no_estimate");
  EXPECT_FALSE(none.success);
}

}  // namespace
}  // namespace fuselab
