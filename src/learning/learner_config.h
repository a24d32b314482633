#pragma once
/// \file Settings shared by the learners, and the learning methods by name.
#include <cstdint>
#include <string>

#include <yaml-cpp/yaml.h>

namespace fuselab {

/// The learning methods: the paper's pairwise mean, its median, least squares over N behaviors, and
/// the knee of least squares' objective (N behaviors; docs/learning.md).
enum class Method { kPaper, kMedian, kLsq, kKnee };

/// The default method everywhere: every shipped scenario, an experiment that names none (and runs it
/// even when its `methods` lack it), `fuselab learn` without --method, and learn() without a method.
/// The knee: it validates best in every scenario (docs/learning.md, "The default method, and why").
inline constexpr Method kDefaultMethod = Method::kKnee;

/// "paper", "median", "lsq" or "knee".
const char* method_name(Method m);
/// Parses a method name; unknown names throw InputError(flag, 0, "unknown method 'x' (known: ...)").
Method parse_method(const std::string& name, const std::string& flag = "--method");

/// Settings of the learners.
struct LearnerConfig {
  /// Per-record weights above this are outliers and dropped (paper §4: "ratios in the thousands")
  /// (unit: dimensionless).
  double outlier_bound = 1000.0;
  /// |d × v₂| below this times |v₂| counts as parallel: the rays do not meet (unit: dimensionless).
  double parallel_tolerance = 1e-12;
  /// lsq: every non-reference weight is searched in [0, lsq_bound] (unit: dimensionless).
  double lsq_bound = 1000.0;
  /// lsq with two or more free weights: seeded random starts of Levenberg–Marquardt, in addition to
  /// the best points of a grid.
  int lsq_random_starts = 8;
  /// knee: J(w) is sampled at 0 and on a log-spaced grid from knee_grid_min to lsq_bound (unit:
  /// dimensionless).
  double knee_grid_min = 1e-3;
  /// knee: log-spaced steps of that grid (knee_grid_steps + 1 points besides 0).
  int knee_grid_steps = 1200;
  /// knee: the knee is the smallest weight where J has fallen to J_min + knee_fraction · (J(0) − J_min)
  /// (unit: fraction, in (0, 1)).
  double knee_fraction = 0.10;
  /// knee: a drop J(0) − J_min below this means J is flat, the recording says nothing about the weight,
  /// and there is no estimate (unit: rad²).
  double knee_min_drop = 1e-6;
  /// knee: the bisection between two grid points stops at hi − lo ≤ knee_tolerance · hi (unit: fraction).
  double knee_tolerance = 1e-9;
  /// knee: the learned weight is knee_margin × the knee (capped at lsq_bound). The default is
  /// measured: the largest ratio of the controller's closed-loop threshold to the knee of a
  /// demonstration through the same passage, 1.128 over six corridors and three gaps that no
  /// experiment judges (`fuselab calibrate`, docs/learning.md "The margin"), × a headroom of 1.1,
  /// rounded up to the hundredth (unit: dimensionless, ≥ 1).
  double knee_margin = 1.25;
  /// knee: a weight whose J has a proper minimum, J(bound) − J_min ≥ knee_kappa · (J(0) − J_min) along
  /// its own axis, takes that minimum (no margin) instead of the knee (unit: fraction, ≥ 0).
  double knee_kappa = 0.05;
  /// knee: a proper minimum whose drop J(0) − J_min is under knee_shallow_drop · J(0) is shallow: the
  /// records place it only loosely, and the weight is min(knee_margin × the knee, the minimum). The
  /// default is measured on six forks that no experiment judges (docs/learning.md, "Shallow minima"):
  /// every shallow axis there dropped by 0.2–18 % of J(0), every other by 85–99 %; 0.4 is near the
  /// geometric middle of that gap (unit: fraction, in [0, 1]).
  double knee_shallow_drop = 0.4;
  /// knee with two or more free weights: at most this many sweeps over the weights, each weight's rule
  /// applied along its own axis with the others held.
  int knee_max_sweeps = 50;
  /// Bootstrap resamples over records for the spread of every method (0: no spread).
  int bootstrap_resamples = 200;
  /// Seed of the bootstrap and of the random starts.
  std::uint64_t seed = 1;

  /// Reads outlier_bound, parallel_tolerance, lsq_bound, lsq_random_starts, the knee_* keys,
  /// bootstrap_resamples, seed (strict: unknown keys are errors).
  static LearnerConfig from_yaml(const YAML::Node& node, const std::string& file, const std::string& where = "learning");
  /// Throws InputError(file, line, ...) naming the bad field.
  void validate(const std::string& file = "", int line = 0) const;
};

}  // namespace fuselab
