#include "learning/online_learner.h"

#include <cassert>
#include <utility>

namespace fuselab {

OnlineLearner::OnlineLearner(std::vector<std::string> names, const LearnerConfig& cfg)
    : names_(std::move(names)), cfg_(cfg) {
  cfg_.validate();
}

void OnlineLearner::add(Record record) {
  assert(record.vectors_R.size() == names_.size());
  if (names_.size() == 2) {
    last_ = pair_weight(record, cfg_);
    acc_.add(last_);
  }
  records_.push_back(std::move(record));
  lsq_optimum_.reset();
}

std::optional<double> OnlineLearner::paper_estimate() const {
  if (names_.size() != 2 || acc_.used == 0) return std::nullopt;
  return acc_.mean();
}

LearnResult OnlineLearner::finish(Method method) const { return learn(method, names_, records_, cfg_, &lsq_optimum_); }

}  // namespace fuselab
