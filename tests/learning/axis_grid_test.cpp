// J on the knee's grid where the rule reads it (learning/axis_grid.h): every value it gives is the full
// sum's, bit for bit, and the minimum, its first index and the first crossing of lim are the full
// grid's, on axes of every shape the learner meets (cliffs, plateaus, sharp and shallow minima,
// several minima, rows whose fused vector vanishes, random rows), computed here by brute force.
#include "learning/axis_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/rng.h"
#include "learning/identifiability.h"
#include "learning/knee_learner.h"

namespace fuselab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A row of an axis: the fused vector at weight x, in the teacher's frame, is (s0 + x·bk, c0 + x·ak).
void add_row(AngleAxis& ax, double c0, double s0, double ak, double bk) {
  ax.c0.push_back(c0);
  ax.s0.push_back(s0);
  ax.ak.push_back(ak);
  ax.bk.push_back(bk);
}

// Rows that fuse exactly at weight w_true (the teacher's direction is the fused one's, turned by
// noise): J has a minimum there, sharp for small noise.
AngleAxis exact_fusion(Rng& rng, int rows, double w_true, double noise_rad) {
  AngleAxis ax;
  for (int t = 0; t < rows; ++t) {
    const double ref_a = rng.uniform(-3.0, 3.0), ref_b = rng.uniform(-1.0, 1.0);
    const double va = rng.uniform(-2.0, 2.0), vb = rng.uniform(-2.0, 2.0);
    const double fa = ref_a + w_true * va, fb = ref_b + w_true * vb;
    const double turn = std::atan2(fa, fb) + rng.normal(0.0, noise_rad);  // the teacher's direction
    const double ct = std::cos(turn), st = std::sin(turn);
    // projections on d = (cos turn, sin turn) of the reference and of the weight's vector
    add_row(ax, ct * ref_a - st * ref_b, st * ref_a + ct * ref_b, ct * va - st * vb, st * va + ct * vb);
  }
  return ax;
}

// The cliff of knee_learner_test.cpp: the reference pushes back with a_t, the weight's vector forward,
// so J falls to a plateau past the largest a_t (a knee, no minimum).
AngleAxis cliff(Rng& rng, int rows, double lo, double hi) {
  AngleAxis ax;
  for (int t = 0; t < rows; ++t) add_row(ax, 0.01, -rng.uniform(lo, hi), 0.0, 1.0);
  return ax;
}

