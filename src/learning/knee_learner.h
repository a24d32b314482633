#pragma once
/// \file The knee learner (beyond the paper; docs/learning.md "The knee"). lsq's objective
/// J(w) = Σₜ atan2(dₜ × fₜ, dₜ · fₜ)², fₜ = Σₖ wₖ·vₖ,ₜ, on lsq's rows, read along each free weight's
/// axis with the others held:
///
///     G = {0} ∪ knee_grid_min … lsq_bound, log-spaced in knee_grid_steps steps
///     J0 = J(0), J_min = min over G, drop = J0 − J_min
///     drop < knee_min_drop                        → no estimate (J is flat: nothing to learn)
///     J(bound) − J_min ≥ knee_kappa · drop        → a proper minimum: w = its argmin (golden section)
///     otherwise lim = J_min + knee_fraction · drop; the first grid index with J ≤ lim, bisected (in
///     log w, linear from 0) to hi − lo ≤ knee_tolerance · hi → w_knee; w = min(knee_margin · w_knee, bound)
///
/// With one free weight that is the whole rule. With more, the lsq optimum is taken when every axis
/// through it has a proper minimum; otherwise the rule is applied to one weight after the other, the
/// rest held at their current values (from 0), sweep after sweep until no weight moves by more than
/// 1e-6 of itself (at most knee_max_sweeps). J is summed in record order, so the result is the same
/// bits wherever it is computed (offline, online at the demonstration's end).
///
/// The spread: per free weight, its axis with the others at their final values; each bootstrap resample
/// sums the rows' squared angles with the resample's multiplicities and applies the same rule on the
/// grid, the crossing interpolated in log w instead of bisected.
///
/// J on the grid is evaluated only where the rule reads it (learning/axis_grid.h): the values, and so
/// the weights and spreads, are those of the whole grid, from a fraction of its angles.
#include <string>
#include <vector>

#include "learning/learn_result.h"

namespace fuselab {

/// The knee learner for names.size() ≥ 2 behaviors. Never throws for a lack of information: then
/// estimated = false and no_estimate says why.
/// With three or more behaviors it starts from lsq's optimum, read from and kept in `shared` when
/// given (lsq_learner.h).
LearnResult learn_knee(const std::vector<std::string>& names, const std::vector<Record>& records,
                       const LearnerConfig& cfg = {}, std::optional<LsqOptimum>* shared = nullptr);

/// The grid G: 0, then knee_grid_min · (lsq_bound / knee_grid_min)^(i / knee_grid_steps), i = 0 … steps.
std::vector<double> knee_grid(const LearnerConfig& cfg);

}  // namespace fuselab
