#include "learning/lsq_learner.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/rng.h"
#include "learning/learn_internal.h"

namespace fuselab {
namespace {


using Problem = AngleProblem;

double residual(const Problem& p, std::size_t t, const double* w, double& c, double& s) {
  c = 0.0;
  s = 0.0;
  const double* a = &p.a[t * p.n];
  const double* b = &p.b[t * p.n];
  for (std::size_t k = 0; k < p.n; ++k) {
    c += w[k] * a[k];
    s += w[k] * b[k];
  }
  return (c == 0.0 && s == 0.0) ? 0.0 : std::atan2(c, s);
}

// The rows an objective sums, in their order; a bootstrap sample repeats some. Each distinct row's
// residual is computed once per weight vector and used at each of its places, the sums still in the
// rows' order (the same bits as computing it at every place).
class RowSet {
 public:
  RowSet(const std::vector<std::size_t>& rows, std::size_t total) : rows_(rows), slot_(rows.size()) {
    std::vector<std::size_t> at(total, total);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      std::size_t& a = at[rows[i]];
      if (a == total) {
        a = distinct_.size();
        distinct_.push_back(rows[i]);
        count_.push_back(0.0);
      }
      slot_[i] = a;
      count_[a] += 1.0;
    }
  }
  const std::vector<std::size_t>& rows() const { return rows_; }
  const std::vector<std::size_t>& distinct() const { return distinct_; }
  std::size_t slot(std::size_t i) const { return slot_[i]; }
  /// How many times distinct row d appears.
  double count(std::size_t d) const { return count_[d]; }

 private:
  std::vector<std::size_t> rows_, distinct_, slot_;
  std::vector<double> count_;
};

// Every row's residual and fused projections (r, c, s of `residual`) at one weight vector `w`: row t's
// at at[3t …]. The bootstrap's resamples all start at the full-data optimum and read it there.
struct Residuals {
  std::vector<double> w, at;
};

Residuals residuals_at(const Problem& p, const std::vector<double>& w) {
  Residuals r{w, std::vector<double>(p.rows() * 3)};
  for (std::size_t t = 0; t < p.rows(); ++t) r.at[3 * t] = residual(p, t, w.data(), r.at[3 * t + 1], r.at[3 * t + 2]);
  return r;
}

// J over the set at w; fills `at` with each distinct row's r, c, s there (as Residuals), read from
// `known` where w is its vector.
double cost(const Problem& p, const RowSet& set, const std::vector<double>& w, std::vector<double>& at, const Residuals* known) {
  const std::size_t nd = set.distinct().size();
  at.resize(nd * 3);
  const bool read = known && known->w == w;
  for (std::size_t d = 0; d < nd; ++d) {
    const std::size_t t = set.distinct()[d];
    if (read) std::copy_n(&known->at[3 * t], 3, &at[3 * d]);
    else at[3 * d] = residual(p, t, w.data(), at[3 * d + 1], at[3 * d + 2]);
  }
  double j = 0.0;
  for (std::size_t i = 0; i < set.rows().size(); ++i) {
    const double r = at[3 * set.slot(i)];
    j += r * r;
  }
  return j;
}

double cost(const Problem& p, const std::vector<std::size_t>& rows, const std::vector<double>& w) {
  double j = 0.0, c, s;
  for (std::size_t t : rows) {
    const double r = residual(p, t, w.data(), c, s);
    j += r * r;
  }
  return j;
}

// The residuals and their Jacobian with respect to the free weights w[1..n-1], in the set's order,
// from the distinct rows' r, c, s (cost's `at`).
void evaluate(const Problem& p, const RowSet& set, const std::vector<double>& at, Eigen::VectorXd& r, Eigen::MatrixXd& jac,
              std::vector<double>& derivatives) {
  const std::size_t m = p.n - 1, nd = set.distinct().size();
  derivatives.resize(nd * m);
  for (std::size_t d = 0; d < nd; ++d) {
    const std::size_t t = set.distinct()[d];
    const double c = at[3 * d + 1], s = at[3 * d + 2];
    const double den = c * c + s * s;
    for (std::size_t k = 1; k < p.n; ++k) {
      // d atan2(c, s) = (s dc − c ds) / (c² + s²)
      derivatives[d * m + k - 1] = den > 0.0 ? (s * p.a[t * p.n + k] - c * p.b[t * p.n + k]) / den : 0.0;
    }
  }
  const std::vector<std::size_t>& rows = set.rows();
  r.resize(static_cast<Eigen::Index>(rows.size()));
  jac.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(m));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::size_t d = set.slot(i);
    const auto ii = static_cast<Eigen::Index>(i);
    r(ii) = at[3 * d];
    for (std::size_t k = 0; k < m; ++k) jac(ii, static_cast<Eigen::Index>(k)) = derivatives[d * m + k];
  }
}

