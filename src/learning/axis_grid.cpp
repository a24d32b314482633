#include "learning/axis_grid.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/angles.h"

namespace fuselab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// One grid point in kStride is evaluated first.
constexpr std::size_t kStride = 16;

// The bound leaves room for rounding: the rows' squared angles are computed, not exact, and a few ulps
// of each cannot close a gap of 1e-9 of the threshold (plus 1e-12 rad² when it is 0).
bool above(double lb, double threshold) { return lb > threshold + 1e-9 * threshold + 1e-12; }

// ... and the upper bound's room the other way
bool below(double ub, double threshold) { return ub < threshold - 1e-9 * threshold - 1e-12; }

// Row t's lower bound of its squared angle strictly between two grid points with angles u and v.
double row_bound(double u, double v) { return ((u > 0.0 && v > 0.0) || (u < 0.0 && v < 0.0)) ? std::min(u * u, v * v) : 0.0; }

// Its upper bound: the angle sweeps less than π along the axis, so between ends of one sign it stays
// between them, and between ends of opposite signs it passes 0 when |u| + |v| < π (otherwise, or
// close to it, it may pass ±π)
double row_upper(double u, double v) {
  const bool through_zero = (u > 0.0 && v > 0.0) || (u < 0.0 && v < 0.0) || std::abs(u) + std::abs(v) < kPi - 1e-6;
  return through_zero ? std::max(u * u, v * v) : kPi * kPi;
}

// Every stride-th index of a grid of `points`, and its last
std::vector<std::size_t> coarse_points(std::size_t points, std::size_t stride) {
  std::vector<std::size_t> c;
  for (std::size_t g = 0; g + 1 < points; g += stride) c.push_back(g);
  c.push_back(points - 1);
  return c;
}

// The rows whose weight is not 0, in order: a row of weight 0 adds +0 to every sum (its terms are
// finite and the sums start at +0), so leaving it out keeps the bits. A bootstrap resample leaves out
// about 37 % of the rows (e⁻¹).
std::vector<std::size_t> weighted_rows(const std::vector<double>& weight) {
  std::vector<std::size_t> rows;
  for (std::size_t t = 0; t < weight.size(); ++t)
    if (weight[t] != 0.0) rows.push_back(t);
  return rows;
}

// out[c] = Σₜ weight[t] · table[t][c] over `rows`, in order (each column its own sum)
void column_sums(const std::vector<double>& table, std::size_t cols, const std::vector<double>& weight,
                 const std::vector<std::size_t>& rows, std::vector<double>& out) {
  out.assign(cols, 0.0);
  for (std::size_t t : rows) {
    const double w = weight[t];
    const double* row = &table[t * cols];
    for (std::size_t c = 0; c < cols; ++c) out[c] += w * row[c];
  }
}

}  // namespace

bool knee_reading(const std::vector<double>& jg, double knee_fraction, double knee_min_drop, std::size_t& imin, double& lim) {
  imin = 0;
  for (std::size_t g = 1; g < jg.size(); ++g)
    if (jg[g] < jg[imin]) imin = g;
  const double drop = jg[0] - jg[imin];
  lim = jg[imin] + knee_fraction * drop;
  return drop > 0.0 && !(drop < knee_min_drop);
}

AxisGrid::AxisGrid(const AngleAxis& ax, const std::vector<double>& grid) : ax_(ax), grid_(grid), angle_(grid.size()) {}

