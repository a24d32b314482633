#include "world/mlcp_solver.h"

#include <algorithm>
#include <cstring>
#include <mutex>

// btMLCPSolver.cpp's switch for interleaving each contact's friction rows with it (false unless an
// application sets it); the build below handles the default layout only
extern bool interleaveContactAndFriction;

namespace fuselab {
namespace {

std::mutex g_dantzig_mutex;

// btMatrixX::addElem: a zero adds nothing, and an element that is zero takes the value as it is
inline void add_elem(btScalar& e, btScalar v) {
  if (v) e = e == btScalar(0) ? v : e + v;
}

// btMatrixX::multiplyAdd2_p8r's element: the six products summed left to right
inline btScalar dot6(const btScalar* jm, const btScalar* j) {
  btScalar s = jm[0] * j[0];
  s += jm[1] * j[1];
  s += jm[2] * j[2];
  s += jm[3] * j[3];
  s += jm[4] * j[4];
  s += jm[5] * j[5];
  return s;
}

template <class T>
bool same_bits(const btAlignedObjectArray<T>& a, const btAlignedObjectArray<T>& b) {
  return a.size() == b.size() && (a.size() == 0 || std::memcmp(&a[0], &b[0], sizeof(T) * static_cast<std::size_t>(a.size())) == 0);
}

}  // namespace

bool MlcpSolver::solveMLCP(const btContactSolverInfo& info) {
  std::lock_guard<std::mutex> lock(g_dantzig_mutex);
  if (m_A.rows() == 0 || !info.m_splitImpulse) return btMLCPSolver::solveMLCP(info);
  for (int i = 0; i < m_bSplit.rows(); ++i)
    if (m_bSplit[i] != btScalar(0)) return btMLCPSolver::solveMLCP(info);
  if (!m_solver->solveMLCP(m_A, m_b, m_x, m_lo, m_hi, m_limitDependencies, info.m_numIterations)) return false;
  m_xSplit.resize(m_A.rows());
  m_xSplit.setZero();
  return true;
}

void MlcpSolver::createMLCPFast(const btContactSolverInfo& info) {
  if (!checked_) {
    if (!build(info)) btMLCPSolver::createMLCPFast(info);
    return;
  }
  btMLCPSolver::createMLCPFast(info);
  const btAlignedObjectArray<btScalar> A = m_A.m_storage, b = m_b.m_storage, b_split = m_bSplit.m_storage,
                                       lo = m_lo.m_storage, hi = m_hi.m_storage, x = m_x.m_storage,
                                       x_split = m_xSplit.m_storage;
  const int rows = m_A.rows(), cols = m_A.cols();
  if (!build(info)) return;
  ++checks_.builds;
  const bool same = rows == m_A.rows() && cols == m_A.cols() && same_bits(A, m_A.m_storage) && same_bits(b, m_b.m_storage) &&
                    same_bits(b_split, m_bSplit.m_storage) && same_bits(lo, m_lo.m_storage) && same_bits(hi, m_hi.m_storage) &&
                    same_bits(x, m_x.m_storage) && same_bits(x_split, m_xSplit.m_storage);
  checks_.differing += same ? 0 : 1;
  checks_.max_rows = std::max(checks_.max_rows, m_A.rows());
  int two_body = 0;
  for (int r = 0; r < m_A.rows(); ++r) two_body += rows_[static_cast<std::size_t>(r)].body[0] >= 0 && rows_[static_cast<std::size_t>(r)].body[1] >= 0 ? 1 : 0;
  checks_.max_two_body_rows = std::max(checks_.max_two_body_rows, two_body);
}

bool MlcpSolver::build(const btContactSolverInfo& info) {
  if (interleaveContactAndFriction) return false;
  const int n = m_allConstraintPtrArray.size();
  const int joint_rows = m_tmpSolverNonContactConstraintPool.size();

  // rows and blocks: a joint's rows are one block, each contact row its own
  rows_.resize(static_cast<std::size_t>(n));
  touching_.resize(static_cast<std::size_t>(m_tmpSolverBodyPool.size()));
  for (auto& t : touching_) t.clear();
  for (int i = 0, c = 0; i < n; ++c) {
    const int count = i < joint_rows ? m_tmpConstraintSizesPool[c].m_numConstraintRows : 1;
    // a joint without rows: Bullet's build lists it for its bodies all the same, so it builds this one
    if (count <= 0 || i + count > n) return false;
    const btSolverConstraint& head = *m_allConstraintPtrArray[i];
    const int sb[2] = {head.m_solverBodyIdA, head.m_solverBodyIdB};
    const btRigidBody* body[2] = {m_tmpSolverBodyPool[sb[0]].m_originalBody, m_tmpSolverBodyPool[sb[1]].m_originalBody};
    for (int r = i; r < i + count; ++r) {
      Row& row = rows_[static_cast<std::size_t>(r)];
      const btSolverConstraint& k = *m_allConstraintPtrArray[r];
      row.first = i;
      for (int side = 0; side < 2; ++side) {
        if (!body[side]) {
          row.body[side] = -1;
          std::fill(row.j[side], row.j[side] + 6, btScalar(0));
          std::fill(row.jm[side], row.jm[side] + 6, btScalar(0));
          continue;
        }
        row.body[side] = sb[side];
        const btVector3& normal = side == 0 ? k.m_contactNormal1 : k.m_contactNormal2;
        const btVector3& arm = side == 0 ? k.m_relpos1CrossNormal : k.m_relpos2CrossNormal;
        // J M⁻¹ as Bullet forms it: the linear part times the inverse mass, the angular part times the
        // world inverse inertia (row vector times matrix)
        const btVector3 normal_m = normal * body[side]->getInvMass();
        const btVector3 arm_m = arm * body[side]->getInvInertiaTensorWorld();
        for (int a = 0; a < 3; ++a) {
          row.j[side][a] = normal[a];
          row.j[side][3 + a] = arm[a];
          row.jm[side][a] = normal_m[a];
          row.jm[side][3 + a] = arm_m[a];
        }
        touching_[static_cast<std::size_t>(sb[side])].push_back(2 * r + side);
      }
    }
    i += count;
  }

  // b and its split part, lo and hi: as Bullet fills them
  m_b.resize(n);
  m_bSplit.resize(n);
  m_b.setZero();
  m_bSplit.setZero();
  m_lo.resize(n);
  m_hi.resize(n);
  for (int i = 0; i < n; ++i) {
    const btSolverConstraint& k = *m_allConstraintPtrArray[i];
    const btScalar jac_diag = k.m_jacDiagABInv;
    if (!btFuzzyZero(jac_diag)) {
      m_b[i] = k.m_rhs / jac_diag;
      m_bSplit[i] = k.m_rhsPenetration / jac_diag;
    }
    m_lo[i] = k.m_lowerLimit;
    m_hi[i] = k.m_upperLimit;
  }

  // A's lower triangle, row by row. An element left of the row's block sums what each of the row's
  // bodies adds, the first body's part before the second's, as Bullet's walk over its two lists does.
  m_A.resize(n, n);
  m_A.setZero();
  btScalar* A = m_A.getBufferPointerWritable();
  for (int r = 0; r < n; ++r) {
    const Row& row = rows_[static_cast<std::size_t>(r)];
    btScalar* a_r = A + static_cast<std::size_t>(r) * static_cast<std::size_t>(n);
    for (int side = 0; side < 2; ++side) {
      if (row.body[side] < 0) continue;
      for (const int t : touching_[static_cast<std::size_t>(row.body[side])]) {
        const int s = t >> 1;
        if (s >= row.first) break;  // the lists are in row order: the rest are this block or later
        add_elem(a_r[s], dot6(row.jm[side], rows_[static_cast<std::size_t>(s)].j[t & 1]));
      }
    }
    // within the block, up to the diagonal: the first body's product is set (Bullet's multiply2_p8r,
    // zeros when that body is fixed), the second's added
    for (int s = row.first; s <= r; ++s) {
      const Row& other = rows_[static_cast<std::size_t>(s)];
      btScalar v = dot6(row.jm[0], other.j[0]);
      if (row.body[1] >= 0) add_elem(v, dot6(row.jm[1], other.j[1]));
      a_r[s] = v;
    }
  }
  for (int i = 0; i < n; ++i) {
    btScalar& d = A[static_cast<std::size_t>(i) * static_cast<std::size_t>(n) + static_cast<std::size_t>(i)];
    d = d + info.m_globalCfm / info.m_timeStep;
  }
  m_A.copyLowerToUpperTriangle();

  // the warm start
  m_x.resize(n);
  m_xSplit.resize(n);
  if (info.m_solverMode & SOLVER_USE_WARMSTARTING) {
    for (int i = 0; i < n; ++i) {
      m_x[i] = m_allConstraintPtrArray[i]->m_appliedImpulse;
      m_xSplit[i] = m_allConstraintPtrArray[i]->m_appliedPushImpulse;
    }
  } else {
    m_x.setZero();
    m_xSplit.setZero();
  }
  return true;
}

}  // namespace fuselab
