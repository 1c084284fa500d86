// IPOPT-like KKT systems for the KktSolver and MA57 seam tests.
#pragma once

#include <Eigen/Dense>

#include <random>
#include <utility>
#include <vector>

namespace karc::kkt {

/// An IPOPT-like augmented system [W + Sx, 0, Jc^T, Jd^T; 0, Ss, 0, -I; Jc, 0, 0, 0; Jd, -I, 0, 0]
/// for a chain of `stages` states of size 3 with one control each and a dense last variable
/// (like dt), as triplets (lower triangle, diagonal entries given twice, 1-based).
struct Kkt {
  int n = 0, multipliers = 0;
  std::vector<int> irn, jcn;
  std::vector<double> a;
  Eigen::MatrixXd dense;

  void add(int i, int j, double v) {
    if (i < j)
      std::swap(i, j);
    irn.push_back(i + 1);
    jcn.push_back(j + 1);
    a.push_back(v);
    dense(i, j) += v;
    if (i != j)
      dense(j, i) += v;
  }
};

inline Kkt makeKkt(int stages, unsigned seed, double slackScale) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const int nx = 3 * stages + stages + 1; // states, controls, dt
  const int nd = stages;                  // one inequality per stage
  const int nc = 3 * stages;              // dynamics rows
  Kkt k;
  k.n = nx + nd + nc + nd;
  k.multipliers = nc + nd;
  k.dense = Eigen::MatrixXd::Zero(k.n, k.n);
  auto state = [&](int s, int i) { return 3 * s + i; };
  auto control = [&](int s) { return 3 * stages + s; };
  const int dt = nx - 1;
  for (int v = 0; v < nx; ++v) {
    k.add(v, v, U(rng) + 0.2);          // Hessian diagonal, indefinite
    k.add(v, v, 1e-2 * (1.0 + U(rng))); // barrier term
  }
  for (int s = 0; s < stages; ++s) {
    k.add(state(s, 0), state(s, 2), U(rng));
    k.add(dt, state(s, 2), U(rng));
    k.add(dt, control(s), U(rng));
  }
  for (int s = 0; s < stages; ++s) {
    const int sl = nx + s;
    k.add(sl, sl, slackScale * (1.0 + U(rng)));
  }
  // Dynamics rows: x_{s+1} - x_s - f dt (x_0 fixed, so stage 0 has no previous state).
  for (int s = 0; s < stages; ++s)
    for (int i = 0; i < 3; ++i) {
      const int row = nx + nd + 3 * s + i;
      k.add(row, state(s, i), 1.0);
      if (s > 0) {
        k.add(row, state(s - 1, i), -1.0 + 0.1 * U(rng));
        k.add(row, state(s - 1, 2), 0.3 * U(rng));
      }
      k.add(row, control(s), U(rng));
      k.add(row, dt, U(rng));
    }
  // Inequalities at each stage: J_d x - s = 0.
  for (int s = 0; s < stages; ++s) {
    const int row = nx + nd + nc + s;
    k.add(row, state(s, 0), U(rng));
    k.add(row, state(s, 1), U(rng));
    k.add(row, nx + s, -1.0);
  }
  return k;
}

/// `k` with its equality row r1 replaced by a copy of row r0: a singular matrix.
inline Kkt duplicateRow(const Kkt &k, int r0, int r1) {
  Kkt s;
  s.n = k.n;
  s.multipliers = k.multipliers;
  s.dense = Eigen::MatrixXd::Zero(k.n, k.n);
  for (size_t e = 0; e < k.a.size(); ++e) {
    const int i = k.irn[e] - 1, j = k.jcn[e] - 1;
    if (i != r1 && j != r1)
      s.add(i, j, k.a[e]);
    if (i == r0 && j != r0)
      s.add(r1, j, k.a[e]);
  }
  s.add(r1, r1, 0.0);
  return s;
}

} // namespace karc::kkt
