// Outcome maps: grid values and their parsing, the characters and the text grid of a map written by
// hand, and a small real map of scenario 3 whose cells must sit where the cells of the full map in
// docs/learning.md are (the order of the cells is the contract).
#include "experiment/outcome_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <tuple>

#include "core/csv.h"
#include "core/error.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

const std::string kSource = FUSELAB_SOURCE_DIR;
const std::vector<std::string> kBehaviors = {"avoid", "wander", "attract"};

TEST(MapAxis, LinearAndLogValues) {
  MapAxis a{"wander", 0.0, 2.0, 5, false};
  EXPECT_EQ(a.values(), (std::vector<double>{0.0, 0.5, 1.0, 1.5, 2.0}));
  // 0.1 .. 100 in 4 log steps: one per decade
  MapAxis b{"wander", 0.1, 100.0, 4, true};
  const auto v = b.values();
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0], 0.1);
  EXPECT_NEAR(v[1], 1.0, 1e-15);
  EXPECT_NEAR(v[2], 10.0, 1e-14);
  EXPECT_EQ(v[3], 100.0);
  // 1 .. 1000 in 13 values: 10^(k/4); k = 2 is sqrt(10) = 3.16227766016838
  MapAxis c{"attract", 1.0, 1000.0, 13, true};
  EXPECT_NEAR(c.values()[2], 3.16227766016838, 1e-13);
  EXPECT_NEAR(c.values()[6], 31.6227766016838, 1e-12);
  MapAxis one{"attract", 7.0, 7.0, 1, true};
  EXPECT_EQ(one.values(), (std::vector<double>{7.0}));
}

TEST(ParseWeightsGrid, TwoAxes) {
  const auto axes = parse_weights_grid("wander=0.1:100:13,attract=1:1000:7", true, kBehaviors);
  ASSERT_EQ(axes.size(), 2u);
  EXPECT_EQ(axes[0].behavior, "wander");
  EXPECT_EQ(axes[0].lo, 0.1);
  EXPECT_EQ(axes[0].hi, 100.0);
  EXPECT_EQ(axes[0].n, 13);
  EXPECT_TRUE(axes[0].log);
  EXPECT_EQ(axes[1].behavior, "attract");
  EXPECT_EQ(axes[1].n, 7);
}

TEST(ParseWeightsGrid, BadGridsNameTheFlag) {
  for (const auto& [text, log, word] : std::vector<std::tuple<std::string, bool, std::string>>{
           {"wonder=0.1:100:13", false, "not a behavior of the experiment (avoid, wander, attract)"},
           {"wander=0.1:100:13,wander=1:2:2", false, "given twice"},
           {"wander=0.1:100", false, "expected wander=LO:HI:N"},
           {"wander", false, "expected name=LO:HI:N"},
           {"wander=0.1:lots:13", false, "finite numbers"},
           {"wander=0.1:100:2.5", false, "whole number"},
           {"wander=0.1:100:0", false, "whole number"},
           {"wander=0.1:100:1001", false, "whole number"},
           {"wander=-1:100:3", false, ">= 0"},
           {"wander=100:0.1:3", false, "LO must not exceed HI"},
           {"wander=2:2:3", false, "use N = 1"},
           {"wander=0:100:13", true, "LO > 0"},
           {"wander=1:2:2,attract=1:2:2,avoid=1:2:2", false, "one or two axes"},
           {"", false, "one or two axes"},
       }) {
    SCOPED_TRACE(text);
    const std::string grid = text;  // a lambda cannot capture a structured binding in C++17
    const bool log_spaced = log;
    EXPECT_INPUT_ERROR(parse_weights_grid(grid, log_spaced, kBehaviors), "--weights-grid", 0, word);
  }
}

// Outcomes by name (each a name the parser knows).
std::vector<ValidationOutcome> outcomes(std::initializer_list<const char*> names) {
  std::vector<ValidationOutcome> v;
  for (const char* n : names) v.push_back(ValidationOutcome::parse(n).value());
  return v;
}

TEST(OutcomeChars, FixedAndFromTheRegionNames) {
  EXPECT_EQ(outcome_chars(outcomes({"via_narrow", "via_detour", "reached_goal", "stopped"})), (std::vector<char>{'N', 'D', '*', '.'}));
  EXPECT_EQ(outcome_chars(outcomes({"traversed", "refused"})), (std::vector<char>{'T', 'R'}));
  // taken letters move on along the name; a name without a free letter gets a digit
  EXPECT_EQ(outcome_chars(outcomes({"via_direct", "via_detour", "via_dd", "reached_goal", "stopped"})),
            (std::vector<char>{'D', 'E', '0', '*', '.'}));
}

