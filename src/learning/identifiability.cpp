#include "learning/identifiability.h"

#include <algorithm>
#include <cmath>

#include "learning/axis_grid.h"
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

// Every 16th grid point first; the rest only where the reading needs it (SparseAxis: the values are the
// full grid's).
constexpr std::size_t kProfileStride = 16;

WeightIdentifiability on_profile(const AngleAxis& pr, const LearnerConfig& cfg) {
  const std::vector<double> grid = identifiability_grid(cfg);
  const std::size_t end = grid.size() - 1;
  AxisGrid angles(pr, grid);
  SparseAxis jg(angles);
  const std::size_t imin = jg.argmin(kProfileStride);
  // a sharp minimum falls between grid points: refined between the neighbours of the grid's
  const double j_min = std::min(jg.eval(imin), pr.j(golden_min(pr, grid[imin == 0 ? 0 : imin - 1], grid[std::min(imin + 1, end)])));
  WeightIdentifiability out;
  out.drop = jg.max() - j_min;
  const double lim = j_min + cfg.knee_fraction * out.drop;
  // J(G[imin]) ≤ lim ends both searches
  const std::size_t first = jg.first_at_or_below(lim, imin), last = jg.last_at_or_below(lim, imin);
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
