#pragma once
/// \file The paper's pairwise learner (§4). For a record with behavior vectors v₁ (reference, weight
/// 1) and v₂ and the teacher's direction d = (cos θ, sin θ), the ray from v₁'s tip along v₂ meets the
/// ray along d where v₁ + w·v₂ ∥ d, i.e. w = −(d × v₁)/(d × v₂). Records whose rays never meet (v₂ zero
/// or parallel to d, w ≤ 0, meeting behind the robot), whose w exceeds the outlier bound, or whose θ
/// is unknown are dropped; the estimate is the mean (paper) or the median of the rest.
#include <array>
#include <vector>

#include "learning/learn_result.h"

namespace fuselab {

/// The paper's weight for one record with exactly two vectors, or why it is dropped.
RecordOutcome pair_weight(const Record& record, const LearnerConfig& cfg);

/// Running sum of the kept weights, in record order: the offline mean and the online estimate both
/// use it, so they agree bit for bit.
struct PairAccumulator {
  double sum = 0.0;            ///< Σ w over used records, added in order
  std::size_t used = 0;        ///< records used
  std::array<std::size_t, kDropReasonCount> dropped{};  ///< by reason
  /// Counts the outcome, adding its weight when used.
  void add(const RecordOutcome& o);
  /// sum / used; NaN when nothing was used.
  double mean() const;
};

/// The paper's method: the mean of the kept per-record weights. names.size() must be 2.
LearnResult learn_paper(const std::vector<std::string>& names, const std::vector<Record>& records,
                        const LearnerConfig& cfg = {});
/// The same records and drops, the median of the kept weights (mean of the middle two when even).
LearnResult learn_median(const std::vector<std::string>& names, const std::vector<Record>& records,
                         const LearnerConfig& cfg = {});

/// Median of a list (copied and sorted); NaN when empty.
double median_of(std::vector<double> values);

}  // namespace fuselab
