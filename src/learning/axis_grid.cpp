#include "learning/axis_grid.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace fuselab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// One grid point in kStride is evaluated first.
constexpr std::size_t kStride = 16;

// The bound leaves room for rounding: the rows' squared angles are computed, not exact, and a few ulps
// of each cannot close a gap of 1e-9 of the threshold (plus 1e-12 rad² when it is 0).
bool above(double lb, double threshold) { return lb > threshold + 1e-9 * threshold + 1e-12; }

// out[c] = Σₜ weight[t] · table[t][c], rows in order (each column its own sum)
void column_sums(const std::vector<double>& table, std::size_t cols, const std::vector<double>& weight, std::vector<double>& out) {
  out.assign(cols, 0.0);
  for (std::size_t t = 0; t < weight.size(); ++t) {
    const double w = weight[t];
    const double* row = &table[t * cols];
    for (std::size_t c = 0; c < cols; ++c) out[c] += w * row[c];
  }
}

}  // namespace

AxisGrid::AxisGrid(const AngleAxis& ax, const std::vector<double>& grid) : ax_(ax), grid_(grid), angle_(grid.size()) {
  const std::size_t last = grid.size() - 1;
  for (std::size_t g = 0; g < last; g += kStride) coarse_.push_back(g);
  coarse_.push_back(last);
  const std::size_t nc = coarse_.size(), rows = ax.rows();
  coarse_e2_.resize(rows * nc);
  bound_.resize(rows * (nc - 1));
  for (std::size_t c = 0; c < nc; ++c) {
    const std::vector<double>& e = angles(coarse_[c]);
    for (std::size_t t = 0; t < rows; ++t) coarse_e2_[t * nc + c] = e[t] * e[t];
  }
  for (std::size_t c = 0; c + 1 < nc; ++c) {
    const std::vector<double>& ea = angles(coarse_[c]);
    const std::vector<double>& eb = angles(coarse_[c + 1]);
    for (std::size_t t = 0; t < rows; ++t) {
      const double u = ea[t], v = eb[t];
      bound_[t * (nc - 1) + c] = ((u > 0.0 && v > 0.0) || (u < 0.0 && v < 0.0)) ? std::min(u * u, v * v) : 0.0;
    }
  }
}

const std::vector<double>& AxisGrid::angles(std::size_t g) {
  std::vector<double>& e = angle_[g];
  if (!e.empty() || ax_.rows() == 0) return e;
  e.resize(ax_.rows());
  const double x = grid_[g];
  for (std::size_t t = 0; t < ax_.rows(); ++t) {
    // AngleAxis::e2's angle: its square is the table's entry
    const double c = ax_.c0[t] + x * ax_.ak[t], s = ax_.s0[t] + x * ax_.bk[t];
    e[t] = (c == 0.0 && s == 0.0) ? 0.0 : std::atan2(c, s);
  }
  ++computed_;
  return e;
}

// Every grid point strictly between a and b, summed together (one chain per point).
void AxisGrid::evaluate_between(std::size_t a, std::size_t b, const std::vector<double>& weight, std::vector<double>& jg) {
  if (b - a <= 1) return;
  std::vector<const double*> e;
  for (std::size_t g = a + 1; g < b; ++g) e.push_back(angles(g).data());
  std::vector<double> sum(e.size(), 0.0);
  for (std::size_t t = 0; t < weight.size(); ++t) {
    const double w = weight[t];
    for (std::size_t i = 0; i < e.size(); ++i) sum[i] += w * (e[i][t] * e[i][t]);
  }
  for (std::size_t i = 0; i < e.size(); ++i) jg[a + 1 + i] = sum[i];
}

std::vector<double> AxisGrid::j(const std::vector<double>& weight, double knee_fraction, double knee_min_drop, bool interpolate) {
  const std::size_t nc = coarse_.size();
  std::vector<double> jg(grid_.size(), kInf), jc, lb;
  column_sums(coarse_e2_, nc, weight, jc);
  column_sums(bound_, nc - 1, weight, lb);
  for (std::size_t c = 0; c < nc; ++c) jg[coarse_[c]] = jc[c];
  std::vector<bool> done(nc - 1, false);
  const auto whole = [&](std::size_t c) {
    if (!done[c]) evaluate_between(coarse_[c], coarse_[c + 1], weight, jg);
    done[c] = true;
  };
  // the minimum: intervals by rising bound, while the bound is not above the smallest J found
  double best = *std::min_element(jc.begin(), jc.end());
  std::vector<std::size_t> order(nc - 1);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return lb[x] < lb[y]; });
  for (std::size_t c : order) {
    if (above(lb[c], best)) break;
    whole(c);
    for (std::size_t g = coarse_[c] + 1; g < coarse_[c + 1]; ++g) best = std::min(best, jg[g]);
  }
  // the rule's own reading of the minimum and lim (knee_learner.cpp's axis_rule)
  std::size_t imin = 0;
  for (std::size_t g = 1; g < jg.size(); ++g)
    if (jg[g] < jg[imin]) imin = g;
  const double drop = jg[0] - jg[imin];
  if (!(drop > 0.0) || drop < knee_min_drop) return jg;
  const double lim = jg[imin] + knee_fraction * drop;
  // the first point with J ≤ lim, from the left: an interval is evaluated whole (its left end then
  // evaluated too, for the interpolation) unless its bound is above lim
  for (std::size_t c = 0; c + 1 < nc && coarse_[c] < imin; ++c) {
    if (coarse_[c] > 0 && jg[coarse_[c]] <= lim) break;
    if (above(lb[c], lim)) continue;
    whole(c);
    bool found = false;
    for (std::size_t g = coarse_[c] + 1; g < coarse_[c + 1] && !found; ++g) found = jg[g] <= lim;
    if (found) break;
  }
  if (interpolate) {
    std::size_t i = 1;
    while (jg[i] > lim) ++i;
    if (jg[i - 1] == kInf) whole(static_cast<std::size_t>(std::upper_bound(coarse_.begin(), coarse_.end(), i - 1) - coarse_.begin()) - 1);
  }
  return jg;
}

std::vector<double> axis_grid_j(const AngleAxis& ax, const std::vector<double>& grid, double knee_fraction, double knee_min_drop,
                                std::size_t* evaluated) {
  AxisGrid a(ax, grid);
  const std::vector<double> j = a.j(std::vector<double>(ax.rows(), 1.0), knee_fraction, knee_min_drop, false);
  if (evaluated) *evaluated = static_cast<std::size_t>(std::count_if(j.begin(), j.end(), [](double v) { return v != kInf; }));
  return j;
}

}  // namespace fuselab
