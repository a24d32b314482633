#pragma once
/// \file What each learned weight is known to (docs/learning.md "What each weight is known to"). For
/// every free weight k, J(w) = Σₜ atan2(dₜ × fₜ, dₜ · fₜ)² (lsq's and the knee's objective, on lsq's
/// rows) along k's axis, every other weight held at its learned value, on the grid
///
///     G' = {0} ∪ log-spaced from knee_grid_min to lsq_bound in kIdentifiabilityGridSteps steps
///     J_min = the smallest J on G', refined by golden section between the neighbours of its grid point
///     drop = max over G' − J_min; lim = J_min + knee_fraction · drop
///     interval = [the smallest, the largest weight with J ≤ lim], each end bisected between its grid
///                points (in log w, linear from 0) to hi − lo ≤ 1e-9 · hi; an end on the grid's last
///                point is the bound itself
///     weak = drop < kWeakDrop_rad2
///
/// The same J for every method (paper and median included: J at their weights is defined though they
/// do not minimise it). With two behaviors the axis does not depend on the learned weight (the
/// reference is 1), so every method of a demonstration gets the same numbers.
#include <optional>
#include <vector>

#include "learning/learn_result.h"

namespace fuselab {

/// Log-spaced steps of the identifiability grid (a fifth of the knee's 1200: its ends are bisected).
inline constexpr int kIdentifiabilityGridSteps = 240;
/// A weight is weakly identified when J's drop along its axis is below this (unit: rad²). Measured on
/// the shipped scenarios' demonstrations (docs/learning.md "What each weight is known to").
inline constexpr double kWeakDrop_rad2 = 250.0;

/// One weight's identifiability: J along behavior k's axis through `weights` (all finite but k's,
/// which is not read). names.size() = weights.size() ≥ 2, 1 ≤ k < names.size().
WeightIdentifiability weight_identifiability(const std::vector<Record>& records, const std::vector<double>& weights,
                                             std::size_t k, const LearnerConfig& cfg = {});

/// Fills res.identifiability for every free weight of `res` (learned on `records`): nullopt for a
/// weight whose axis needs another weight that is NaN. With no record that carries information every
/// entry is nullopt.
void identify(LearnResult& res, const std::vector<Record>& records, const LearnerConfig& cfg = {});

/// learn_json's "identifiability": {name: {"interval": [lo, hi], "drop", "weak"} or null}.
nlohmann::json identifiability_json(const LearnResult& res);

}  // namespace fuselab
