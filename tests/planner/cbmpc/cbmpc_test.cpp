// CB-MPC end to end on real scenarios, every answer judged by the checker, and its
// optimiser low level under a constraint.
#include "karc/planner/cbmpc/cbmpc.hpp"

#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"
#include "karc/scenario/scenarios.hpp"

#include "planner/cbs/low_level_checks.hpp"
#include "planner/plan_helpers.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

// 300 s, far above the solve times: the 4-robot open cross takes 34 s alone on the 2-core
// machine (both threads) and ran out of 120 s beside the rest of the suite.
PlanResult plan(const Instance &inst, int threads = 2, unsigned seed = 1) {
  return test::planWith("cbmpc", inst, test::planOptions(300, seed, threads));
}

TEST(Cbmpc, OpenCross2) {
  const Instance inst = makeScenario("open-cross", 2, "unicycle1");
  const PlanResult r = plan(inst);
  test::expectCbsAnswer(inst, r);
  EXPECT_GE(r.stats["conflicts_found"].get<int>(), 1);
}

// All four robots meet at the centre: conflict avoidance (replans clear of the other
// robots' trajectories) and the cost tie-break take the search to an answer.
TEST(Cbmpc, OpenCross4) {
  const Instance inst = makeScenario("open-cross", 4, "unicycle1");
  const PlanResult r = plan(inst);
  KARC_SKIP_UNSOLVED_IF_SANITIZED(r);
  test::expectCbsAnswer(inst, r);
  EXPECT_GE(r.stats["replans_clear_of_all"].get<int>(), 1);
}

// Among the cluttered cross's obstacles the receding-horizon replans from the current
// trajectory fail (the constraint's keep-outs push the optimiser into a wall); warm starts
// timed around the constraints solve it.
TEST(Cbmpc, ClutteredCross2) {
  const Instance inst = makeScenario("cluttered-cross", 2, "unicycle1");
  const PlanResult r = plan(inst);
  test::expectCbsAnswer(inst, r);
  EXPECT_GE(r.stats["replans_timed"].get<int>(), 1);
}

TEST(Cbmpc, Swap2UnicycleSphere) {
  const Instance inst = test::dbcbsInstance("swap2_unicycle_sphere");
  test::expectCbsAnswer(inst, plan(inst));
}

TEST(Cbmpc, SameAnswerAtAnyThreadCount) {
  const Instance inst = makeScenario("open-cross", 2, "unicycle1");
  test::expectSameAnswer(plan(inst, 1), plan(inst, 2));
}

// The 8-robot open cross is not solved in 2 s: guides, optimisations and the search all
// stop at the time limit.
TEST(Cbmpc, EndsOnTime) {
  test::expectEndsOnTime("cbmpc", makeScenario("open-cross", 8, "unicycle1"), test::planOptions(2, 1, 2));
}

TEST(Cbmpc, ConstraintChangesTheOptimisedTrajectory) {
  const Instance inst = makeScenario("open-cross", 2, "unicycle1");
  const auto guides = planGuides(inst, 1, Deadline(10.0), 1);
  const auto low = makeCbmpcLowLevel(inst, guides);
  test::ConstraintReplan r;
  test::expectConstraintChangesAnswer(inst, *low, &r);
  if (HasFatalFailure())
    return;
  // The replan holds the trajectory until a second before the constraint.
  const Trajectory &first = r.first, &second = r.second;
  size_t held = 0;
  for (double t = 0.0; held < first.steps() && t + first.durations[held] <= r.constraint.keepOut.start() - 1.0; ++held)
    t += first.durations[held];
  ASSERT_GT(held, 0u);
  ASSERT_GT(second.states.size(), held);
  for (size_t k = 0; k <= held; ++k)
    EXPECT_EQ(second.states[k], first.states[k]) << k;
  EXPECT_EQ(low->stats()["replans_from_prefix"].get<int>(), 1);
}

// Given the other robots' motions, a replan keeps clear of them as well as of its constraint.
TEST(Cbmpc, ReplanAvoidsTheOtherRobots) {
  const Instance inst = makeScenario("open-cross", 4, "unicycle1");
  const auto guides = planGuides(inst, 1, Deadline(10.0), 1);
  const auto low = makeCbmpcLowLevel(inst, guides);
  std::vector<Motion> motions;
  std::vector<Trajectory> first;
  for (int i = 0; i < 4; ++i) {
    auto t = low->plan({i}, {}, {}, {}, Deadline(30.0));
    ASSERT_TRUE(t);
    first.push_back(t->front());
    const RobotSpec &r = inst.robots[static_cast<size_t>(i)];
    motions.push_back(motionOf(*r.model, t->front(), r.radius));
  }
  // Robot 1 (east to west) meets robot 3 (north to south) at the centre, and robots 0 and 2.
  const auto c = firstConflict(motions[1], motions[3]);
  ASSERT_TRUE(c);
  const Constraint k = constraintFor(1, motions[1], 3, motions[3], *c);
  ASSERT_TRUE(firstConflict(motions[1], motions[0]) && firstConflict(motions[1], motions[2]));
  const auto second = low->plan({1}, {&k}, {&first[1]}, {&motions[0], &motions[2], &motions[3]}, Deadline(60.0));
  ASSERT_TRUE(second);
  EXPECT_TRUE(checkTrajectory(inst.env, queryOf(inst, 1), second->front()).empty());
  const Motion after = motionOf(*inst.robots[1].model, second->front(), inst.robots[1].radius);
  for (int j : {0, 2, 3})
    EXPECT_FALSE(firstConflict(after, motions[static_cast<size_t>(j)])) << "robot " << j;
  EXPECT_EQ(low->stats()["replans_clear_of_all"].get<int>(), 1);
}

} // namespace
} // namespace karc
