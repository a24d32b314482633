#include "learning/knee_learner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/format.h"
#include "core/rng.h"
#include "learning/axis_grid.h"
#include "learning/learn_internal.h"
#include "learning/lsq_learner.h"

namespace fuselab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One axis's rule on the grid values `jg`. `ax` refines the result (bisection for a knee, golden
// section for a minimum); without it (bootstrap) the knee's crossing is interpolated in log w and a
// minimum is the grid's. Returns false when J is flat.
bool axis_rule(const std::vector<double>& grid, const std::vector<double>& jg, const LearnerConfig& cfg, const AngleAxis* ax,
               KneeWeight& out) {
  const std::size_t last = grid.size() - 1;
  std::size_t imin;
  const bool informative = knee_reading(jg, cfg.knee_fraction, cfg.knee_min_drop, imin, out.lim);
  out.j0 = jg[0];
  out.j_min = jg[imin];
  out.j_bound = jg[last];
  const double drop = out.j0 - out.j_min;
  if (!informative) return false;
  // the knee: the first grid point with J ≤ lim (J(0) = J_min + drop > lim, so past G[0]; J(G[imin]) =
  // J_min ≤ lim ends it), bisected in log w (linear from 0) or, without `ax`, interpolated in log w
  std::size_t i = 1;
  while (jg[i] > out.lim) ++i;
  double lo = grid[i - 1], hi = grid[i];
  if (!ax) {
    const double f = (jg[i - 1] - out.lim) / (jg[i - 1] - jg[i]);
    out.w_knee = lo > 0.0 ? lo * std::pow(hi / lo, f) : lo + f * (hi - lo);
  } else {
    while (hi - lo > cfg.knee_tolerance * hi) {
      const double mid = lo > 0.0 ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
      if (!(mid > lo && mid < hi)) break;  // no double between them
      if (ax->j(mid) <= out.lim) hi = mid;
      else lo = mid;
    }
    out.w_knee = hi;
  }
  if (out.j_bound - out.j_min >= cfg.knee_kappa * drop) {
    out.rule = drop < cfg.knee_shallow_drop * out.j0 ? KneeWeight::Rule::kShallow : KneeWeight::Rule::kArgmin;
    out.w_raw = ax ? golden_min(*ax, grid[imin == 0 ? 0 : imin - 1], grid[std::min(imin + 1, last)]) : grid[imin];
    return true;
  }
  out.rule = KneeWeight::Rule::kKnee;
  out.w_raw = out.w_knee;
  return true;
}

// kKnee: the margin on the knee. kArgmin: the minimum. kShallow: the knee's weight, never past the
// minimum (docs/learning.md, "Shallow minima").
double final_weight(const KneeWeight& k, const LearnerConfig& cfg) {
  switch (k.rule) {
    case KneeWeight::Rule::kKnee: return std::min(cfg.knee_margin * k.w_raw, cfg.lsq_bound);
    case KneeWeight::Rule::kArgmin: return k.w_raw;
    case KneeWeight::Rule::kShallow: return std::min(cfg.knee_margin * k.w_knee, k.w_raw);
  }
  return k.w_raw;
}

LearnResult no_estimate(LearnResult res, const std::string& why) {
  res.estimated = false;
  res.no_estimate = why;
  res.weights.assign(res.names.size(), kNaN);
  res.weights[0] = 1.0;
  res.spread.assign(res.names.size(), kNaN);
  res.spread[0] = 0.0;
  return res;
}

std::string flat_reason(const LearnResult& res, std::size_t k, const KneeWeight& kw, const LearnerConfig& cfg) {
  return "J is flat along " + res.names[k] + "'s weight (J(0) − J_min = " + format_double(kw.j0 - kw.j_min) +
         " rad², knee_min_drop " + format_double(cfg.knee_min_drop) +
         "): the demonstration has no stretch where " + res.names[k] + " must outweigh the others";
}

}  // namespace

std::vector<double> knee_grid(const LearnerConfig& cfg) {
  std::vector<double> g = {0.0};
  const double ratio = cfg.lsq_bound / cfg.knee_grid_min;
  for (int i = 0; i <= cfg.knee_grid_steps; ++i)
    g.push_back(cfg.knee_grid_min * std::pow(ratio, static_cast<double>(i) / cfg.knee_grid_steps));
  return g;
}

