#include "learning/learner_config.h"

#include <cmath>

#include "core/error.h"
#include "core/format.h"
#include "core/yaml.h"

namespace fuselab {
namespace {

// YamlMap::get() on an absent key reports "expected a single value" in this build (core's node()
// returns a defined null); read optional keys only when present.
template <typename T, typename... Range>
void get_opt(YamlMap& m, const std::string& key, T& out, Range... range) {
  if (m.has(key)) m.get(key, out, range...);
  else (void)m.node(key);
}

}  // namespace

const char* method_name(Method m) {
  switch (m) {
    case Method::kPaper: return "paper";
    case Method::kMedian: return "median";
    case Method::kLsq: return "lsq";
    case Method::kKnee: return "knee";
  }
  return "?";
}

Method parse_method(const std::string& name, const std::string& flag) {
  if (name == "paper") return Method::kPaper;
  if (name == "median") return Method::kMedian;
  if (name == "lsq") return Method::kLsq;
  if (name == "knee") return Method::kKnee;
  throw InputError(flag, 0, "unknown method '" + name + "' (known: paper, median, lsq, knee)");
}

LearnerConfig LearnerConfig::from_yaml(const YAML::Node& node, const std::string& file, const std::string& where) {
  LearnerConfig c;
  YamlMap m(node, file, where);
  get_opt(m, "outlier_bound", c.outlier_bound, 0.0, 1e300);
  get_opt(m, "parallel_tolerance", c.parallel_tolerance, 0.0, 1.0);
  get_opt(m, "lsq_bound", c.lsq_bound, 0.0, 1e12);
  get_opt(m, "lsq_random_starts", c.lsq_random_starts, 0, 10000);
  get_opt(m, "knee_grid_min", c.knee_grid_min, 0.0, 1e12);
  if (!(c.knee_grid_min > 0.0)) throw m.error("knee_grid_min", "must be > 0");
  get_opt(m, "knee_grid_steps", c.knee_grid_steps, 10, 100000);
  get_opt(m, "knee_fraction", c.knee_fraction, 0.0, 1.0);
  if (!(c.knee_fraction > 0.0 && c.knee_fraction < 1.0)) throw m.error("knee_fraction", "must be in (0, 1), got " + format_double(c.knee_fraction));
  get_opt(m, "knee_min_drop", c.knee_min_drop, 0.0, 1e12);
  get_opt(m, "knee_tolerance", c.knee_tolerance, 0.0, 0.1);
  if (!(c.knee_tolerance > 0.0)) throw m.error("knee_tolerance", "must be > 0");
  get_opt(m, "knee_margin", c.knee_margin, 1.0, 1e6);
  get_opt(m, "knee_kappa", c.knee_kappa, 0.0, 1e6);
  get_opt(m, "knee_shallow_drop", c.knee_shallow_drop, 0.0, 1.0);
  get_opt(m, "knee_max_sweeps", c.knee_max_sweeps, 1, 10000);
  get_opt(m, "bootstrap_resamples", c.bootstrap_resamples, 0, 1000000);
  unsigned long long seed = c.seed;
  m.get("seed", seed);
  c.seed = seed;
  m.finish();
  c.validate(file, m.line());
  return c;
}

void LearnerConfig::validate(const std::string& file, int line) const {
  if (!(outlier_bound > 0.0)) throw InputError(file, line, "outlier_bound must be > 0");
  if (!(parallel_tolerance >= 0.0) || !std::isfinite(parallel_tolerance))
    throw InputError(file, line, "parallel_tolerance must be ≥ 0");
  if (!(lsq_bound > 0.0) || !std::isfinite(lsq_bound)) throw InputError(file, line, "lsq_bound must be > 0");
  if (lsq_random_starts < 0) throw InputError(file, line, "lsq_random_starts must be ≥ 0");
  if (!(knee_grid_min > 0.0) || !(knee_grid_min < lsq_bound))
    throw InputError(file, line, "knee_grid_min must be in (0, lsq_bound)");
  if (knee_grid_steps < 10 || knee_grid_steps > 100000) throw InputError(file, line, "knee_grid_steps must be in [10, 100000]");
  if (!(knee_fraction > 0.0 && knee_fraction < 1.0)) throw InputError(file, line, "knee_fraction must be in (0, 1)");
  if (!(knee_min_drop >= 0.0) || !std::isfinite(knee_min_drop)) throw InputError(file, line, "knee_min_drop must be ≥ 0 (rad²)");
  if (!(knee_tolerance > 0.0 && knee_tolerance <= 0.1)) throw InputError(file, line, "knee_tolerance must be in (0, 0.1]");
  if (!(knee_margin >= 1.0) || !std::isfinite(knee_margin)) throw InputError(file, line, "knee_margin must be ≥ 1");
  if (!(knee_kappa >= 0.0) || !std::isfinite(knee_kappa)) throw InputError(file, line, "knee_kappa must be ≥ 0");
  if (!(knee_shallow_drop >= 0.0 && knee_shallow_drop <= 1.0)) throw InputError(file, line, "knee_shallow_drop must be in [0, 1]");
  if (knee_max_sweeps < 1) throw InputError(file, line, "knee_max_sweeps must be ≥ 1");
  if (bootstrap_resamples < 0) throw InputError(file, line, "bootstrap_resamples must be ≥ 0");
}

}  // namespace fuselab