// Σ r ∂²r/∂w∂w over the set (m × m, the free weights w[1..n-1]), from the distinct rows' r, c, s: the
// part of J's Hessian that JᵀJ leaves out. r = arg z with z = s + i c = Σ w_k u_k, u_k = b_k + i a_k,
// so ∂²r/∂w_k∂w_l = −Im(u_k u_l z̄²) / |z|⁴.
void residual_curvature(const Problem& p, const RowSet& set, const std::vector<double>& at, Eigen::MatrixXd& second) {
  const std::size_t m = p.n - 1, nd = set.distinct().size();
  second.setZero(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
  for (std::size_t d = 0; d < nd; ++d) {
    const std::size_t t = set.distinct()[d];
    const double rr = at[3 * d], c = at[3 * d + 1], s = at[3 * d + 2];
    const double den = c * c + s * s;
    if (!(den > 0.0)) continue;
    const double weight = set.count(d) * rr / (den * den), re = s * s - c * c, im = 2.0 * s * c;
    for (std::size_t k = 1; k < p.n; ++k) {
      for (std::size_t l = k; l < p.n; ++l) {
        const double ak = p.a[t * p.n + k], bk = p.b[t * p.n + k], al = p.a[t * p.n + l], bl = p.b[t * p.n + l];
        const double h = weight * (im * (bk * bl - ak * al) - re * (ak * bl + al * bk));
        second(static_cast<Eigen::Index>(k - 1), static_cast<Eigen::Index>(l - 1)) += h;
        if (l != k) second(static_cast<Eigen::Index>(l - 1), static_cast<Eigen::Index>(k - 1)) += h;
      }
    }
  }
}

// Projected Levenberg–Marquardt on the box [0, bound]^m with an active set: a weight on a bound whose
// gradient pushes outward is held there for the step.
// `known`: the rows' residuals at one weight vector, read instead of computed wherever w is that vector.
// Curvature::kGaussNewton damps JᵀJ, the textbook choice, kept for the full-data fit's bits. Angles are
// a large-residual problem: JᵀJ misses Σ r ∂²r, steps overshoot about twofold and the iterates close in
// linearly (about 25 iterations to 1e-15), so kExact (the bootstrap's resamples) damps JᵀJ + Σ r ∂²r
// wherever that is positive definite and converges in a few.
enum class Curvature { kGaussNewton, kExact };
double levenberg_marquardt(const Problem& p, const std::vector<std::size_t>& rows, std::vector<double>& w, double bound,
                           const Residuals* known = nullptr, Curvature curvature = Curvature::kGaussNewton) {
  const std::size_t m = p.n - 1;
  const RowSet set(rows, p.rows());
  std::vector<double> at_w, at_trial, derivatives;  // the distinct rows' r, c, s at w and at the trial
  for (std::size_t k = 1; k < p.n; ++k) w[k] = std::clamp(w[k], 0.0, bound);
  double j = cost(p, set, w, at_w, known);
  double lambda = 1e-3;
  Eigen::VectorXd r;
  Eigen::MatrixXd jac, second;
  std::vector<double> trial(w);
  for (int iter = 0; iter < 200 && j > 1e-300; ++iter) {
    evaluate(p, set, at_w, r, jac, derivatives);
    const Eigen::VectorXd g = jac.transpose() * r;
    Eigen::MatrixXd h = jac.transpose() * jac;
    std::vector<Eigen::Index> free;
    for (std::size_t k = 0; k < m; ++k) {
      const auto kk = static_cast<Eigen::Index>(k);
      const double wk = w[k + 1];
      if ((wk <= 0.0 && g(kk) > 0.0) || (wk >= bound && g(kk) < 0.0)) continue;
      free.push_back(kk);
    }
    if (free.empty()) break;
    if (curvature == Curvature::kExact) {
      residual_curvature(p, set, at_w, second);
      const Eigen::MatrixXd exact = h + second;
      if (exact.llt().info() == Eigen::Success) h = exact;
    }
    const auto nf = static_cast<Eigen::Index>(free.size());
    Eigen::MatrixXd hf(nf, nf);
    Eigen::VectorXd gf(nf);
    double max_diag = 0.0;
    for (Eigen::Index i = 0; i < nf; ++i) max_diag = std::max(max_diag, h(free[static_cast<std::size_t>(i)], free[static_cast<std::size_t>(i)]));
    if (!(max_diag > 0.0)) break;  // no weight moves any residual
    for (Eigen::Index i = 0; i < nf; ++i) {
      gf(i) = g(free[static_cast<std::size_t>(i)]);
      for (Eigen::Index k = 0; k < nf; ++k) hf(i, k) = h(free[static_cast<std::size_t>(i)], free[static_cast<std::size_t>(k)]);
    }
    bool accepted = false, converged = false;
    while (lambda < 1e16) {
      Eigen::MatrixXd a = hf;
      for (Eigen::Index i = 0; i < nf; ++i) a(i, i) += lambda * std::max(hf(i, i), 1e-12 * max_diag);
      const Eigen::VectorXd step = a.ldlt().solve(-gf);
      trial = w;
      double step_norm = 0.0, w_norm = 0.0;
      for (Eigen::Index i = 0; i < nf; ++i) {
        const std::size_t k = static_cast<std::size_t>(free[static_cast<std::size_t>(i)]) + 1;
        trial[k] = std::clamp(w[k] + step(i), 0.0, bound);
        step_norm += (trial[k] - w[k]) * (trial[k] - w[k]);
        w_norm += w[k] * w[k];
      }
      if (!(step_norm >= 0.0)) {  // NaN from a singular solve
        lambda *= 10.0;
        continue;
      }
      if (step_norm <= 1e-30 * (1.0 + w_norm)) {
        converged = true;
        break;
      }
      const double jt = cost(p, set, trial, at_trial, known);
      if (jt < j) {
        converged = (j - jt) <= 1e-15 * j;
        w.swap(trial);
        at_w.swap(at_trial);
        j = jt;
        lambda = std::max(lambda * 0.3, 1e-12);
        accepted = true;
        break;
      }
      lambda *= 5.0;
    }
    if (!accepted || converged) break;
  }
  return j;
}

// Golden-section search for a minimum of J(w1) in [lo, hi] (one free weight).
double golden(const Problem& p, const std::vector<std::size_t>& rows, double lo, double hi, std::vector<double>& w) {
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  const auto f = [&](double x) {
    w[1] = x;
    return cost(p, rows, w);
  };
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 200 && hi - lo > 1e-15 * (1.0 + std::abs(lo) + std::abs(hi)); ++i) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - phi * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + phi * (hi - lo);
      f2 = f(x2);
    }
  }
  w[1] = f1 <= f2 ? x1 : x2;
  return std::min(f1, f2);
}

