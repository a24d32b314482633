#pragma once
/// \file Small statistics shared by the reports and the benchmarks.
#include <utility>
#include <vector>

namespace fuselab {

/// The Wilson score interval of a binomial proportion: `successes` of `n` trials, at the normal
/// quantile z (1.959963984540054 for 95 %). {0, 1} for n = 0 (nothing is known). Unlike the normal
/// approximation it stays inside [0, 1] and is not empty at 0 or n successes (E. B. Wilson, JASA
/// 22 (1927) 209–212).
std::pair<double, double> wilson_interval(int successes, int n, double z = 1.959963984540054);

/// The median of `v`: its middle value, or the mean of the two middle values when it has an even
/// number of them; 0 for an empty list.
double median(std::vector<double> v);

}  // namespace fuselab
