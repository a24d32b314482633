#include "learning/learn_result.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/format.h"
#include "learning/identifiability.h"
#include "learning/knee_learner.h"
#include "learning/learn_internal.h"
#include "learning/lsq_learner.h"
#include "learning/pair_learner.h"

namespace fuselab {

const char* knee_rule_name(KneeWeight::Rule r) {
  switch (r) {
    case KneeWeight::Rule::kKnee: return "knee";
    case KneeWeight::Rule::kArgmin: return "argmin";
    case KneeWeight::Rule::kShallow: return "shallow";
  }
  return "knee";
}

bool reaches_bound(double w, const LearnerConfig& cfg) { return w >= (1.0 - kAtBoundShare) * cfg.lsq_bound; }

const char* drop_reason_name(DropReason r) {
  switch (r) {
    case DropReason::kNone: return "used";
    case DropReason::kAngleUnknown: return "angle_unknown";
    case DropReason::kParallel: return "parallel";
    case DropReason::kNonPositive: return "non_positive";
    case DropReason::kBackward: return "backward";
    case DropReason::kOutlier: return "outlier";
    case DropReason::kNoInformation: return "no_information";
    case DropReason::kReversing: return "reversing";
    case DropReason::kCount: break;
  }
  return "?";
}

void check_records(Method method, const std::vector<std::string>& names, const std::vector<Record>& records) {
  if ((method == Method::kPaper || method == Method::kMedian) && names.size() != 2)
    throw InputError("--behaviors", 0,
                     std::string("method ") + method_name(method) + " learns a pair: give exactly two behaviors, got " +
                         std::to_string(names.size()) + " (use --method knee or lsq for more)");
  if (names.size() < 2)
    throw InputError("--behaviors", 0, "give at least two behaviors (the first is the reference, weight 1)");
  for (std::size_t i = 0; i < records.size(); ++i)
    if (records[i].vectors_R.size() != names.size())
      throw RunError("learning record " + std::to_string(i) + " has " + std::to_string(records[i].vectors_R.size()) +
                     " behavior vectors, expected " + std::to_string(names.size()));
}

LearnResult start_result(Method method, const std::vector<std::string>& names, const LearnerConfig& cfg) {
  LearnResult r;
  r.method = method;
  r.names = names;
  r.bootstrap_resamples = cfg.bootstrap_resamples;
  return r;
}

void require_used(const LearnResult& res) {
  if (res.used_records > 0) return;
  std::string why;
  for (std::size_t k = 1; k < kDropReasonCount; ++k)
    if (res.dropped_by_reason[k] > 0)
      why += (why.empty() ? "" : ", ") + std::to_string(res.dropped_by_reason[k]) + " " +
             drop_reason_name(static_cast<DropReason>(k));
  throw NoUsableRecord(method_name(res.method), "no usable record among " + std::to_string(res.dropped_records) +
                                                   (why.empty() ? "" : " (dropped: " + why + ")"));
}

DropReason command_drop(const Record& r) {
  if (!r.cmd_angle_rad || !std::isfinite(*r.cmd_angle_rad)) return DropReason::kAngleUnknown;
  // A backing command's θ is flipped by π from what its ω says, and near v = 0 the stick's noise
  // decides that sign.
  if (r.cmd_v_mps < 0.0) return DropReason::kReversing;
  return DropReason::kNone;
}

AngleProblem angle_rows(const std::vector<Record>& records, std::size_t n, LearnResult& res) {
  AngleProblem p;
  p.n = n;
  res.per_record.resize(records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    const Record& r = records[i];
    RecordOutcome& o = res.per_record[i];
    o.t_s = r.t_s;
    o.value = std::numeric_limits<double>::quiet_NaN();
    if (const DropReason why = command_drop(r); why != DropReason::kNone) {
      o.reason = why;
      continue;
    }
    // The angle of f depends on the weights only if at least one non-reference vector is non-zero and,
    // when the reference vector is zero, at least two are (one alone only scales f: for w > 0 its
    // direction is the same whatever w is).
    std::size_t nonzero = 0;
    for (std::size_t k = 1; k < p.n; ++k) nonzero += (r.vectors_R[k].x != 0.0 || r.vectors_R[k].y != 0.0) ? 1 : 0;
    const bool ref_zero = r.vectors_R[0].x == 0.0 && r.vectors_R[0].y == 0.0;
    const bool depends = nonzero >= (ref_zero ? 2u : 1u);
    if (!depends) {
      o.reason = DropReason::kNoInformation;
      continue;
    }
    const Vec2 d(std::cos(*r.cmd_angle_rad), std::sin(*r.cmd_angle_rad));
    for (std::size_t k = 0; k < p.n; ++k) {
      p.a.push_back(cross(d, r.vectors_R[k]));
      p.b.push_back(dot(d, r.vectors_R[k]));
    }
    p.source.push_back(i);
  }
  for (const RecordOutcome& o : res.per_record)
    if (o.reason != DropReason::kNone) ++res.dropped_by_reason[static_cast<std::size_t>(o.reason)];
  res.used_records = p.rows();
  res.dropped_records = records.size() - p.rows();
  return p;
}

AngleAxis angle_axis(const AngleProblem& p, const std::vector<double>& w, std::size_t k) {
  AngleAxis a;
  const std::size_t m = p.rows();
  a.c0.resize(m);
  a.s0.resize(m);
  a.ak.resize(m);
  a.bk.resize(m);
  for (std::size_t t = 0; t < m; ++t) {
    double c = 0.0, s = 0.0;
    for (std::size_t j = 0; j < p.n; ++j) {
      if (j == k) continue;
      c += w[j] * p.a[t * p.n + j];
      s += w[j] * p.b[t * p.n + j];
    }
    a.c0[t] = c;
    a.s0[t] = s;
    a.ak[t] = p.a[t * p.n + k];
    a.bk[t] = p.b[t * p.n + k];
  }
  return a;
}

// Golden-section search for a minimum of J along the axis in [lo, hi].
double golden_min(const AngleAxis& ax, double lo, double hi) {
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
  double f1 = ax.j(x1), f2 = ax.j(x2);
  for (int i = 0; i < 200 && hi - lo > 1e-12 * (1.0 + hi); ++i) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - phi * (hi - lo);
      f1 = ax.j(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + phi * (hi - lo);
      f2 = ax.j(x2);
    }
  }
  return f1 <= f2 ? x1 : x2;
}

