// Scenario 3 (avoid + wander + attract): the knee's N-behavior rule learns two weights per teacher
// from real demonstrations, each teacher's pair takes that teacher's way, and giving one teacher's
// controller the other teacher's value of one weight alone flips the way it takes.
#include <gtest/gtest.h>

#include <algorithm>

#include "experiment/runner.h"

namespace fuselab {
namespace {

const std::string kSource = FUSELAB_SOURCE_DIR;

std::string way(const LoadedExperiment& x, const std::string& start, const std::vector<double>& w) {
  for (const auto& s : x.experiment.validation)
    if (s.name == start) return run_validation(x, s, w, 3, false).observed.name();
  return "no start " + start;
}

TEST(Scenario3Learning, EachTeachersWeightsTakeItsWayAndOneSwappedWeightFlipsIt) {
  const LoadedExperiment x = load_experiment_inputs(kSource + "/config/scenario3.yaml");
  const auto& methods = x.experiment.methods;
  const std::size_t knee = static_cast<std::size_t>(std::find(methods.begin(), methods.end(), Method::kKnee) - methods.begin());
  ASSERT_LT(knee, methods.size());
  const DemoResult direct = run_demonstration(x, 0, 0, false), detour = run_demonstration(x, 1, 0, false);
  ASSERT_EQ(direct.demo, "direct");
  ASSERT_EQ(detour.demo, "detour");
  const std::vector<double> a = direct.learned[knee].weights, b = detour.learned[knee].weights;  // avoid, wander, attract
  ASSERT_TRUE(direct.learned[knee].estimated && detour.learned[knee].estimated);
  // the bold teacher: less wander, much more attract; neither at the bound
  EXPECT_LT(a[1], b[1]);
  EXPECT_GT(a[2], 1.5 * b[2]);
  for (double w : {a[1], a[2], b[1], b[2]}) EXPECT_LT(w, 1000.0);
  EXPECT_EQ(way(x, "fork", a), "via_narrow");
  EXPECT_EQ(way(x, "approach", a), "via_narrow");
  EXPECT_EQ(way(x, "fork", b), "via_detour");
  EXPECT_EQ(way(x, "approach", b), "via_detour");
  // the direct teacher's controller with the detour teacher's attract: the detour
  EXPECT_EQ(way(x, "fork", {1.0, a[1], b[2]}), "via_detour");
  EXPECT_EQ(way(x, "approach", {1.0, a[1], b[2]}), "via_detour");
  // the detour teacher's controller with the direct teacher's attract: the narrow corridor from the fork
  EXPECT_EQ(way(x, "fork", {1.0, b[1], a[2]}), "via_narrow");
  std::cerr << "[measured] knee: direct wander " << a[1] << " attract " << a[2] << "; detour wander " << b[1] << " attract "
            << b[2] << "\n";
}

}  // namespace
}  // namespace fuselab
