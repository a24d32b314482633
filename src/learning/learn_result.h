#pragma once
/// \file What a learner reports: weights (the reference's is 1), their spread, how many records it
/// used and why it dropped the others; the `learn --json` shape of docs/formats.md; and learn(), which runs
/// one method.
#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "learning/learner_config.h"
#include "learning/record.h"

namespace fuselab {

/// Why a record did not count.
/// A learner that kept no record of the recording (every one dropped): what() is "learning (METHOD):
/// DETAIL", detail() the DETAIL alone ("no usable record among N (dropped: …)"). A RunError in a run;
/// `fuselab learn` reports it as bad input, the recording being what gives no estimate.
class NoUsableRecord : public RunError {
 public:
  NoUsableRecord(const std::string& method, const std::string& detail)
      : RunError("learning (" + method + "): " + detail), method_(method), detail_(detail) {}
  const std::string& method() const { return method_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string method_, detail_;
};

enum class DropReason {
  kNone = 0,       ///< used
  kAngleUnknown,   ///< θ unknown: the command was a turn in place or a stop
  kParallel,       ///< paper: v₂ is zero or parallel to d, the rays never meet
  kNonPositive,    ///< paper: w ≤ 0, the ray from v₁'s tip along v₂ never meets d's ray
  kBackward,       ///< paper: the rays meet behind the robot, v₁ + w·v₂ points backward along d
  kOutlier,        ///< paper: w above the outlier bound
  kNoInformation,  ///< lsq: every non-reference vector is zero, f does not depend on the weights
  kReversing,      ///< lsq, knee: the command drives backwards (v < 0), docs/learning.md "Reversing commands"
  kCount
};
inline constexpr std::size_t kDropReasonCount = static_cast<std::size_t>(DropReason::kCount);
/// "used", "angle_unknown", "parallel", "non_positive", "backward", "outlier", "no_information",
/// "reversing".
const char* drop_reason_name(DropReason r);

/// One record's fate.
struct RecordOutcome {
  double t_s = 0.0;  ///< the record's time (unit: s)
  /// paper/median: this record's weight w; lsq: its angle residual at the optimum (unit: rad);
  /// NaN when dropped.
  double value = 0.0;
  DropReason reason = DropReason::kNone;
};

/// How the knee method set one free weight (docs/learning.md).
struct KneeWeight {
  /// kKnee: J along this weight's axis falls to a plateau, the weight is knee_margin × the knee;
  /// kArgmin: J has a proper minimum (J(bound) − J_min ≥ knee_kappa · drop), the weight is that minimum;
  /// kShallow: a proper minimum whose drop is under knee_shallow_drop · J(0), which the records place
  /// only loosely: the weight is the knee's, knee_margin × the knee, but never past the minimum.
  enum class Rule { kKnee, kArgmin, kShallow } rule = Rule::kKnee;
  double j0 = 0.0;       ///< J at this weight 0, the others held (unit: rad²)
  double j_min = 0.0;    ///< the grid's smallest J along the axis (unit: rad²)
  double j_bound = 0.0;  ///< J at lsq_bound (unit: rad²)
  double lim = 0.0;      ///< J_min + knee_fraction · (J0 − J_min) (unit: rad²)
  double w_raw = 0.0;    ///< the knee (kKnee) or the minimum (kArgmin, kShallow), before the margin
  double w_knee = 0.0;   ///< the knee: where J first falls to lim from weight 0 (every rule)
};
/// "knee", "argmin" or "shallow".
const char* knee_rule_name(KneeWeight::Rule r);

/// A weight "reaches" the search bound when it is at or within this share of lsq_bound (docs/learning.md
/// "At the bound") (unit: fraction).
inline constexpr double kAtBoundShare = 0.01;
/// w ≥ (1 − kAtBoundShare) · lsq_bound (false for NaN).
bool reaches_bound(double w, const LearnerConfig& cfg);

/// What the demonstration tells about one weight (docs/learning.md "What each weight is known to"):
/// J along the weight's axis, every other weight held at its learned value, on the identifiability grid.
struct WeightIdentifiability {
  double lo = 0.0, hi = 0.0;  ///< the interval: smallest and largest weight with J ≤ J_min + knee_fraction · drop
  double drop = 0.0;          ///< max J − min J along the axis (unit: rad²)
  bool weak = false;          ///< drop < kWeakDrop_rad2 (learning/identifiability.h)
};

/// lsq's full-data optimum: the weights and J there (learn_lsq, learn_knee); J is +infinity until one
/// is found.
struct LsqOptimum {
  std::vector<double> weights;
  double objective = std::numeric_limits<double>::infinity();
};

/// The result of one learning method on one set of records.
struct LearnResult {
  Method method = Method::kPaper;
  std::vector<std::string> names;  ///< behaviors, the first is the reference
  std::vector<double> weights;     ///< one per name; weights[0] = 1
  /// Standard deviation of each weight over the bootstrap resamples (0 for the reference; NaN when
  /// bootstrap_resamples is 0).
  std::vector<double> spread;
  int bootstrap_resamples = 0;
  std::size_t used_records = 0;
  std::size_t dropped_records = 0;
  std::array<std::size_t, kDropReasonCount> dropped_by_reason{};  ///< index by DropReason
  std::optional<double> objective;  ///< lsq: J = Σ residual² at the optimum (unit: rad²)
  std::vector<RecordOutcome> per_record;  ///< one per input record, in order
  /// false when the records say nothing about a weight (knee: J flat along its axis): the weights
  /// of the free behaviors are then NaN and `no_estimate` says why.
  bool estimated = true;
  std::string no_estimate;
  /// knee: how each weight was set (index by behavior; the reference's entry is unused), the margin
  /// applied and the sweeps taken.
  std::vector<KneeWeight> knee;
  double knee_margin = 1.0;
  int knee_sweeps = 0;
  /// Behaviors whose weight reached the search bound (reaches_bound), in behavior order. lsq, paper and
  /// median keep the number; knee's weight is then NaN (no estimate for it, learn() applies the rule).
  std::vector<std::string> at_bound;
  /// Per behavior (the reference's entry unused), filled by identify() (learning/identifiability.h);
  /// empty when not computed, nullopt for a weight whose axis is not defined (another weight is NaN).
  std::vector<std::optional<WeightIdentifiability>> identifiability;
};

/// Runs `method` on `records` (each with names.size() vectors). paper and median need exactly two
/// behaviors (InputError("--behaviors", 0, ...) otherwise). Throws RunError when no record is usable
/// (paper, median, lsq); knee then returns estimated = false. Every weight that reaches the bound is
/// listed in at_bound; for knee it becomes NaN (its spread too), estimated = false and no_estimate says
/// which weight would have reached the bound.
/// `shared`: lsq's optimum for these records and this config, kept across calls (learn_lsq).
LearnResult learn(Method method, const std::vector<std::string>& names, const std::vector<Record>& records,
                  const LearnerConfig& cfg = {}, std::optional<LsqOptimum>* shared = nullptr);
/// The same with the default method, kDefaultMethod.
LearnResult learn(const std::vector<std::string>& names, const std::vector<Record>& records, const LearnerConfig& cfg = {});

/// `learn --json`: {"method", "reference", "weights": {name: w}, "used_records", "dropped_records",
/// "dropped_by_reason": {reason: n}, "spread": {name: sd}, "spread_kind": "bootstrap_sd",
/// "bootstrap_resamples", "objective" (lsq), for knee "estimated", "no_estimate" and "knee": {"margin",
/// "fraction", "sweeps", "weights": {name: {"rule", "J0", "Jmin", "J_bound", "lim", "w_knee"}}}, "at_bound": [name],
/// when computed "identifiability": {name: {"interval": [lo, hi], "drop", "weak"} or null}, and with `per_record` "per_record": [{"t_s",
/// "weight" (paper/median) or "residual_rad" (lsq), "dropped": reason or null}]}. NaN becomes null.
nlohmann::json learn_json(const LearnResult& result, bool per_record = false);

}  // namespace fuselab
