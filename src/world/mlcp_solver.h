#pragma once
/// \file FuseLab's MLCP constraint solver: Bullet's btMLCPSolver (Dantzig) with two changes that keep
/// its answers bit for bit and cost less.
///
/// - **The matrix.** btMLCPSolver::createMLCPFast builds A = J M⁻¹ Jᵀ by walking, for every block of
///   rows, linked lists of the blocks that share a body, adding each 6-term product with a branch per
///   element. This build computes every element with the same products, summed in the same order,
///   from per-body lists of rows; b, lo, hi and the warm start are filled as Bullet fills them.
/// - **The split solve.** With split impulses Bullet solves a second LCP for the position correction.
///   When no contact is deep enough to need one, its right-hand side is all zeros and its solution is
///   x = 0: that solve (and its copy of A) is skipped and the zero solution set.
///
/// Bullet's btSolveDantzigLCP keeps its failure flag in a file-scope global (`s_error` in
/// btDantzigLCP.cpp): two worlds solving at once on two threads see each other's failures, fall back
/// to sequential impulses at random and lose determinism (measured: `--jobs 2` gave different weights
/// from run to run, `--jobs 1` never). Every Dantzig solve in the process therefore takes one lock.
#include <BulletDynamics/MLCPSolvers/btMLCPSolver.h>

#include <cstdint>
#include <vector>

namespace fuselab {

class MlcpSolver : public btMLCPSolver {
 public:
  using btMLCPSolver::btMLCPSolver;

  /// Checked mode, for tests: every build also runs Bullet's own createMLCPFast, and a build whose
  /// A, b, bSplit, lo, hi, x or xSplit differs from it in any bit is counted. The solve then uses
  /// this build's matrices.
  void set_checked(bool on) { checked_ = on; }
  struct Checks {
    std::int64_t builds = 0;       ///< builds compared with Bullet's
    std::int64_t differing = 0;    ///< of them, those that differed in any bit
    int max_rows = 0;              ///< the most rows of one build
    int max_two_body_rows = 0;     ///< the most rows of one build that move two bodies (joints, contacts between bodies)
  };
  const Checks& checks() const { return checks_; }

 protected:
  void createMLCPFast(const btContactSolverInfo& info) override;
  bool solveMLCP(const btContactSolverInfo& info) override;

 private:
  bool build(const btContactSolverInfo& info);  // false: a layout it does not handle, Bullet's build runs

  // One row of A: its block's first row, the solver bodies it moves (-1: none, a fixed body) and
  // its Jacobian and J M⁻¹ for each, the six non-zero entries (linear, then angular).
  struct Row {
    int first = 0;
    int body[2] = {-1, -1};
    btScalar j[2][6] = {};
    btScalar jm[2][6] = {};
  };
  std::vector<Row> rows_;
  // per solver body, the rows that move it in row order, each as 2 × row + the side that body is on
  std::vector<std::vector<int>> touching_;
  bool checked_ = false;
  Checks checks_;
};

}  // namespace fuselab