AngleAxis random_rows(Rng& rng, int rows) {
  AngleAxis ax;
  for (int t = 0; t < rows; ++t)
    add_row(ax, rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
  return ax;
}

struct Reading {
  std::size_t imin = 0, first = 0;
  double j_min = 0.0;
};

// The rule's reading of a grid's J: first smallest and first crossing of lim in [1, imin]
Reading read(const std::vector<double>& jg, const LearnerConfig& cfg) {
  Reading r;
  for (std::size_t g = 1; g < jg.size(); ++g)
    if (jg[g] < jg[r.imin]) r.imin = g;
  r.j_min = jg[r.imin];
  const double lim = r.j_min + cfg.knee_fraction * (jg[0] - r.j_min);
  r.first = 1;
  while (r.first < r.imin && jg[r.first] > lim) ++r.first;
  return r;
}

// One sparse grid against its brute-force one
void compare(const std::vector<double>& full, const std::vector<double>& sparse, bool interpolate, const std::string& what) {
  const LearnerConfig cfg;
  ASSERT_EQ(sparse.size(), full.size()) << what;
  for (std::size_t g = 0; g < full.size(); ++g)
    if (sparse[g] != kInf) {
      EXPECT_EQ(sparse[g], full[g]) << what << " at grid point " << g;  // the same bits
    }
  EXPECT_NE(sparse.front(), kInf) << what;
  EXPECT_NE(sparse.back(), kInf) << what;
  const Reading f = read(full, cfg), s = read(sparse, cfg);
  EXPECT_EQ(s.imin, f.imin) << what;
  EXPECT_EQ(s.j_min, f.j_min) << what;
  const double drop = full[0] - f.j_min;
  if (drop > 0.0 && drop >= cfg.knee_min_drop) {
    EXPECT_EQ(s.first, f.first) << what;
    if (interpolate) {
      EXPECT_NE(sparse[s.first - 1], kInf) << what;  // the bootstrap interpolates from it
    }
  }
}

// Checks axis_grid_j against the brute-force grid, every row once and with bootstrap multiplicities
// (one AxisGrid for all resamples, as the knee's spread uses it); returns the share of grid points
// evaluated for the first.
double check(const AngleAxis& ax, const char* what) {
  const LearnerConfig cfg;
  const std::vector<double> grid = knee_grid(cfg);
  std::vector<double> full(grid.size());
  for (std::size_t g = 0; g < grid.size(); ++g) full[g] = ax.j(grid[g]);
  std::size_t evaluated = 0;
  const std::vector<double> sparse = axis_grid_j(ax, grid, cfg.knee_fraction, cfg.knee_min_drop, &evaluated);
  compare(full, sparse, false, what);
  std::size_t finite = 0;
  for (double j : sparse) finite += j != kInf;
  EXPECT_EQ(finite, evaluated) << what;

  AxisGrid on_grid(ax, grid);
  Rng rng(ax.rows());
  std::vector<int> count(ax.rows());
  std::vector<double> weight(ax.rows());
  for (int b = 0; b < 8; ++b) {
    std::fill(count.begin(), count.end(), 0);
    for (std::size_t i = 0; i < ax.rows(); ++i) ++count[static_cast<std::size_t>(rng.below(ax.rows()))];
    std::vector<double> weighted(grid.size(), 0.0);  // the full table's sums: Σ count · angle², in row order
    for (std::size_t g = 0; g < grid.size(); ++g)
      for (std::size_t t = 0; t < ax.rows(); ++t)
        if (count[t] != 0) weighted[g] += static_cast<double>(count[t]) * ax.e2(t, grid[g]);
    for (std::size_t t = 0; t < ax.rows(); ++t) weight[t] = static_cast<double>(count[t]);
    compare(weighted, on_grid.j(weight, cfg.knee_fraction, cfg.knee_min_drop, true), true,
            std::string(what) + ", resample " + std::to_string(b));
  }
  EXPECT_LE(on_grid.computed(), grid.size());
  return static_cast<double>(evaluated) / static_cast<double>(grid.size());
}

TEST(AxisGrid, ExactFusionMinimaAreTheFullGridsFromAFractionOfItsPoints) {
  Rng rng(11);
  for (double w : {0.02, 0.7, 3.3, 12.0, 140.0, 900.0}) {
    for (double noise : {0.0, 0.035, 0.3}) {
      const double share = check(exact_fusion(rng, 700, w, noise), "exact fusion");
      if (noise < 0.1) {
        EXPECT_LT(share, 0.25) << "w " << w << " noise " << noise;
      }
    }
  }
}

TEST(AxisGrid, CliffsAndPlateausGiveTheFullGridsKnee) {
  Rng rng(12);
  for (auto [lo, hi] : {std::pair{4.0, 6.0}, std::pair{0.01, 0.02}, std::pair{50.0, 900.0}, std::pair{0.5, 0.5}})
    EXPECT_LT(check(cliff(rng, 500, lo, hi), "cliff"), 0.5) << lo << " " << hi;
}

TEST(AxisGrid, SeveralMinimaVanishingVectorsAndRandomRowsAreTheFullGrids) {
  Rng rng(13);
  for (int i = 0; i < 40; ++i) check(random_rows(rng, 3 + 37 * i), "random rows");
  // two populations fused exactly at two weights: two minima, the lower one found wherever it is
  for (double w2 : {0.05, 8.0, 600.0}) {
    AngleAxis ax = exact_fusion(rng, 300, 2.0, 0.01);
    const AngleAxis other = exact_fusion(rng, 320, w2, 0.01);
    for (std::size_t t = 0; t < other.rows(); ++t) add_row(ax, other.c0[t], other.s0[t], other.ak[t], other.bk[t]);
    check(ax, "two minima");
  }
  // rows whose fused vector is zero at a grid point, and rows that do not move with the weight
  const LearnerConfig cfg;
  const std::vector<double> grid = knee_grid(cfg);
  AngleAxis ax = exact_fusion(rng, 200, 5.0, 0.02);
  for (std::size_t g : {0u, 1u, 300u, 777u, 1201u}) add_row(ax, -grid[g] * 0.5, grid[g] * 0.25, 0.5, -0.25);
  for (int t = 0; t < 50; ++t) add_row(ax, rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 0.0, 0.0);
  check(ax, "vanishing and fixed rows");
  // J that does not depend on the weight at all: flat, read at its ends
  AngleAxis flat;
  for (int t = 0; t < 100; ++t) add_row(flat, rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 0.0, 0.0);
  check(flat, "flat");
}


// SparseAxis's answers (the identifiability's reading) against the brute-force grid: the first index of
// the minimum, the maximum, and the first and last points at or below lim on either side of the
// minimum, for lims from just above the minimum to near the maximum; returns the share of points
// evaluated for the knee's lim.
double check_sparse(const AngleAxis& ax, const std::vector<double>& grid, const std::string& what) {
  std::vector<double> full(grid.size());
  for (std::size_t g = 0; g < grid.size(); ++g) full[g] = ax.j(grid[g]);
  const std::size_t imin = static_cast<std::size_t>(std::min_element(full.begin(), full.end()) - full.begin());
  const double j_max = *std::max_element(full.begin(), full.end());
  double share = 0.0;
  for (double fraction : {1e-6, 0.001, 0.1, 0.5, 0.9}) {
    AxisGrid angles(ax, grid);
    SparseAxis s(angles);
    EXPECT_EQ(s.argmin(16), imin) << what;
    EXPECT_EQ(s.max(), j_max) << what;
    const double lim = full[imin] + fraction * (j_max - full[imin]);
    std::size_t first = 0, last = grid.size() - 1;
    while (first < imin && full[first] > lim) ++first;
    while (last > imin && full[last] > lim) --last;
    EXPECT_EQ(s.first_at_or_below(lim, imin), first) << what << ", fraction " << fraction;
    EXPECT_EQ(s.last_at_or_below(lim, imin), last) << what << ", fraction " << fraction;
    for (std::size_t g = 0; g < grid.size(); ++g)
      if (s.values()[g] != kInf) {
        EXPECT_EQ(s.values()[g], full[g]) << what << " at grid point " << g;  // the same bits
      }
    if (fraction == 0.1) share = static_cast<double>(angles.computed()) / static_cast<double>(grid.size());
  }
  return share;
}

std::vector<double> identifiability_points() {
  const LearnerConfig cfg;
  std::vector<double> g = {0.0};
  for (int i = 0; i <= kIdentifiabilityGridSteps; ++i)
    g.push_back(cfg.knee_grid_min * std::pow(cfg.lsq_bound / cfg.knee_grid_min, static_cast<double>(i) / kIdentifiabilityGridSteps));
  return g;
}

TEST(SparseAxis, MinimumMaximumAndBothCrossingsAreTheFullGridsOnEveryShape) {
  Rng rng(14);
  const std::vector<double> grid = identifiability_points();
  for (double w : {0.02, 3.3, 140.0}) {
    for (double noise : {0.0, 0.035, 0.3}) {
      const double share = check_sparse(exact_fusion(rng, 700, w, noise), grid, "exact fusion");
      if (noise < 0.1) {
        EXPECT_LT(share, 0.6) << "w " << w << " noise " << noise;
      }
    }
  }
  for (auto [lo, hi] : {std::pair{4.0, 6.0}, std::pair{0.01, 0.02}, std::pair{50.0, 900.0}})
    EXPECT_LT(check_sparse(cliff(rng, 500, lo, hi), grid, "cliff"), 0.6) << lo << " " << hi;
  for (int i = 0; i < 40; ++i) check_sparse(random_rows(rng, 3 + 37 * i), grid, "random rows");
  check_sparse(random_rows(rng, 200), knee_grid(LearnerConfig{}), "random rows, the knee's grid");
}

TEST(SparseAxis, RowsWhoseAnglePassesPiBetweenGridPointsKeepTheMaximum) {
  // the fused vector passes behind the teacher (atan2's ±π) between grid points: a row's squared angle
  // there is near π² though both neighbours' are smaller, so the maximum may lie between them
  Rng rng(15);
  const std::vector<double> grid = identifiability_points();
  for (int i = 0; i < 20; ++i) {
    AngleAxis ax = exact_fusion(rng, 50, 1.0, 0.02);
    for (int t = 0; t < 30 + 10 * i; ++t) {
      const double x_pass = grid[static_cast<std::size_t>(rng.below(grid.size() - 2)) + 1] * rng.uniform(1.0, 1.05);
      add_row(ax, x_pass, -rng.uniform(0.001, 0.05), -1.0, 0.0);  // c = x_pass − x: from +0 to −0 behind, s < 0
    }
    check_sparse(ax, grid, "passing behind");
  }
  // rows behind the teacher exactly at one grid point between two coarse ones and beside it (±π/2)
  // elsewhere, J's maximum there; rows at 135° at w = 0 only, so that J(0) is above that point's
  // neighbours but below the point; and a cliff far to the right (its rows behind the teacher below 50,
  // ahead past 900), so that the minimum's search never reads the stretch. The maximum is found only
  // with the bound's π² for the rows passing ±π; max(u², v²) of the ends would miss it.
  for (std::size_t g : {100u, 150u}) {
    AngleAxis ax = cliff(rng, 300, 50.0, 900.0);
    for (int t = 0; t < 40; ++t) add_row(ax, grid[g], -rng.uniform(1e-4, 1e-3) * grid[g], -1.0, 0.0);
    for (int t = 0; t < 30; ++t) add_row(ax, 1.0, -1.0, 0.0, 1e4);
    check_sparse(ax, grid, "behind at grid point " + std::to_string(g));
  }
}

}  // namespace
}  // namespace fuselab
