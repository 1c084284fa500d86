// Sparse symmetric indefinite LDL^T for IPOPT's primal-dual (KKT) systems, used in place of
// MUMPS where it can (ma57_seam.cpp; docs/optimizer.md). IPOPT orders its augmented system
// as [primal variables and slacks; constraint multipliers]. Every multiplier is paired with
// one primal neighbour (its slack, or the next state x_{k+1} of a dynamics row); each pair
// is a 2x2 pivot block [[h, b], [b, c]] that stays nonsingular whatever the Hessian h does,
// which is what makes a static (analysis-time) pivot order safe for these systems. Pairs and
// single nodes are ordered by minimum degree, dense primal nodes (the step dt, coupled to
// every knot) last. Block LDL^T gives the exact inertia (Sylvester's law). factor() refuses
// (returns false) on tiny pivots or large growth; the caller then uses MUMPS. Both the
// analysis and the factorisation give up (return false) once their deadline has passed.
#pragma once

#include "karc/util/deadline.hpp"

#include <array>
#include <vector>

namespace karc::kkt {

class KktSolver {
public:
  /// Structure: n nodes, nz entries (1-based rows/columns, either triangle, duplicates are
  /// summed); the last `multipliers` nodes are constraint multipliers. False when unusable
  /// or when `deadline` passes first.
  bool analyse(int n, long nz, const int *irn, const int *jcn, int multipliers,
               const Deadline &deadline = Deadline::never());
  /// Numeric factorisation of the entry values (in the analysed order); false when refused
  /// or when `deadline` passes first.
  bool factor(const double *a, const Deadline &deadline = Deadline::never());
  /// Negative eigenvalues of the last factorised matrix.
  int negativeEigenvalues() const { return negative_; }
  /// rhs <- A^-1 rhs with the last factorisation.
  void solve(double *rhs);

private:
  struct Super {
    int first = 0; ///< position of its first node
    int size = 1;  ///< 1 or 2 nodes
  };
  struct Update {
    int from;   ///< earlier supernode K
    int offset; ///< index in rows_[K] of this supernode's first node
  };
  struct Assemble {
    long entry; ///< index into the value array
    int column; ///< 0 or 1 within the supernode
    int row;    ///< position
  };

  int n_ = 0;
  long nz_ = 0;
  std::vector<int> nodeAt_; ///< position -> node
  std::vector<Super> supers_;
  std::vector<std::vector<int>> rows_;      ///< per supernode: positions below its block, sorted
  std::vector<std::vector<double>> lower_;  ///< per supernode: L values, row-major (rows x size)
  std::vector<std::array<double, 4>> d_;    ///< per supernode: D block (row-major 2x2)
  std::vector<std::array<double, 4>> dinv_; ///< its inverse
  std::vector<std::vector<Update>> updates_;
  std::vector<std::vector<Assemble>> assemble_;
  std::vector<double> work_; ///< 2 columns per position
  std::vector<double> y_;
  int negative_ = 0;
};

} // namespace karc::kkt