double standard_deviation(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  if (v.size() == 1) return 0.0;
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

namespace {

LearnResult run_method(Method method, const std::vector<std::string>& names, const std::vector<Record>& records,
                       const LearnerConfig& cfg, std::optional<LsqOptimum>* shared) {
  switch (method) {
    case Method::kPaper: return learn_paper(names, records, cfg);
    case Method::kMedian: return learn_median(names, records, cfg);
    case Method::kLsq: return learn_lsq(names, records, cfg, shared);
    case Method::kKnee: return learn_knee(names, records, cfg, shared);
  }
  throw RunError("unknown learning method");
}

// The bound rule (docs/learning.md "At the bound"): every weight at or within kAtBoundShare of the
// bound is listed; the knee gives no estimate for it.
void apply_bound_rule(LearnResult& r, const LearnerConfig& cfg) {
  std::string why;
  for (std::size_t k = 1; k < r.names.size() && k < r.weights.size(); ++k) {
    if (!reaches_bound(r.weights[k], cfg)) continue;
    r.at_bound.push_back(r.names[k]);
    if (r.method != Method::kKnee) continue;
    why += (why.empty() ? "" : "; ") + r.names[k] + "'s weight would reach the search bound (" + format_double(r.weights[k]) +
           ", lsq_bound " + format_double(cfg.lsq_bound) + "): the demonstration gives it no upper limit";
    r.weights[k] = std::numeric_limits<double>::quiet_NaN();
    if (k < r.spread.size()) r.spread[k] = std::numeric_limits<double>::quiet_NaN();
  }
  if (!why.empty()) {
    r.estimated = false;
    r.no_estimate = why;
  }
}

}  // namespace

LearnResult learn(Method method, const std::vector<std::string>& names, const std::vector<Record>& records,
                  const LearnerConfig& cfg, std::optional<LsqOptimum>* shared) {
  LearnResult r = run_method(method, names, records, cfg, shared);
  apply_bound_rule(r, cfg);
  return r;
}

LearnResult learn(const std::vector<std::string>& names, const std::vector<Record>& records, const LearnerConfig& cfg) {
  return learn(kDefaultMethod, names, records, cfg);
}

namespace {
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json learn_json(const LearnResult& r, bool per_record) {
  nlohmann::json j;
  j["method"] = method_name(r.method);
  j["reference"] = r.names.empty() ? "" : r.names[0];
  nlohmann::json weights = nlohmann::json::object(), spread = nlohmann::json::object();
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    weights[r.names[i]] = number_or_null(i < r.weights.size() ? r.weights[i] : std::nan(""));
    spread[r.names[i]] = number_or_null(i < r.spread.size() ? r.spread[i] : std::nan(""));
  }
  j["weights"] = weights;
  j["used_records"] = r.used_records;
  j["dropped_records"] = r.dropped_records;
  nlohmann::json by_reason = nlohmann::json::object();
  for (std::size_t k = 1; k < kDropReasonCount; ++k)
    by_reason[drop_reason_name(static_cast<DropReason>(k))] = r.dropped_by_reason[k];
  j["dropped_by_reason"] = by_reason;
  j["spread"] = spread;
  j["spread_kind"] = "bootstrap_sd";
  j["bootstrap_resamples"] = r.bootstrap_resamples;
  if (r.objective) j["objective"] = number_or_null(*r.objective);
  if (r.method == Method::kKnee) {
    j["estimated"] = r.estimated;
    j["no_estimate"] = r.estimated ? nlohmann::json(nullptr) : nlohmann::json(r.no_estimate);
    nlohmann::json k{{"margin", r.knee_margin}, {"sweeps", r.knee_sweeps}}, per = nlohmann::json::object();
    for (std::size_t i = 1; i < r.names.size() && i < r.knee.size(); ++i) {
      const KneeWeight& w = r.knee[i];
      per[r.names[i]] = {{"rule", knee_rule_name(w.rule)}, {"J0", number_or_null(w.j0)}, {"Jmin", number_or_null(w.j_min)},
                         {"J_bound", number_or_null(w.j_bound)}, {"lim", number_or_null(w.lim)},
                         {w.rule == KneeWeight::Rule::kKnee ? "w_knee" : "w_min", number_or_null(w.w_raw)}};
      if (w.rule == KneeWeight::Rule::kShallow) per[r.names[i]]["w_knee"] = number_or_null(w.w_knee);
    }
    k["weights"] = per;
    j["knee"] = k;
  }
  j["at_bound"] = r.at_bound;
  if (!r.identifiability.empty()) j["identifiability"] = identifiability_json(r);
  if (per_record) {
    nlohmann::json rows = nlohmann::json::array();
    const char* value_key = (r.method == Method::kLsq || r.method == Method::kKnee) ? "residual_rad" : "weight";
    for (const RecordOutcome& o : r.per_record) {
      nlohmann::json row;
      row["t_s"] = o.t_s;
      row[value_key] = number_or_null(o.value);
      row["dropped"] = o.reason == DropReason::kNone ? nlohmann::json(nullptr) : nlohmann::json(drop_reason_name(o.reason));
      rows.push_back(row);
    }
    j["per_record"] = rows;
  }
  return j;
}

}  // namespace fuselab
