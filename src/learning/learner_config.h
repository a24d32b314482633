#pragma once
/// \file Settings shared by the learners, and the learning methods by name.
#include <cstdint>
#include <string>

#include <yaml-cpp/yaml.h>

namespace fuselab {

/// The learning methods: the paper's pairwise mean, its median, and least squares over N behaviors.
enum class Method { kPaper, kMedian, kLsq };

/// "paper", "median" or "lsq".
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
  /// Bootstrap resamples over records for the spread of every method (0: no spread).
  int bootstrap_resamples = 200;
  /// Seed of the bootstrap and of the random starts.
  std::uint64_t seed = 1;

  /// Reads outlier_bound, parallel_tolerance, lsq_bound, lsq_random_starts, bootstrap_resamples,
  /// seed (strict: unknown keys are errors).
  static LearnerConfig from_yaml(const YAML::Node& node, const std::string& file, const std::string& where = "learning");
  /// Throws InputError(file, line, ...) naming the bad field.
  void validate(const std::string& file = "", int line = 0) const;
};

}  // namespace fuselab
