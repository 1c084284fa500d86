// The MA57 protocol as IPOPT 3.11's Ma57TSolverInterface drives it, with the test in IPOPT's
// place: it calls libipopt's exported ma57 wrappers, which forward to the routines the Scope
// registered (LSL_setMA57), so the registration path is tested too. Then the optimiser with
// both linear solvers.
#include "karc/engine/optimize/kkt/ma57_seam.hpp"

#include "karc/engine/optimize/optimizer.hpp"
#include "karc/engine/optimize/trajectory_nlp.hpp"
#include "kkt_systems.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

extern "C" {
void ma57id_(double *cntl, int *icntl);
void ma57ad_(int *n, int *ne, const int *irn, const int *jcn, int *lkeep, int *keep, int *iwork, int *icntl, int *info,
             double *rinfo);
void ma57bd_(int *n, int *ne, double *a, double *fact, int *lfact, int *ifact, int *lifact, int *lkeep, int *keep,
             int *iwork, int *icntl, double *cntl, int *info, double *rinfo);
void ma57cd_(int *job, int *n, double *fact, int *lfact, int *ifact, int *lifact, int *nrhs, double *rhs, int *lrhs,
             double *work, int *lwork, int *iwork, int *icntl, int *info);
}

namespace karc::kkt {
namespace {

/// The calls and arrays of one Ma57TSolverInterface (IPOPT's sizes and settings).
struct FakeIpopt {
  int n = 0, ne = 0, lkeep = 0, lfact = 0, lifact = 0;
  std::vector<int> irn, jcn, keep, iwork, ifact;
  std::vector<double> fact;
  int icntl[20] = {}, info[40] = {};
  double cntl[5] = {}, rinfo[20] = {};

