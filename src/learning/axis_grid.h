#pragma once
/// \file J along one weight's axis on the knee's grid, evaluated only where the knee's rule reads it
/// (docs/learning.md, "The knee's cost"). Internal to the learners; in its own header for its tests.
///
/// The rule (knee_learner.h) reads, of J on the grid G: J(G[0]), J(G[last]), the smallest value and the
/// first index holding it, and the first index with J ≤ lim = J_min + knee_fraction · (J(0) − J_min).
/// Every row's angle moves monotonically with the weight (the row's fused vector moves on a straight
/// line, c0 + x·ak, s0 + x·bk), so over an interval of the grid a row's squared angle is at least the
/// smaller of its endpoints' when their angles have the same sign, and at least 0 otherwise. Summed
/// over the rows that bounds J on the interval from below; an interval whose bound is above the best
/// value found (or above lim) holds neither the minimum nor the crossing and is not evaluated.
#include <limits>
#include <vector>

#include "learning/learn_internal.h"

namespace fuselab {

/// J at every grid point the rule can read, each summed in row order exactly as AngleAxis::j (the same
/// bits); +infinity at the points it cannot read. `knee_fraction` and `knee_min_drop` are the rule's
/// (LearnerConfig). `evaluated`, when given, receives the number of grid points evaluated.
std::vector<double> axis_grid_j(const AngleAxis& ax, const std::vector<double>& grid, double knee_fraction, double knee_min_drop,
                                std::size_t* evaluated = nullptr);

}  // namespace fuselab