LearnResult learn_knee(const std::vector<std::string>& names, const std::vector<Record>& records, const LearnerConfig& cfg,
                       std::optional<LsqOptimum>* shared) {
  check_records(Method::kKnee, names, records);
  LearnResult res = start_result(Method::kKnee, names, cfg);
  res.knee_margin = cfg.knee_margin;
  const AngleProblem p = angle_rows(records, names.size(), res);
  const std::size_t n = p.n;
  res.knee.assign(n, KneeWeight{});
  if (p.rows() == 0) return no_estimate(res, "no record carries information about the weights (every one is angle_unknown or no_information)");

  const std::vector<double> grid = knee_grid(cfg);
  std::vector<double> w(n, 0.0);
  w[0] = 1.0;
  // J on the grid where the rule reads it (learning/axis_grid.h): the same values, and the same rule,
  // as the full table's sums, from a fraction of the angles
  const auto axis_j = [&](const AngleAxis& ax) { return axis_grid_j(ax, grid, cfg.knee_fraction, cfg.knee_min_drop); };
  // With several free weights, the lsq optimum when every axis through it has a proper minimum
  // (shallow or not; a shallow one's weight is then its rule's).
  bool all_argmin = false;
  if (n > 2) {
    LearnerConfig lc = cfg;
    lc.bootstrap_resamples = 0;
    const LearnResult opt = learn_lsq(names, records, lc, shared);
    all_argmin = true;
    for (std::size_t k = 1; k < n && all_argmin; ++k) {
      const AngleAxis ax = angle_axis(p, opt.weights, k);
      KneeWeight kw;
      all_argmin = axis_rule(grid, axis_j(ax), cfg, &ax, kw) && kw.rule != KneeWeight::Rule::kKnee;
      res.knee[k] = kw;
      res.knee[k].w_raw = opt.weights[k];
    }
    if (all_argmin) w = opt.weights;
  }
  if (!all_argmin) {
    for (int sweep = 1; sweep <= cfg.knee_max_sweeps; ++sweep) {
      res.knee_sweeps = sweep;
      bool moved = false;
      for (std::size_t k = 1; k < n; ++k) {
        const AngleAxis ax = angle_axis(p, w, k);
        KneeWeight kw;
        if (!axis_rule(grid, axis_j(ax), cfg, &ax, kw))
          return no_estimate(res, flat_reason(res, k, kw, cfg));
        moved = moved || std::abs(kw.w_raw - w[k]) > 1e-6 * std::abs(kw.w_raw);
        w[k] = kw.w_raw;
        res.knee[k] = kw;
      }
      if (!moved || n == 2) break;
    }
  }
  res.weights.assign(n, 1.0);
  for (std::size_t k = 1; k < n; ++k) res.weights[k] = final_weight(res.knee[k], cfg);

  double j = 0.0;
  for (std::size_t t = 0; t < p.rows(); ++t) {
    double c = 0.0, s = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      c += res.weights[k] * p.a[t * n + k];
      s += res.weights[k] * p.b[t * n + k];
    }
    const double e = (c == 0.0 && s == 0.0) ? 0.0 : std::atan2(c, s);
    res.per_record[p.source[t]].value = e;
    j += e * e;
  }
  res.objective = j;

  // bootstrap: the same multiplicities for every weight's axis at the final point, J on its grid where
  // the rule reads it, from the angles the resamples have asked for (each computed once)
  std::vector<AngleAxis> axes;  // free weight k's at [k − 1]
  std::vector<AxisGrid> on_grid;
  if (cfg.bootstrap_resamples > 0) {
    axes.reserve(n - 1);
    on_grid.reserve(n - 1);
    for (std::size_t k = 1; k < n; ++k) on_grid.emplace_back(axes.emplace_back(angle_axis(p, w, k)), grid);
  }
  Rng rng(cfg.seed);
  std::vector<std::vector<double>> estimates(n);
  std::vector<int> count(p.rows());
  std::vector<double> weight(p.rows());
  for (int b = 0; b < cfg.bootstrap_resamples; ++b) {
    std::fill(count.begin(), count.end(), 0);
    for (std::size_t i = 0; i < p.rows(); ++i) ++count[static_cast<std::size_t>(rng.below(p.rows()))];
    for (std::size_t t = 0; t < p.rows(); ++t) weight[t] = static_cast<double>(count[t]);
    for (std::size_t k = 1; k < n; ++k) {
      KneeWeight kw;
      if (axis_rule(grid, on_grid[k - 1].j(weight, cfg.knee_fraction, cfg.knee_min_drop, true), cfg, nullptr, kw))
        estimates[k].push_back(final_weight(kw, cfg));
    }
  }
  res.spread.assign(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) res.spread[k] = standard_deviation(estimates[k]);
  return res;
}

}  // namespace fuselab