  explicit FakeIpopt(const Kkt &k) : n(k.n), ne(static_cast<int>(k.a.size())), irn(k.irn), jcn(k.jcn) {
    registerWithIpopt();
    ma57id_(cntl, icntl);
    cntl[0] = 1e-6;
  }
  int analyse() {
    lkeep = 5 * n + ne + std::max(n, ne) + 42;
    keep.assign(static_cast<size_t>(lkeep), 0);
    iwork.assign(5 * static_cast<size_t>(n), 0);
    ma57ad_(&n, &ne, irn.data(), jcn.data(), &lkeep, keep.data(), iwork.data(), icntl, info, rinfo);
    lfact = std::max(1, info[8]);
    lifact = std::max(1, info[9]);
    fact.assign(static_cast<size_t>(lfact), 0.0);
    ifact.assign(static_cast<size_t>(lifact), 0);
    return info[0];
  }
  int factorise(std::vector<double> a) {
    ma57bd_(&n, &ne, a.data(), fact.data(), &lfact, ifact.data(), &lifact, &lkeep, keep.data(), iwork.data(), icntl,
            cntl, info, rinfo);
    return info[0];
  }
  int negative() const { return info[23]; }
  /// Solves for the columns of `b` (n x nrhs) in place.
  int solve(Eigen::MatrixXd &b) {
    int job = 1, nrhs = static_cast<int>(b.cols()), lrhs = n, lwork = n * nrhs;
    std::vector<double> work(static_cast<size_t>(lwork));
    ma57cd_(&job, &n, fact.data(), &lfact, ifact.data(), &lifact, &nrhs, b.data(), &lrhs, work.data(), &lwork,
            iwork.data(), icntl, info);
    return info[0];
  }
};

int negativeEigenvalues(const Kkt &k) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(k.dense);
  return static_cast<int>((eig.eigenvalues().array() < 0.0).count());
}

/// Relative residual of solving k x = b for two random right-hand sides through ma57cd.
double solveResidual(FakeIpopt &ipopt, const Kkt &k) {
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(k.n, 2);
  Eigen::MatrixXd x = b;
  EXPECT_EQ(ipopt.solve(x), 0);
  return (k.dense * x - b).norm() / (k.dense.norm() * x.norm() + b.norm());
}

TEST(Ma57Seam, FactorisesAndSolvesThroughIpoptsLoader) {
  const Kkt k = makeKkt(12, 5, 1.0);
  const Scope scope(k.multipliers, Deadline::never());
  FakeIpopt ipopt(k);
  ASSERT_EQ(ipopt.analyse(), 0);
  const Counts before = counts();
  ASSERT_EQ(ipopt.factorise(k.a), 0);
  EXPECT_EQ(counts().kktFactorisations, before.kktFactorisations + 1);
  EXPECT_EQ(counts().mumpsFactorisations, before.mumpsFactorisations);
  EXPECT_EQ(ipopt.negative(), negativeEigenvalues(k));
  EXPECT_LT(solveResidual(ipopt, k), 1e-10);
  EXPECT_FALSE(scope.deadlineHit());
}

// A matrix KktSolver refuses is reported singular (IPOPT then regularises it) four times in
// a row; the fifth goes to MUMPS, which finds this one singular too.
TEST(Ma57Seam, RefusedMatrixIsReportedSingularThenGoesToMumps) {
  const Kkt k = makeKkt(6, 3, 1.0);
  const int nx = 3 * 6 + 6 + 1, nd = 6;
  // The multipliers' diagonal is in the structure (zero here), as where IPOPT puts delta_c.
  Kkt s = duplicateRow(k, nx + nd + 3, nx + nd + 4);
  const size_t diagonal = s.a.size();
  for (int i = s.n - s.multipliers; i < s.n; ++i)
    s.add(i, i, 0.0);
  const Scope scope(s.multipliers, Deadline::never());
  FakeIpopt ipopt(s);
  ASSERT_EQ(ipopt.analyse(), 0);
  const Counts before = counts();
  for (int attempt = 0; attempt < 4; ++attempt)
    EXPECT_EQ(ipopt.factorise(s.a), 4); // MA57's "singular": IPOPT perturbs the matrix
  EXPECT_EQ(counts().mumpsFactorisations, before.mumpsFactorisations);
  EXPECT_EQ(counts().refusals, before.refusals + 4);
  EXPECT_EQ(ipopt.factorise(s.a), 4);
  EXPECT_EQ(counts().mumpsFactorisations, before.mumpsFactorisations + 1);
  // The perturbed matrix, of the same structure, is KktSolver's again.
  Kkt perturbed = s;
  for (size_t e = diagonal; e < s.a.size(); ++e) {
    perturbed.a[e] = -1e-3;
    perturbed.dense(s.irn[e] - 1, s.irn[e] - 1) -= 1e-3;
  }
  const std::vector<double> regular = perturbed.a;
  ASSERT_EQ(ipopt.factorise(regular), 0);
  EXPECT_EQ(counts().kktFactorisations, before.kktFactorisations + 1);
  EXPECT_EQ(ipopt.negative(), negativeEigenvalues(perturbed));
  EXPECT_LT(solveResidual(ipopt, perturbed), 1e-10);
}

TEST(Ma57Seam, HigherPivotToleranceMovesTheSolverObjectToMumps) {
  const Kkt k = makeKkt(10, 7, 1.0);
  const Scope scope(k.multipliers, Deadline::never());
  FakeIpopt ipopt(k);
  ASSERT_EQ(ipopt.analyse(), 0);
  ASSERT_EQ(ipopt.factorise(k.a), 0);
  const Counts before = counts();
  ipopt.cntl[0] = std::pow(1e-6, 0.75); // Ma57TSolverInterface::IncreaseQuality
  ASSERT_EQ(ipopt.factorise(k.a), 0);
  ASSERT_EQ(ipopt.factorise(k.a), 0);
  EXPECT_EQ(counts().mumpsFactorisations, before.mumpsFactorisations + 2);
  EXPECT_EQ(counts().kktFactorisations, before.kktFactorisations);
  EXPECT_EQ(ipopt.negative(), negativeEigenvalues(k));
  EXPECT_LT(solveResidual(ipopt, k), 1e-10);
}

TEST(Ma57Seam, SolverObjectsKeepTheirOwnFactors) {
  const Kkt a = makeKkt(8, 11, 1.0), b = makeKkt(9, 12, 1e3);
  const Scope scope(a.multipliers, Deadline::never());
  FakeIpopt first(a), second(b);
  ASSERT_EQ(first.analyse(), 0);
  ASSERT_EQ(second.analyse(), 0);
  ASSERT_EQ(first.factorise(a.a), 0);
  // KktSolver refuses the badly scaled one: reported singular four times, then MUMPS's.
  for (int attempt = 0; attempt < 4; ++attempt)
    ASSERT_EQ(second.factorise(b.a), 4);
  ASSERT_EQ(second.factorise(b.a), 0);
  EXPECT_LT(solveResidual(first, a), 1e-10);
  EXPECT_LT(solveResidual(second, b), 1e-10);
}

TEST(Ma57Seam, CallsOutsideAScopeFail) {
  const Kkt k = makeKkt(4, 1, 1.0);
  FakeIpopt ipopt(k);
  EXPECT_LT(ipopt.analyse(), 0);
  EXPECT_LT(ipopt.factorise(k.a), 0);
}

TEST(Ma57Seam, PassedDeadlineStopsTheAnalysis) {
  const Kkt k = makeKkt(12, 2, 1.0);
  const Scope scope(k.multipliers, Deadline(0.0));
  FakeIpopt ipopt(k);
  EXPECT_LT(ipopt.analyse(), 0);
  EXPECT_LT(ipopt.factorise(k.a), 0);
  EXPECT_TRUE(scope.deadlineHit());
}

/// The optimiser with KktSolver and with IPOPT's MUMPS: the same problems solved, to within
/// IPOPT's tolerance; KktSolver did the factorisations.
TEST(Ma57Seam, OptimiserAgreesWithMumps) {
  Environment env;
  env.dim = 2;
  env.min = {0, 0, 0};
  env.max = {5, 5, 0};
  for (const auto &[x, y, h] : {std::array<double, 3>{2.5, 2.5, 0.4}, {1.2, 1.0, 0.3}, {3.8, 4.0, 0.3}}) {
    Obstacle o;
    o.center = {x, y, 0};
    o.half = {h, h, 0};
    env.obstacles.push_back(o);
  }
  struct Case {
    const char *model;
    Eigen::Vector3d start, goal;
    int steps;
  };
  for (const Case &k :
       {Case{"unicycle1", {0.5, 2.5, 0}, {2.9, 3.4, 0}, 60}, Case{"unicycle2", {0.5, 2.5, 0}, {2.0, 3.0, 0}, 70},
        Case{"double_integrator", {1.0, 2.5, 0}, {2.5, 3.3, 0}, 50}}) {
    const Model &m = *makeModel(k.model);
    OptimizeProblem p;
    p.env = &env;
    p.query.model = &m;
    p.query.radius = m.radius();
    p.query.start = m.restState(k.start, 0.0);
    p.query.goal = m.restState(k.goal, 0.0);
    p.query.goalTolerance = 0.2;
    p.steps = k.steps;
    p.beta = 0.1;
    detail::SolverOptions kktOptions, mumpsOptions;
    kktOptions.linearSolver = detail::LinearSolver::Kkt;
    mumpsOptions.linearSolver = detail::LinearSolver::Mumps;
    const Counts before = counts();
    const OptimizeResult withKkt = detail::optimizeTrajectory(p, kktOptions);
    EXPECT_GT(counts().kktFactorisations, before.kktFactorisations) << k.model;
    const OptimizeResult withMumps = detail::optimizeTrajectory(p, mumpsOptions);
    ASSERT_TRUE(withKkt.success) << k.model << ": " << withKkt.status;
    ASSERT_TRUE(withMumps.success) << k.model << ": " << withMumps.status;
    EXPECT_NEAR(withKkt.objective, withMumps.objective, 1e-3 * std::abs(withMumps.objective)) << k.model;
  }
}

} // namespace
} // namespace karc::kkt
