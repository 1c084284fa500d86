// CB-MPC end to end on real scenarios, every answer judged by the checker, and its
// optimiser low level under a constraint.
#include "karc/planner/cbmpc/cbmpc.hpp"

#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"
#include "karc/scenario/scenarios.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

PlanResult plan(const Instance &inst, int threads = 2, unsigned seed = 1) {
  auto planner = makePlanner("cbmpc");
  EXPECT_NE(planner, nullptr);
  PlanOptions o;
  o.timeLimit = 120;
  o.seed = seed;
  o.threads = threads;
  return planner->solve(inst, o);
}

void expectSolved(const Instance &inst, const PlanResult &r) {
  ASSERT_TRUE(r.solution.solved) << r.stats.dump();
  const CheckReport rep = checkSolution(inst, r.solution);
  EXPECT_TRUE(rep.valid()) << (rep.valid() ? "" : describe(rep.violations.front()));
  EXPECT_NEAR(r.solution.cost, rep.cost, 1e-9);
  for (const char *k : {"runtime", "cost", "makespan", "conflicts_found", "conflicts_resolved", "ct_nodes_expanded",
                        "low_level_calls", "phases"})
    EXPECT_TRUE(r.stats.contains(k)) << k;
}

TEST(Cbmpc, OpenCross2) {
  const Instance inst = makeScenario("open-cross", 2, "unicycle1");
  const PlanResult r = plan(inst);
  expectSolved(inst, r);
  EXPECT_GE(r.stats["conflicts_found"].get<int>(), 1);
}

TEST(Cbmpc, Swap2UnicycleSphere) {
  const Instance inst = loadInstance(std::string(KARC_DATA_DIR) + "/instances/dbcbs/swap2_unicycle_sphere.yaml");
  expectSolved(inst, plan(inst));
}

TEST(Cbmpc, SameAnswerAtAnyThreadCount) {
  const Instance inst = makeScenario("open-cross", 2, "unicycle1");
  const PlanResult a = plan(inst, 1), b = plan(inst, 2);
  ASSERT_TRUE(a.solution.solved && b.solution.solved);
  for (size_t i = 0; i < inst.robots.size(); ++i)
    EXPECT_EQ(a.solution.result[i].states, b.solution.result[i].states);
}

TEST(Cbmpc, ConstraintChangesTheOptimisedTrajectory) {
  const Instance inst = makeScenario("open-cross", 2, "unicycle1");
  const auto guides = planGuides(inst, 1, Deadline(10.0), 1);
  const auto low = makeCbmpcLowLevel(inst, guides);
  const auto first = low->plan({0}, {}, {}, Deadline(30.0));
  ASSERT_TRUE(first);
  const RobotSpec &r = inst.robots[0];
  const Motion before = motionOf(*r.model, first->front(), r.radius);
  const double mid = 0.5 * before.end();
  Constraint c;
  c.robot = 0;
  c.other = 1;
  c.keepOut.pos = {before.at(mid), before.at(mid)};
  c.keepOut.times = {mid - 1.0, mid + 1.0};
  c.keepOut.radius = inst.robots[1].radius;
  ASSERT_TRUE(firstConflict(before, c.keepOut, c.keepOut.start(), c.keepOut.end()));
  const auto second = low->plan({0}, {&c}, {&first->front()}, Deadline(30.0));
  ASSERT_TRUE(second);
  EXPECT_TRUE(checkTrajectory(inst.env, queryOf(inst, 0), second->front()).empty());
  const Motion after = motionOf(*r.model, second->front(), r.radius);
  EXPECT_FALSE(firstConflict(after, c.keepOut, c.keepOut.start(), c.keepOut.end()));
}

} // namespace
} // namespace karc
