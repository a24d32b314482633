#include "learning/pair_learner.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "core/rng.h"
#include "learning/learn_internal.h"

namespace fuselab {

RecordOutcome pair_weight(const Record& r, const LearnerConfig& cfg) {
  assert(r.vectors_R.size() == 2);
  RecordOutcome o;
  o.t_s = r.t_s;
  o.value = std::numeric_limits<double>::quiet_NaN();
  if (!r.cmd_angle_rad || !std::isfinite(*r.cmd_angle_rad)) {
    o.reason = DropReason::kAngleUnknown;
    return o;
  }
  const Vec2 d(std::cos(*r.cmd_angle_rad), std::sin(*r.cmd_angle_rad));
  const Vec2 v1 = r.vectors_R[0], v2 = r.vectors_R[1];
  const double d_x_v2 = cross(d, v2);
  const double n2 = v2.norm();
  if (!(n2 > 0.0) || !(std::abs(d_x_v2) >= cfg.parallel_tolerance * n2) || d_x_v2 == 0.0) {
    o.reason = DropReason::kParallel;
    return o;
  }
  // v1 + w·v2 ∥ d  ⇔  d × (v1 + w·v2) = 0
  const double w = -cross(d, v1) / d_x_v2;
  if (!(w > 0.0)) {
    o.reason = DropReason::kNonPositive;
    return o;
  }
  if (dot(v1 + v2 * w, d) < 0.0) {
    o.reason = DropReason::kBackward;
    return o;
  }
  if (!(w <= cfg.outlier_bound)) {
    o.reason = DropReason::kOutlier;
    return o;
  }
  o.value = w;
  return o;
}

void PairAccumulator::add(const RecordOutcome& o) {
  if (o.reason == DropReason::kNone) {
    sum += o.value;
    ++used;
  } else {
    ++dropped[static_cast<std::size_t>(o.reason)];
  }
}

double PairAccumulator::mean() const {
  return used > 0 ? sum / static_cast<double>(used) : std::numeric_limits<double>::quiet_NaN();
}

double median_of(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

namespace {

LearnResult learn_pair(Method method, const std::vector<std::string>& names, const std::vector<Record>& records,
                       const LearnerConfig& cfg) {
  check_records(method, names, records);
  LearnResult res = start_result(method, names, cfg);
  PairAccumulator acc;
  std::vector<double> kept;
  res.per_record.reserve(records.size());
  for (const Record& r : records) {
    const RecordOutcome o = pair_weight(r, cfg);
    acc.add(o);
    if (o.reason == DropReason::kNone) kept.push_back(o.value);
    res.per_record.push_back(o);
  }
  res.used_records = acc.used;
  res.dropped_by_reason = acc.dropped;
  res.dropped_records = records.size() - acc.used;
  require_used(res);
  const bool mean = method == Method::kPaper;
  res.weights = {1.0, mean ? acc.mean() : median_of(kept)};
  // bootstrap over the kept records' weights
  Rng rng(cfg.seed);
  std::vector<double> estimates, sample(kept.size());
  estimates.reserve(static_cast<std::size_t>(cfg.bootstrap_resamples));
  for (int b = 0; b < cfg.bootstrap_resamples; ++b) {
    for (double& s : sample) s = kept[rng.below(kept.size())];
    if (mean) {
      double sum = 0.0;
      for (double s : sample) sum += s;
      estimates.push_back(sum / static_cast<double>(sample.size()));
    } else {
      estimates.push_back(median_of(sample));
    }
  }
  res.spread = {0.0, standard_deviation(estimates)};
  return res;
}

}  // namespace

LearnResult learn_paper(const std::vector<std::string>& names, const std::vector<Record>& records,
                        const LearnerConfig& cfg) {
  return learn_pair(Method::kPaper, names, records, cfg);
}

LearnResult learn_median(const std::vector<std::string>& names, const std::vector<Record>& records,
                         const LearnerConfig& cfg) {
  return learn_pair(Method::kMedian, names, records, cfg);
}

}  // namespace fuselab
