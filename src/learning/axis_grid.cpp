#include "learning/axis_grid.h"

#include <algorithm>
#include <cmath>

namespace fuselab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Coarse points first, one every kStride grid steps; the intervals between them are bisected where
// their bound does not rule them out.
constexpr std::size_t kStride = 16;

class SparseAxis {
 public:
  SparseAxis(const AngleAxis& ax, const std::vector<double>& grid)
      : ax_(ax), grid_(grid), j_(grid.size(), kInf), angle_(grid.size()) {}

  // J at grid point g, and every row's angle there (kept for the bounds); the sum as AngleAxis::j's
  double eval(std::size_t g) {
    if (j_[g] != kInf) return j_[g];
    std::vector<double>& e = angle_[g];
    e.resize(ax_.rows());
    const double x = grid_[g];
    double sum = 0.0;
    for (std::size_t t = 0; t < ax_.rows(); ++t) {
      const double c = ax_.c0[t] + x * ax_.ak[t], s = ax_.s0[t] + x * ax_.bk[t];
      e[t] = (c == 0.0 && s == 0.0) ? 0.0 : std::atan2(c, s);
      sum += e[t] * e[t];
    }
    ++evaluated_;
    return j_[g] = sum;
  }

  // A lower bound of J strictly between evaluated points a < b
  double bound(std::size_t a, std::size_t b) const {
    const std::vector<double>& ea = angle_[a];
    const std::vector<double>& eb = angle_[b];
    double lb = 0.0;
    for (std::size_t t = 0; t < ea.size(); ++t) {
      const double u = ea[t], v = eb[t];
      if ((u > 0.0 && v > 0.0) || (u < 0.0 && v < 0.0)) lb += std::min(u * u, v * v);
    }
    return lb;
  }

  // The bound leaves room for rounding: the rows' squared angles are computed, not exact, and a few
  // ulps of each cannot close a gap of 1e-9 of the threshold (plus 1e-12 rad² when it is 0).
  static bool above(double lb, double threshold) { return lb > threshold + 1e-9 * threshold + 1e-12; }

  // Evaluates what [a, b]'s interior needs for the minimum: bisected until the bound is above the
  // best value found so far (which only falls, so an interval left is left for good).
  void refine_min(std::size_t a, std::size_t b, double& best) {
    if (b - a <= 1 || above(bound(a, b), best)) return;
    const std::size_t m = a + (b - a) / 2;
    best = std::min(best, eval(m));
    refine_min(a, m, best);
    refine_min(m, b, best);
  }

  // Evaluates what [a, b]'s interior needs for the first index with J ≤ lim; true once one is found.
  bool refine_first(std::size_t a, std::size_t b, double lim) {
    if (b - a <= 1 || above(bound(a, b), lim)) return false;
    const std::size_t m = a + (b - a) / 2;
    const double jm = eval(m);  // the halves' bounds need its angles
    if (refine_first(a, m, lim)) return true;
    return jm <= lim || refine_first(m, b, lim);
  }

  const std::vector<double>& j() const { return j_; }
  std::size_t evaluated() const { return evaluated_; }

 private:
  const AngleAxis& ax_;
  const std::vector<double>& grid_;
  std::vector<double> j_;
  std::vector<std::vector<double>> angle_;
  std::size_t evaluated_ = 0;
};

}  // namespace

std::vector<double> axis_grid_j(const AngleAxis& ax, const std::vector<double>& grid, double knee_fraction, double knee_min_drop,
                                std::size_t* evaluated) {
  SparseAxis s(ax, grid);
  const std::size_t last = grid.size() - 1;
  std::vector<std::size_t> coarse;
  for (std::size_t g = 0; g < last; g += kStride) coarse.push_back(g);
  coarse.push_back(last);
  double best = kInf;
  for (std::size_t g : coarse) best = std::min(best, s.eval(g));
  for (std::size_t i = 0; i + 1 < coarse.size(); ++i) s.refine_min(coarse[i], coarse[i + 1], best);

  // the rule's own reading of the minimum and lim (knee_learner.cpp's axis_rule)
  const std::vector<double>& jg = s.j();
  std::size_t imin = 0;
  for (std::size_t g = 1; g < grid.size(); ++g)
    if (jg[g] < jg[imin]) imin = g;
  const double drop = jg[0] - jg[imin];
  if (drop > 0.0 && !(drop < knee_min_drop)) {
    const double lim = jg[imin] + knee_fraction * drop;
    // the evaluated points up to imin, in order; the first interval holding a point with J ≤ lim ends it
    std::vector<std::size_t> known;
    for (std::size_t g = 0; g <= imin; ++g)
      if (jg[g] != kInf) known.push_back(g);
    for (std::size_t i = 0; i + 1 < known.size(); ++i) {
      if (known[i] > 0 && jg[known[i]] <= lim) break;
      if (s.refine_first(known[i], known[i + 1], lim)) break;
    }
  }
  if (evaluated) *evaluated = s.evaluated();
  return s.j();
}

}  // namespace fuselab
