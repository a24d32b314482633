#include "learning/learner_config.h"

#include <cmath>

#include "core/error.h"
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
  }
  return "?";
}

Method parse_method(const std::string& name, const std::string& flag) {
  if (name == "paper") return Method::kPaper;
  if (name == "median") return Method::kMedian;
  if (name == "lsq") return Method::kLsq;
  throw InputError(flag, 0, "unknown method '" + name + "' (known: paper, median, lsq)");
}

LearnerConfig LearnerConfig::from_yaml(const YAML::Node& node, const std::string& file, const std::string& where) {
  LearnerConfig c;
  YamlMap m(node, file, where);
  get_opt(m, "outlier_bound", c.outlier_bound, 0.0, 1e300);
  get_opt(m, "parallel_tolerance", c.parallel_tolerance, 0.0, 1.0);
  get_opt(m, "lsq_bound", c.lsq_bound, 0.0, 1e12);
  get_opt(m, "lsq_random_starts", c.lsq_random_starts, 0, 10000);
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
  if (bootstrap_resamples < 0) throw InputError(file, line, "bootstrap_resamples must be ≥ 0");
}

}  // namespace fuselab
