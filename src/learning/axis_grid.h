#pragma once
/// \file J along one weight's axis on the knee's grid, evaluated only where the knee's rule reads it
/// (docs/learning.md, "The knee's cost"). Internal to the learners; in its own header for its tests.
///
/// The rule (knee_learner.h) reads, of J on the grid G: J(G[0]), J(G[last]), the smallest value and the
/// first index holding it, and the first index with J ≤ lim = J_min + knee_fraction · (J(0) − J_min)
/// (for the bootstrap's interpolation, the point before it too). Every row's angle moves monotonically
/// with the weight (the row's fused vector moves on a straight line, c0 + x·ak, s0 + x·bk), so between
/// two grid points a row's squared angle is at least the smaller of theirs when their angles have the
/// same sign, and at least 0 otherwise. Summed over the rows (with their bootstrap multiplicities) that
/// bounds J on the interval from below. An interval is evaluated only where its bound is not above the
/// smallest J found (for the minimum) or lim (for the crossing, from the left, up to the first point at
/// or below).
#include <cstddef>
#include <limits>
#include <vector>

#include "learning/learn_internal.h"

namespace fuselab {

/// The knee rule's reading of J on the grid `jg` (+infinity where not evaluated): `imin`, the first index
/// of the smallest value, and lim = J_min + knee_fraction · (J(0) − J_min). Returns false when J is flat
/// (J(0) − J_min not above 0, or below knee_min_drop); imin and lim are set either way. The rule
/// (knee_learner.cpp) and the sparse evaluations below read the grid through this one function.
bool knee_reading(const std::vector<double>& jg, double knee_fraction, double knee_min_drop, std::size_t& imin, double& lim);

/// One axis on one grid, for any number of evaluations (a sweep's one, or a bootstrap's resamples):
/// every row's angle at a grid point is computed once, when first needed.
class AxisGrid {
 public:
  AxisGrid(const AngleAxis& ax, const std::vector<double>& grid);
  /// J at every grid point the rule can read, +infinity at the others. `weight` is each row's
  /// multiplicity (1 for every row, or a bootstrap resample's counts). Each value is Σₜ weight[t] ·
  /// angle²ₜ in row order, the bits of the full table's sums (weight 0 adds +0, as leaving the row out).
  /// `knee_fraction`, `knee_min_drop`: the rule's (LearnerConfig). `interpolate` also evaluates the point
  /// before the first crossing of lim (the bootstrap interpolates between the two).
  std::vector<double> j(const std::vector<double>& weight, double knee_fraction, double knee_min_drop, bool interpolate);
  /// Row t's angle at G[g]: atan2(c0 + x·ak, s0 + x·bk), 0 where both are 0 (unit: rad).
  const std::vector<double>& angles(std::size_t g);
  const std::vector<double>& grid() const { return grid_; }
  std::size_t rows() const { return ax_.rows(); }
  /// Grid points whose angles were computed so far.
  std::size_t computed() const { return computed_; }

 private:
  void prepare();
  void evaluate_between(std::size_t a, std::size_t b, const std::vector<double>& weight, const std::vector<std::size_t>& rows,
                        std::vector<double>& jg);
  const AngleAxis& ax_;
  const std::vector<double>& grid_;
  std::vector<std::vector<double>> angle_;
  std::size_t computed_ = 0;
  std::vector<std::size_t> coarse_;
  std::vector<double> coarse_e2_;  ///< rows × coarse, row-major: the coarse points' squared angles
  std::vector<double> bound_;      ///< rows × (coarse − 1): each row's lower bound between coarse points
};

/// J on a grid read one point at a time where a question needs it, every row once (a sweep's and the
/// identifiability's): from a few coarse points, the stretches between bisected where the rows' bounds
/// allow (the lower bound above; the upper: between ends of one sign a row's squared angle is at most
/// the larger of theirs, between ends of opposite signs too when |u| + |v| < π, and π² otherwise).
/// Each value is AngleAxis::j's, bit for bit. `values()` holds +infinity where not evaluated.
class SparseAxis {
 public:
  explicit SparseAxis(AxisGrid& grid);
  /// The first index of the grid's smallest J, from every `stride`-th point and what the bound asks;
  /// every point holding the minimum is then evaluated.
  std::size_t argmin(std::size_t stride);
  /// The grid's largest J (after argmin: from the points evaluated so far and what the bound asks).
  double max();
  /// The first index ≤ imin, and the last ≥ imin, with J ≤ lim (imin when none before or after it).
  std::size_t first_at_or_below(double lim, std::size_t imin);
  std::size_t last_at_or_below(double lim, std::size_t imin);
  /// J at grid point g.
  double eval(std::size_t g);
  /// Whether a point strictly between a and b has J ≤ lim, evaluating from the left until the first.
  bool refine_first(std::size_t a, std::size_t b, double lim);
  /// The evaluated points in [from, to], in order.
  std::vector<std::size_t> evaluated(std::size_t from, std::size_t to) const;
  const std::vector<double>& values() const { return j_; }

 private:
  double lower(std::size_t a, std::size_t b);
  double upper(std::size_t a, std::size_t b);
  void refine(std::size_t a, std::size_t b, double& best, bool largest);
  bool refine_last(std::size_t a, std::size_t b, double lim);
  std::size_t first_below(std::size_t a, double lim) const;
  std::size_t last_below(std::size_t b, double lim) const;
  AxisGrid& grid_;
  std::vector<double> j_;
};

/// J at the points the rule reads, every row once, for one evaluation of an axis (a sweep's): read at
/// every 128th point first, the stretches between bisected where their bound allows, since every point
/// costs the rows' angles. The same values as AxisGrid::j's. `evaluated`, when given, receives the
/// number of grid points evaluated.
std::vector<double> axis_grid_j(const AngleAxis& ax, const std::vector<double>& grid, double knee_fraction, double knee_min_drop,
                                std::size_t* evaluated = nullptr);

}  // namespace fuselab
