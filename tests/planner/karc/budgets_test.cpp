// K-ARC's wall-clock sub-budgets (docs/karc.md, "Determinism"): an ordinary run ends every
// step on its work limit, so a machine with more time per step gives the same answer; a
// budget that does decide is counted in the stats (budgets_reached).
#include "karc/planner/karc/karc.hpp"
#include "karc/scenario/scenarios.hpp"

#include "planner/plan_helpers.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

/// Every wall-clock sub-budget of K-ARC (not the run's time limit) times `f`.
KarcParams budgetsTimes(double f) {
  KarcParams p;
  p.budget.guideMinimum *= f;
  p.optimizeBudget *= f;
  p.rrtBudget *= f;
  p.groupGuideBudget *= f;
  p.prioritizedBudget *= f;
  p.decoupledPerRobot *= f;
  p.compositePerRobot *= f;
  return p;
}

void expectNoBudgetReached(const PlanResult &r) {
  for (const auto &[step, n] : r.stats["budgets_reached"].items())
    EXPECT_EQ(n.get<int>(), 0) << step;
}

// Open cross 4: a conflict, solved as a subproblem by the prioritised level. Ten times the
// time for every step (a machine ten times as fast) gives the same trajectories.
TEST(KarcBudgets, AnOrdinaryRunEndsOnWorkNotOnTheClock) {
  const Instance inst = makeScenario("open-cross", 4, "unicycle1");
  const PlanOptions o = test::planOptions(300, 1, 2);
  const PlanResult usual = makeKarcPlanner()->solve(inst, o);
  const PlanResult roomy = makeKarcPlanner(budgetsTimes(10.0))->solve(inst, o);
  test::expectAccepted(inst, usual);
  test::expectAccepted(inst, roomy);
  EXPECT_GE(usual.stats["conflicts_found"].get<int>(), 1);
  expectNoBudgetReached(usual);
  expectNoBudgetReached(roomy);
  test::expectSameAnswer(usual, roomy);
}

// A robot alone whose optimisations get no time at all: every window's optimisation ends on
// its budget, which the stats count, and the RRT fallback's answer still passes the checker.
TEST(KarcBudgets, AReachedBudgetIsCounted) {
  Instance inst = makeScenario("open-cross", 4, "unicycle1");
  inst.robots.resize(1);
  KarcParams p;
  p.optimizeBudget = 1e-9;
  PlanOptions o = test::planOptions(300, 1, 1);
  o.replanSlowest = false; // it plans within the run's deadline, not optimizeBudget
  const PlanResult r = makeKarcPlanner(p)->solve(inst, o);
  test::expectAccepted(inst, r);
  EXPECT_GE(r.stats["budgets_reached"]["optimize"].get<int>(), 1);
  EXPECT_EQ(r.stats["budgets_reached"]["optimize"].get<int>(), r.stats["segments"].get<int>());
}

} // namespace
} // namespace karc
