#pragma once
/// \file Helpers shared by the learners' sources (not part of the public API).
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
/// Sample standard deviation (n − 1); NaN for an empty list, 0 for one value.
double standard_deviation(const std::vector<double>& v);

}  // namespace fuselab
