#include "karc/engine/optimize/kkt/kkt_solver.hpp"

#include "kkt_systems.hpp"

#include <gtest/gtest.h>

#include <random>

namespace karc::kkt {
namespace {

/// The contract: a factorisation is exact (inertia, solution) or refused. With moderate
/// slack barrier terms it must not be refused.
TEST(KktSolver, MatchesDenseSolveAndInertiaOrRefuses) {
  int refused = 0;
  for (unsigned seed = 1; seed <= 20; ++seed)
    for (double slack : {1.0, 1e6, 1e14}) {
      const Kkt k = makeKkt(12, seed, slack);
      KktSolver solver;
      ASSERT_TRUE(solver.analyse(k.n, static_cast<long>(k.a.size()), k.irn.data(), k.jcn.data(), k.multipliers));
      if (!solver.factor(k.a.data())) {
        EXPECT_GT(slack, 1e6) << "seed " << seed;
        ++refused;
        continue;
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(k.dense);
      EXPECT_EQ(solver.negativeEigenvalues(), (eig.eigenvalues().array() < 0.0).count()) << "seed " << seed;
      std::mt19937 rng(seed);
      std::uniform_real_distribution<double> U(-1.0, 1.0);
      Eigen::VectorXd b(k.n);
      for (int i = 0; i < k.n; ++i)
        b[i] = U(rng);
      Eigen::VectorXd x = b;
      solver.solve(x.data());
      const double residual = (k.dense * x - b).norm() / (k.dense.norm() * x.norm() + b.norm());
      EXPECT_LT(residual, 1e-10) << "seed " << seed << " slack " << slack;
    }
  EXPECT_LT(refused, 20);
}

TEST(KktSolver, RefusesASingularMatrix) {
  // Two identical equality rows make the matrix singular.
  const Kkt k = makeKkt(6, 3, 1.0);
  const int nx = 3 * 6 + 6 + 1, nd = 6;
  const int r0 = nx + nd + 3, r1 = nx + nd + 4; // rows (1, 0) and (1, 1)
  const Kkt s = duplicateRow(k, r0, r1);
  ASSERT_LT(Eigen::FullPivLU<Eigen::MatrixXd>(s.dense).rank(), s.n);
  KktSolver solver;
  ASSERT_TRUE(solver.analyse(s.n, static_cast<long>(s.a.size()), s.irn.data(), s.jcn.data(), s.multipliers));
  EXPECT_FALSE(solver.factor(s.a.data()));
}

TEST(KktSolver, RejectsBadStructure) {
  KktSolver solver;
  const int irn[] = {1, 3}, jcn[] = {1, 1};
  EXPECT_FALSE(solver.analyse(2, 2, irn, jcn, 1));
  EXPECT_FALSE(solver.analyse(2, 1, irn, jcn, 2));
}

TEST(KktSolver, GivesUpAfterItsDeadline) {
  const Kkt k = makeKkt(12, 1, 1.0);
  KktSolver solver;
  EXPECT_FALSE(
      solver.analyse(k.n, static_cast<long>(k.a.size()), k.irn.data(), k.jcn.data(), k.multipliers, Deadline(0.0)));
  ASSERT_TRUE(solver.analyse(k.n, static_cast<long>(k.a.size()), k.irn.data(), k.jcn.data(), k.multipliers));
  EXPECT_FALSE(solver.factor(k.a.data(), Deadline(0.0)));
  EXPECT_TRUE(solver.factor(k.a.data()));
}

} // namespace
} // namespace karc::kkt
