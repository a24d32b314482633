#include "learning/identifiability.h"

#include <algorithm>
#include <cmath>

#include "learning/learn_internal.h"

namespace fuselab {
namespace {

std::vector<double> identifiability_grid(const LearnerConfig& cfg) {
  std::vector<double> g = {0.0};
  const double ratio = cfg.lsq_bound / cfg.knee_grid_min;
  for (int i = 0; i <= kIdentifiabilityGridSteps; ++i)
    g.push_back(cfg.knee_grid_min * std::pow(ratio, static_cast<double>(i) / kIdentifiabilityGridSteps));
  return g;
}

// The crossing of J = lim between `in` (J ≤ lim) and `out` (J > lim), bisected in log w (linear when
// one end is 0) until the two are within 1e-9 of the larger; returns the last point with J ≤ lim.
double crossing(const AngleAxis& pr, double in, double out, double lim) {
  for (int i = 0; i < 200 && std::abs(out - in) > 1e-9 * std::max(in, out); ++i) {
    const double mid = (in > 0.0 && out > 0.0) ? std::sqrt(in * out) : 0.5 * (in + out);
    if (!(mid > std::min(in, out) && mid < std::max(in, out))) break;  // no double between them
    (pr.j(mid) <= lim ? in : out) = mid;
  }
  return in;
}

// Golden-section search for the smallest J in [lo, hi]; returns that J.
double golden_min_j(const AngleAxis& pr, double lo, double hi) {
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
  double f1 = pr.j(x1), f2 = pr.j(x2);
  for (int i = 0; i < 100 && hi - lo > 1e-9 * hi; ++i) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - phi * (hi - lo);
      f1 = pr.j(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + phi * (hi - lo);
      f2 = pr.j(x2);
    }
  }
  return std::min(f1, f2);
}

WeightIdentifiability on_profile(const AngleAxis& pr, const LearnerConfig& cfg) {
  const std::vector<double> grid = identifiability_grid(cfg);
  const std::size_t end = grid.size() - 1;
  std::vector<double> jg(grid.size());
  for (std::size_t g = 0; g < grid.size(); ++g) jg[g] = pr.j(grid[g]);
  const std::size_t imin = static_cast<std::size_t>(std::min_element(jg.begin(), jg.end()) - jg.begin());
  // a sharp minimum falls between grid points: refined between the neighbours of the grid's
  const double j_min = std::min(jg[imin], golden_min_j(pr, grid[imin == 0 ? 0 : imin - 1], grid[std::min(imin + 1, end)]));
  WeightIdentifiability out;
  out.drop = *std::max_element(jg.begin(), jg.end()) - j_min;
  const double lim = j_min + cfg.knee_fraction * out.drop;
  std::size_t first = 0, last = end;
  while (first < imin && jg[first] > lim) ++first;  // J(G[imin]) ≤ lim ends both searches
  while (last > imin && jg[last] > lim) --last;
  out.lo = first == 0 ? 0.0 : crossing(pr, grid[first], grid[first - 1], lim);
  out.hi = last == end ? cfg.lsq_bound : crossing(pr, grid[last], grid[last + 1], lim);
  out.weak = out.drop < kWeakDrop_rad2;
  return out;
}

}  // namespace

WeightIdentifiability weight_identifiability(const std::vector<Record>& records, const std::vector<double>& weights,
                                             std::size_t k, const LearnerConfig& cfg) {
  LearnResult scratch;
  const AngleProblem p = angle_rows(records, weights.size(), scratch);
  return on_profile(angle_axis(p, weights, k), cfg);
}

void identify(LearnResult& res, const std::vector<Record>& records, const LearnerConfig& cfg) {
  const std::size_t n = res.names.size();
  res.identifiability.assign(n, std::nullopt);
  if (res.weights.size() != n || n < 2) return;
  LearnResult scratch;
  const AngleProblem p = angle_rows(records, n, scratch);
  if (p.rows() == 0) return;
  for (std::size_t k = 1; k < n; ++k) {
    bool defined = true;
    for (std::size_t j = 0; j < n; ++j) defined = defined && (j == k || std::isfinite(res.weights[j]));
    if (defined) res.identifiability[k] = on_profile(angle_axis(p, res.weights, k), cfg);
  }
}

nlohmann::json identifiability_json(const LearnResult& res) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t k = 1; k < res.names.size(); ++k) {
    const auto& x = k < res.identifiability.size() ? res.identifiability[k] : std::nullopt;
    j[res.names[k]] = x ? nlohmann::json{{"interval", {x->lo, x->hi}}, {"drop", x->drop}, {"weak", x->weak}} : nlohmann::json(nullptr);
  }
  return j;
}

}  // namespace fuselab
