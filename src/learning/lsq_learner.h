#pragma once
/// \file The N-behavior learner (beyond the paper): the weights w (reference fixed at 1, the others
/// in [0, bound]) that minimise J(w) = Σₜ atan2(dₜ × fₜ, dₜ · fₜ)², the squared angles between the
/// teacher's direction dₜ and the fused vector fₜ = Σₖ wₖ·vₖ,ₜ. One free weight: a log-spaced plus
/// linear grid over [0, bound], the best local minima refined by golden-section search and polished by
/// Levenberg–Marquardt. More: projected Levenberg–Marquardt from the best grid points and seeded random
/// starts. Records with θ unknown, or whose non-reference vectors are all zero (f independent of w),
/// carry no information and are left out (counted). The spread is the standard deviation over a seeded
/// bootstrap of the records, each resample re-optimised from the full-data optimum.
#include <optional>
#include <vector>

#include "learning/learn_result.h"

namespace fuselab {

/// J(w) over `records` for full weights w (w[0] is used as given) (unit: rad²). Records with θ
/// unknown, reversing commands (v < 0) and f = 0 contribute nothing.
double lsq_objective(const std::vector<Record>& records, const std::vector<double>& weights);

/// The least-squares learner for names.size() ≥ 2 behaviors. `shared`, when given, holds the optimum
/// for these records and this config once found, and is read instead of searching again: the knee
/// starts from it with three or more behaviors, so a caller that learns both (OnlineLearner::finish)
/// finds it once. Its bits are the search's.
LearnResult learn_lsq(const std::vector<std::string>& names, const std::vector<Record>& records,
                      const LearnerConfig& cfg = {}, std::optional<LsqOptimum>* shared = nullptr);

}  // namespace fuselab
