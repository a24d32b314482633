#pragma once
/// \file Outcome maps: the learned controller driven with every weight pair of a grid from one
/// validation start, each run judged exactly as the experiment's validation judges it (the same
/// run_validation), so the map shows which weights give which outcome there. `fuselab map` is the
/// command line of outcome_map().
#include <cstdint>
#include <string>
#include <vector>

#include "experiment/runner.h"

namespace fuselab {

/// One axis of a weight grid: `behavior`'s weight takes `n` values from `lo` to `hi`, evenly spaced,
/// or evenly spaced in log(weight) when `log`.
struct MapAxis {
  std::string behavior;
  double lo = 0.0;
  double hi = 0.0;
  int n = 1;
  bool log = false;
  /// The n values, lo first; the first is lo and the last hi exactly. Log: lo·(hi/lo)^(i/(n−1)),
  /// computed as 10^(log10 lo + i·(log10 hi − log10 lo)/(n − 1)).
  std::vector<double> values() const;
};

/// Parses `name=LO:HI:N[,name=LO:HI:N]` (one or two axes) against the experiment's behaviors.
/// Throws InputError(flag, 0, ...) for an unknown or repeated behavior, a bad number, N outside
/// 1..1000, LO > HI, a negative weight, LO = HI with N > 1, or, with `log`, LO ≤ 0.
std::vector<MapAxis> parse_weights_grid(const std::string& text, bool log, const std::vector<std::string>& behaviors,
                                        const std::string& flag = "--weights-grid");

struct OutcomeMapCell {
  std::vector<double> weights;  ///< one per experiment behavior, in its order
  ValidationOutcome observed;   ///< the validation outcome (ValidationResult::observed)
  Outcome outcome;
};

struct OutcomeMap {
  std::string start;                 ///< the validation start's name
  std::vector<ValidationOutcome> outcomes; ///< every outcome the start can give (ValidationStart::outcomes)
  std::vector<std::string> behaviors;
  std::vector<MapAxis> axes;         ///< axes[0] varies fastest in `cells`
  std::uint64_t seed = 0;
  std::vector<OutcomeMapCell> cells; ///< axes[0].n × axes[1].n, axes[1] outer
};

/// The weights of every cell: `fixed` (one per behavior) with each axis's behavior replaced by its
/// grid value. Runs run_validation(x, start, weights, seed, false) for each, in cell order; every
/// cell gets the same seed, so only the weights differ between cells.
OutcomeMap outcome_map(const LoadedExperiment& x, const ValidationStart& start, const std::vector<MapAxis>& axes,
                       const std::vector<double>& fixed, std::uint64_t seed);

/// CSV, one row per cell: start,seed,<one column per behavior: its weight>,observed,reached_goal,
/// stalled,duration_s,distance_m,collisions,final_x_m,final_y_m.
std::string outcome_map_csv(const OutcomeMap& map);

/// One character per outcome: the first letter of a via region's name (upper case; the next unused
/// letter of the name when taken, else a digit), T traversed, R refused, * reached_goal, . stopped.
std::vector<char> outcome_chars(const std::vector<ValidationOutcome>& outcomes);

/// The map as a text grid: one character per cell, rows the second axis from its highest value
/// down (a single row with one axis), columns the first axis from its lowest value; each row starts
/// with its weight, the columns' weights are listed below (both to 3 significant digits), then the legend.
std::string outcome_map_text(const OutcomeMap& map);

}  // namespace fuselab