void keep_better(LsqOptimum& best, const std::vector<double>& w, double j) {
  if (j < best.objective) {
    best.weights = w;
    best.objective = j;
  }
}

LsqOptimum minimise_one(const Problem& p, const std::vector<std::size_t>& rows, double bound) {
  // grid: 0, a linear grid and a log-spaced one over [0, bound]
  std::vector<double> grid = {0.0};
  for (int i = 1; i <= 400; ++i) grid.push_back(bound * i / 400.0);
  for (int i = 0; i <= 400; ++i) grid.push_back(bound * std::pow(10.0, -8.0 + 8.0 * i / 400.0));
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  std::vector<double> w(p.n, 1.0), jg(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) {
    w[1] = grid[i];
    jg[i] = cost(p, rows, w);
  }
  // the three best local minima of the grid, each refined inside its bracket
  std::vector<std::size_t> minima;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const bool left = i == 0 || jg[i] <= jg[i - 1];
    const bool right = i + 1 == grid.size() || jg[i] <= jg[i + 1];
    if (left && right) minima.push_back(i);
  }
  std::stable_sort(minima.begin(), minima.end(), [&](std::size_t x, std::size_t y) { return jg[x] < jg[y]; });
  if (minima.size() > 3) minima.resize(3);
  LsqOptimum best;
  for (std::size_t i : minima) {
    w[1] = grid[i];
    keep_better(best, w, jg[i]);
    const double lo = grid[i == 0 ? 0 : i - 1], hi = grid[std::min(i + 1, grid.size() - 1)];
    const double jgold = golden(p, rows, lo, hi, w);
    keep_better(best, w, jgold);
    const double jlm = levenberg_marquardt(p, rows, w, bound);
    keep_better(best, w, jlm);
  }
  return best;
}

