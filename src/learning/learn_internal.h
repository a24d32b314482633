#pragma once
/// \file Helpers shared by the learners' sources (not part of the public API).
#include <cmath>
#include <string>
#include <vector>

#include "learning/learn_result.h"

namespace fuselab {

/// Throws InputError("--behaviors", 0, ...) when the method cannot take this many behaviors, and
/// RunError when a record does not carry one vector per behavior.
void check_records(Method method, const std::vector<std::string>& names, const std::vector<Record>& records);
/// A result with method, names, resample count filled in.
LearnResult start_result(Method method, const std::vector<std::string>& names, const LearnerConfig& cfg);
/// Throws RunError naming the drop counts when no record was used.
void require_used(const LearnResult& res);
/// The records that carry information about the weights' angle, reduced to projections on the
/// teacher's direction d: a[k] = d × v_k, b[k] = d · v_k, so that d × f = Σ w_k a[k] and
/// d · f = Σ w_k b[k] for the fused f = Σ w_k v_k. Rows are in record order.
struct AngleProblem {
  std::size_t n = 0;                ///< behaviors (w[0] = 1 is the reference)
  std::vector<double> a, b;         ///< row-major, rows × n
  std::vector<std::size_t> source;  ///< index of each row's record
  std::size_t rows() const { return source.size(); }
};
/// Why a record's command gives lsq and the knee no direction: angle_unknown (θ unknown) or reversing
/// (it drives backwards, v < 0: docs/learning.md, "Reversing commands"); kNone when it gives one.
DropReason command_drop(const Record& r);
/// lsq's rows (also the knee's): records whose command gives no direction are dropped for its reason
/// (command_drop), records whose fused angle cannot depend on the weights (every non-reference vector
/// zero, or the reference zero and only one other non-zero) as no_information. Fills res.per_record
/// (t_s, value NaN, reason), dropped_by_reason, used_records and dropped_records.
AngleProblem angle_rows(const std::vector<Record>& records, std::size_t n, LearnResult& res);
/// J along one free weight k of an AngleProblem, the others held: row t's fused vector, projected on
/// its direction d, is (c0[t] + x·ak[t], s0[t] + x·bk[t]) (d × f, d · f). The knee's and the
/// identifiability's J.
struct AngleAxis {
  std::vector<double> c0, s0, ak, bk;
  std::size_t rows() const { return ak.size(); }
  /// Row t's squared angle at weight x (0 where the fused vector is zero) (unit: rad²).
  double e2(std::size_t t, double x) const {
    const double c = c0[t] + x * ak[t], s = s0[t] + x * bk[t];
    if (c == 0.0 && s == 0.0) return 0.0;
    const double e = std::atan2(c, s);
    return e * e;
  }
  /// J at weight x, summed in row (record) order (unit: rad²).
  double j(double x) const {
    double sum = 0.0;
    for (std::size_t t = 0; t < rows(); ++t) sum += e2(t, x);
    return sum;
  }
};
/// The axis of weight k through `w` (w[k] itself unused).
AngleAxis angle_axis(const AngleProblem& p, const std::vector<double>& w, std::size_t k);
/// Golden-section search for a minimum of J along `ax` in [lo, hi] (to 1e-12 of 1 + hi); the weight.
double golden_min(const AngleAxis& ax, double lo, double hi);
/// Sample standard deviation (n − 1); NaN for an empty list, 0 for one value.
double standard_deviation(const std::vector<double>& v);

}  // namespace fuselab