TEST(OutcomeMapText, OneCharacterPerCellHighestRowFirst) {
  OutcomeMap m;
  m.start = "fork";
  m.outcomes = outcomes({"via_narrow", "via_detour", "reached_goal", "stopped"});
  m.behaviors = kBehaviors;
  m.axes = {MapAxis{"wander", 0.1, 10.0, 3, true}, MapAxis{"attract", 1.0, 100.0, 2, true}};
  m.seed = 3;
  // cells: axis 0 fastest; row attract = 1 first
  for (const ValidationOutcome& o : outcomes({"stopped", "via_detour", "via_detour", "stopped", "via_narrow", "reached_goal"})) {
    OutcomeMapCell c;
    c.observed = o;
    m.cells.push_back(c);
  }
  EXPECT_EQ(outcome_map_text(m),
            "start fork, seed 3: rows attract (highest first), columns wander (lowest first), log-spaced\n"
            "100 |.N*\n"
            "  1 |.DD\n"
            "wander: 0.1 1 10\n"
            "legend: N via_narrow D via_detour * reached_goal . stopped\n");
}

TEST(OutcomeMap, RealDrivesInCellOrderWithTheCsv) {
  const LoadedExperiment x = load_experiment_inputs(kSource + "/config/scenario3.yaml");
  const ValidationStart& fork = x.experiment.validation.at(0);
  ASSERT_EQ(fork.name, "fork");
  // wander 0.178 and 17.8 by attract 10 and 562 (cells of the 13 x 13 map at seed 3):
  // (0.178, 10) stopped, (17.8, 10) detour, (0.178, 562) narrow, (17.8, 562) stopped at the block's corner.
  const std::vector<MapAxis> axes = {MapAxis{"wander", 0.1778279410038923, 17.78279410038923, 2, true},
                                     MapAxis{"attract", 10.0, 562.341325190349, 2, true}};
  const OutcomeMap m = outcome_map(x, fork, axes, {1.0, 1.0, 1.0}, 3);
  ASSERT_EQ(m.cells.size(), 4u);
  EXPECT_EQ(m.cells[0].weights, (std::vector<double>{1.0, 0.1778279410038923, 10.0}));
  EXPECT_EQ(m.cells[1].weights, (std::vector<double>{1.0, 17.78279410038923, 10.0}));
  EXPECT_EQ(m.cells[2].weights, (std::vector<double>{1.0, 0.1778279410038923, 562.341325190349}));
  EXPECT_EQ(m.cells[0].observed.name(), "stopped");
  EXPECT_EQ(m.cells[1].observed.name(), "via_detour");
  EXPECT_EQ(m.cells[2].observed.name(), "via_narrow");
  EXPECT_EQ(m.cells[3].observed.name(), "stopped");
  // each cell is the validation run itself
  const ValidationResult v = run_validation(x, fork, m.cells[2].weights, 3, false);
  EXPECT_EQ(v.observed, m.cells[2].observed);
  EXPECT_EQ(v.outcome.final_pose.x, m.cells[2].outcome.final_pose.x);
  EXPECT_EQ(v.outcome.duration_s, m.cells[2].outcome.duration_s);

  const CsvTable t = parse_csv(outcome_map_csv(m), "map.csv");
  ASSERT_EQ(t.rows.size(), 4u);
  EXPECT_EQ(t.header, (std::vector<std::string>{"start", "seed", "avoid", "wander", "attract", "observed", "reached_goal", "stalled",
                                                "duration_s", "distance_m", "collisions", "final_x_m", "final_y_m"}));
  EXPECT_EQ(t.rows[1][t.column("observed")], "via_detour");
  EXPECT_EQ(t.rows[1][t.column("wander")], "17.78279410038923");
  EXPECT_EQ(t.rows[2][t.column("attract")], "562.341325190349");
  EXPECT_EQ(t.rows[0][t.column("reached_goal")], "0");
  EXPECT_EQ(t.rows[1][t.column("reached_goal")], "1");
}

}  // namespace
}  // namespace fuselab