LsqOptimum minimise_many(const Problem& p, const std::vector<std::size_t>& rows, double bound, const LearnerConfig& cfg) {
  const std::size_t m = p.n - 1;
  std::vector<std::vector<double>> starts;
  // grid: 0 and bound·10^-5 … bound per free weight, when the grid stays small
  std::vector<double> axis = {0.0};
  for (int e = -5; e <= 0; ++e) axis.push_back(bound * std::pow(10.0, e));
  double grid_points = std::pow(static_cast<double>(axis.size()), static_cast<double>(m));
  if (grid_points <= 5000.0) {
    std::vector<std::pair<double, std::vector<double>>> scored;
    std::vector<std::size_t> digit(m, 0);
    std::vector<double> w(p.n, 1.0);
    for (;;) {
      for (std::size_t k = 0; k < m; ++k) w[k + 1] = axis[digit[k]];
      scored.emplace_back(cost(p, rows, w), w);
      std::size_t k = 0;
      while (k < m && ++digit[k] == axis.size()) digit[k++] = 0;
      if (k == m) break;
    }
    std::stable_sort(scored.begin(), scored.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t i = 0; i < std::min<std::size_t>(8, scored.size()); ++i) starts.push_back(scored[i].second);
  }
  Rng rng(cfg.seed ^ 0x6c73712d73746172ull);  // "lsq-star": its own stream
  for (int s = 0; s < cfg.lsq_random_starts; ++s) {
    std::vector<double> w(p.n, 1.0);
    for (std::size_t k = 1; k < p.n; ++k) w[k] = bound * std::pow(10.0, rng.uniform(-5.0, 0.0));
    starts.push_back(w);
  }
  if (starts.empty()) starts.push_back(std::vector<double>(p.n, 1.0));
  LsqOptimum best;
  for (std::vector<double>& w : starts) {
    const double j = levenberg_marquardt(p, rows, w, bound);
    keep_better(best, w, j);
  }
  return best;
}

// The result from the optimum: each record's residual there, and the bootstrap's spread.
LearnResult finish_lsq(const Problem& p, LearnResult res, const LsqOptimum& best, const LearnerConfig& cfg) {
  res.weights = best.weights;
  res.objective = best.objective;
  double c, s;
  for (std::size_t t = 0; t < p.rows(); ++t) res.per_record[p.source[t]].value = residual(p, t, best.weights.data(), c, s);

  // bootstrap: resample the informative records, re-optimise from the full-data optimum
  Rng rng(cfg.seed);
  std::vector<std::vector<double>> estimates(p.n);
  std::vector<std::size_t> sample(p.rows());
  const Residuals at_best = cfg.bootstrap_resamples > 0 ? residuals_at(p, best.weights) : Residuals{};
  for (int b = 0; b < cfg.bootstrap_resamples; ++b) {
    for (std::size_t& t : sample) t = static_cast<std::size_t>(rng.below(p.rows()));
    std::vector<double> w = best.weights;
    levenberg_marquardt(p, sample, w, cfg.lsq_bound, &at_best, Curvature::kExact);
    for (std::size_t k = 0; k < p.n; ++k) estimates[k].push_back(w[k]);
  }
  res.spread.assign(p.n, 0.0);
  for (std::size_t k = 1; k < p.n; ++k) res.spread[k] = standard_deviation(estimates[k]);
  return res;
}

}  // namespace

double lsq_objective(const std::vector<Record>& records, const std::vector<double>& weights) {
  double j = 0.0;
  for (const Record& r : records) {
    if (command_drop(r) != DropReason::kNone) continue;
    const Vec2 d(std::cos(*r.cmd_angle_rad), std::sin(*r.cmd_angle_rad));
    Vec2 f;
    for (std::size_t k = 0; k < r.vectors_R.size() && k < weights.size(); ++k) f += r.vectors_R[k] * weights[k];
    if (f.x == 0.0 && f.y == 0.0) continue;
    const double e = std::atan2(cross(d, f), dot(d, f));
    j += e * e;
  }
  return j;
}

LearnResult learn_lsq(const std::vector<std::string>& names, const std::vector<Record>& records, const LearnerConfig& cfg,
                      std::optional<LsqOptimum>* shared) {
  check_records(Method::kLsq, names, records);
  LearnResult res = start_result(Method::kLsq, names, cfg);
  const Problem p = angle_rows(records, names.size(), res);
  require_used(res);

  std::optional<LsqOptimum> own;
  std::optional<LsqOptimum>& optimum = shared ? *shared : own;
  if (!optimum) {
    std::vector<std::size_t> all(p.rows());
    std::iota(all.begin(), all.end(), std::size_t{0});
    optimum = p.n == 2 ? minimise_one(p, all, cfg.lsq_bound) : minimise_many(p, all, cfg.lsq_bound, cfg);
  }
  return finish_lsq(p, std::move(res), *optimum, cfg);
}

}  // namespace fuselab