// The coarse points' squared angles and the bounds between them, at the first j()
void AxisGrid::prepare() {
  if (!coarse_.empty()) return;
  coarse_ = coarse_points(grid_.size(), kStride);
  const std::size_t nc = coarse_.size(), rows = ax_.rows();
  coarse_e2_.resize(rows * nc);
  bound_.resize(rows * (nc - 1));
  for (std::size_t c = 0; c < nc; ++c) {
    const std::vector<double>& e = angles(coarse_[c]);
    for (std::size_t t = 0; t < rows; ++t) coarse_e2_[t * nc + c] = e[t] * e[t];
  }
  for (std::size_t c = 0; c + 1 < nc; ++c) {
    const std::vector<double>& ea = angles(coarse_[c]);
    const std::vector<double>& eb = angles(coarse_[c + 1]);
    for (std::size_t t = 0; t < rows; ++t) bound_[t * (nc - 1) + c] = row_bound(ea[t], eb[t]);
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

// Every grid point strictly between a and b (at most kStride − 1 of them), summed together: one chain
// per point, the chains in registers.
void AxisGrid::evaluate_between(std::size_t a, std::size_t b, const std::vector<double>& weight, const std::vector<std::size_t>& rows,
                                std::vector<double>& jg) {
  constexpr std::size_t kMax = kStride - 1;
  if (b - a <= 1) return;
  const std::size_t points = b - a - 1;
  const double* e[kMax];  // a shorter stretch repeats its last point in the spare chains
  for (std::size_t i = 0; i < kMax; ++i) e[i] = angles(a + 1 + std::min(i, points - 1)).data();
  double sum[kMax] = {};
  for (std::size_t t : rows) {
    const double w = weight[t];
    for (std::size_t i = 0; i < kMax; ++i) sum[i] += w * (e[i][t] * e[i][t]);
  }
  for (std::size_t i = 0; i < points; ++i) jg[a + 1 + i] = sum[i];
}

std::vector<double> AxisGrid::j(const std::vector<double>& weight, double knee_fraction, double knee_min_drop, bool interpolate) {
  prepare();
  const std::size_t nc = coarse_.size();
  std::vector<double> jg(grid_.size(), kInf), jc, lb;
  const std::vector<std::size_t> rows = weighted_rows(weight);
  column_sums(coarse_e2_, nc, weight, rows, jc);
  column_sums(bound_, nc - 1, weight, rows, lb);
  for (std::size_t c = 0; c < nc; ++c) jg[coarse_[c]] = jc[c];
  std::vector<bool> done(nc - 1, false);
  const auto whole = [&](std::size_t c) {
    if (!done[c]) evaluate_between(coarse_[c], coarse_[c + 1], weight, rows, jg);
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
  std::size_t imin;
  double lim;
  if (!knee_reading(jg, knee_fraction, knee_min_drop, imin, lim)) return jg;
  // the first point with J ≤ lim, from the left: an interval is evaluated whole unless its bound is
  // above lim
  for (std::size_t c = 0; c + 1 < nc && coarse_[c] < imin; ++c) {
    if (coarse_[c] > 0 && jg[coarse_[c]] <= lim) break;
    if (above(lb[c], lim)) continue;
    whole(c);
    bool found = false;
    for (std::size_t g = coarse_[c] + 1; g < coarse_[c + 1] && !found; ++g) found = jg[g] <= lim;
    if (found) break;
  }
  if (interpolate) {  // the point before the crossing, which the bootstrap interpolates from
    std::size_t i = 1;
    while (jg[i] > lim) ++i;
    if (jg[i - 1] == kInf) whole(static_cast<std::size_t>(std::upper_bound(coarse_.begin(), coarse_.end(), i - 1) - coarse_.begin()) - 1);
  }
  return jg;
}

// One evaluation of an axis's J (a sweep's): every point evaluated costs the rows' angles, so the grid is
// read from every kOnceStride-th point and the stretches between are bisected where their bound allows.
constexpr std::size_t kOnceStride = 128;

SparseAxis::SparseAxis(AxisGrid& grid) : grid_(grid), j_(grid.grid().size(), kInf) {}

double SparseAxis::eval(std::size_t g) {
  if (j_[g] != kInf) return j_[g];
  const std::vector<double>& e = grid_.angles(g);
  double sum = 0.0;
  for (std::size_t t = 0; t < e.size(); ++t) sum += e[t] * e[t];  // AngleAxis::j's sum
  return j_[g] = sum;
}

namespace {
// Σₜ row(u_t, v_t) over the rows' angles at two grid points
template <class Row>
double rows_sum(const std::vector<double>& u, const std::vector<double>& v, Row row) {
  double sum = 0.0;
  for (std::size_t t = 0; t < u.size(); ++t) sum += row(u[t], v[t]);
  return sum;
}
}  // namespace

double SparseAxis::lower(std::size_t a, std::size_t b) { return rows_sum(grid_.angles(a), grid_.angles(b), row_bound); }

double SparseAxis::upper(std::size_t a, std::size_t b) { return rows_sum(grid_.angles(a), grid_.angles(b), row_upper); }

// [a, b]'s interior as the smallest (or, `largest`, the largest) value needs it: a half is left alone
// once its bound cannot beat `best`, which only improves, so what is left is left for good
void SparseAxis::refine(std::size_t a, std::size_t b, double& best, bool largest) {
  if (b - a <= 1 || (largest ? below(upper(a, b), best) : above(lower(a, b), best))) return;
  const std::size_t m = a + (b - a) / 2;
  best = largest ? std::max(best, eval(m)) : std::min(best, eval(m));
  refine(a, m, best, largest);
  refine(m, b, best, largest);
}

bool SparseAxis::refine_first(std::size_t a, std::size_t b, double lim) {
  if (b - a <= 1 || above(lower(a, b), lim)) return false;
  const std::size_t m = a + (b - a) / 2;
  const double jm = eval(m);  // the halves' bounds need its angles
  if (refine_first(a, m, lim)) return true;
  return jm <= lim || refine_first(m, b, lim);
}

bool SparseAxis::refine_last(std::size_t a, std::size_t b, double lim) {
  if (b - a <= 1 || above(lower(a, b), lim)) return false;
  const std::size_t m = a + (b - a) / 2;
  const double jm = eval(m);
  if (refine_last(m, b, lim)) return true;
  return jm <= lim || refine_last(a, m, lim);
}

std::vector<std::size_t> SparseAxis::evaluated(std::size_t from, std::size_t to) const {
  std::vector<std::size_t> known;
  for (std::size_t g = from; g <= to; ++g)
    if (j_[g] != kInf) known.push_back(g);
  return known;
}

std::size_t SparseAxis::argmin(std::size_t stride) {
  const std::vector<std::size_t> coarse = coarse_points(j_.size(), stride);
  double best = kInf;
  for (std::size_t g : coarse) best = std::min(best, eval(g));
  for (std::size_t i = 0; i + 1 < coarse.size(); ++i) refine(coarse[i], coarse[i + 1], best, false);
  std::size_t imin = 0;  // every point at the minimum is evaluated: the first of them
  for (std::size_t g = 1; g < j_.size(); ++g)
    if (j_[g] < j_[imin]) imin = g;
  return imin;
}

double SparseAxis::max() {
  const std::vector<std::size_t> known = evaluated(0, j_.size() - 1);
  double best = -kInf;
  for (std::size_t g : known) best = std::max(best, j_[g]);
  for (std::size_t i = 0; i + 1 < known.size(); ++i) refine(known[i], known[i + 1], best, true);
  return best;
}

std::size_t SparseAxis::first_at_or_below(double lim, std::size_t imin) {
  const std::vector<std::size_t> known = evaluated(0, imin);
  for (std::size_t i = 0; i + 1 < known.size(); ++i) {
    if (j_[known[i]] <= lim) return known[i];
    if (refine_first(known[i], known[i + 1], lim)) return first_below(known[i], lim);
  }
  return imin;
}

std::size_t SparseAxis::last_at_or_below(double lim, std::size_t imin) {
  const std::vector<std::size_t> known = evaluated(imin, j_.size() - 1);
  for (std::size_t i = known.size(); i-- > 1;) {
    if (j_[known[i]] <= lim) return known[i];
    if (refine_last(known[i - 1], known[i], lim)) return last_below(known[i], lim);
  }
  return imin;
}

// After a successful refine_first from `a`: the first evaluated point past a at or below lim
std::size_t SparseAxis::first_below(std::size_t a, double lim) const {
  std::size_t g = a + 1;
  while (!(j_[g] <= lim)) ++g;
  return g;
}

std::size_t SparseAxis::last_below(std::size_t b, double lim) const {
  std::size_t g = b - 1;
  while (!(j_[g] <= lim)) --g;
  return g;
}

std::vector<double> axis_grid_j(const AngleAxis& ax, const std::vector<double>& grid, double knee_fraction, double knee_min_drop,
                                std::size_t* evaluated) {
  AxisGrid angles(ax, grid);
  SparseAxis s(angles);
  s.argmin(kOnceStride);
  const std::vector<double>& jg = s.values();
  std::size_t imin;
  double lim;
  if (knee_reading(jg, knee_fraction, knee_min_drop, imin, lim)) {
    const std::vector<std::size_t> known = s.evaluated(0, imin);  // the evaluated points up to imin, in order
    for (std::size_t i = 0; i + 1 < known.size(); ++i) {
      if (known[i] > 0 && jg[known[i]] <= lim) break;
      if (s.refine_first(known[i], known[i + 1], lim)) break;
    }
  }
  if (evaluated) *evaluated = angles.computed();
  return s.values();
}

}  // namespace fuselab
