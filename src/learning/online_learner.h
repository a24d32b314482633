#pragma once
/// \file The online learner: fed one record per control tick by the step loop (docs/architecture.md, phase 5).
/// The paper's estimate is kept as a running sum, added in record order exactly as the offline mean
/// adds, so it equals learn_paper() on the same records bit for bit; median and lsq are computed on
/// demand from the kept records, by the offline code itself.
#include <optional>
#include <string>
#include <vector>

#include "learning/learn_result.h"
#include "learning/pair_learner.h"

namespace fuselab {

/// Learns behavior weights from records as they arrive.
class OnlineLearner {
 public:
  /// \param names the behaviors, in the experiment's order (the first is the reference)
  explicit OnlineLearner(std::vector<std::string> names, const LearnerConfig& cfg = {});

  /// Takes one tick's record (one vector per behavior; an invariant). O(1) apart from keeping it
  /// (median and lsq need every record at the end): the record is moved in, so its vectors are the
  /// only allocation.
  void add(Record record);
  /// Records taken so far.
  std::size_t size() const { return records_.size(); }
  /// The paper's running estimate of the second behavior's weight; nullopt while no record was
  /// usable or when there are not exactly two behaviors.
  std::optional<double> paper_estimate() const;
  /// The last record's outcome under the paper's rule (kNone with its weight when it was used).
  const RecordOutcome& last_outcome() const { return last_; }
  /// Running counts of the paper's rule.
  const PairAccumulator& paper_counts() const { return acc_; }
  /// `method` on every record so far (same code as the offline learners; throws as learn() does).
  /// lsq's optimum is kept between calls until the next record (knee and lsq share it).
  LearnResult finish(Method method) const;
  const std::vector<Record>& records() const { return records_; }
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::vector<std::string> names_;
  LearnerConfig cfg_;
  std::vector<Record> records_;
  PairAccumulator acc_;
  RecordOutcome last_;
  mutable std::optional<LsqOptimum> lsq_optimum_;
};

}  // namespace fuselab
