// K-CBS end to end (both low levels) on real scenarios, every answer judged by the checker,
// and its low level under a constraint.
#include "karc/planner/kcbs/kcbs.hpp"

#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"
#include "karc/scenario/scenarios.hpp"

#include "planner/cbs/low_level_checks.hpp"
#include "planner/plan_helpers.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

PlanResult plan(const Instance &inst, const std::string &lowLevel = "sipp", int threads = 2, unsigned seed = 1,
                int mergeBound = 0, double focal = 1.0) {
  PlanOptions o = test::planOptions(120, seed, threads);
  o.kcbsLowLevel = lowLevel;
  o.mergeBound = mergeBound;
  o.focal = focal;
  return test::planWith("kcbs", inst, o);
}

TEST(Kcbs, OpenCross2) {
  const Instance inst = makeScenario("open-cross", 2, "unicycle1");
  const PlanResult r = plan(inst);
  test::expectCbsAnswer(inst, r);
  EXPECT_GE(r.stats["conflicts_found"].get<int>(), 1); // the two robots swap along one lane
}

TEST(Kcbs, OpenCross4) {
  const Instance inst = makeScenario("open-cross", 4, "unicycle1");
  test::expectCbsAnswer(inst, plan(inst));
}

// Plain best-first CBS does not finish the 8-robot open cross in minutes (node costs rise
// by fractions of a second per constraint); the focal list goes deep where few pairs conflict.
TEST(Kcbs, OpenCross8WithFocal) {
  const Instance inst = makeScenario("open-cross", 8, "unicycle1");
  test::expectCbsAnswer(inst, plan(inst, "sipp", 2, 1, 0, 1.5));
}

// Plain best-first CBS with bypasses: on seed 2 children that cost no more and conflict less
// replace their parents' trajectories, and the 8-robot open cross is solved.
TEST(Kcbs, OpenCross8BestFirstWithBypass) {
  const Instance inst = makeScenario("open-cross", 8, "unicycle1");
  const PlanResult r = plan(inst, "sipp", 2, 2);
  test::expectCbsAnswer(inst, r);
  EXPECT_GT(r.stats["bypasses"].get<int>(), 0);
}

// Conflict avoidance: a replan's first query keeps clear of the other robots' current motions,
// so children start with fewer conflicts; seed 1 went unsolved in 120 s without it.
TEST(Kcbs, OpenCross8BestFirstAvoidsTheOthers) {
  const Instance inst = makeScenario("open-cross", 8, "unicycle1");
  const PlanResult r = plan(inst, "sipp", 2, 1);
  test::expectCbsAnswer(inst, r);
  EXPECT_GT(r.stats["replans_clear_of_all"].get<int>(), 0);
}

TEST(Kcbs, Swap2UnicycleSphere) {
  const Instance inst = test::dbcbsInstance("swap2_unicycle_sphere");
  test::expectCbsAnswer(inst, plan(inst));
}

TEST(Kcbs, SameAnswerAtAnyThreadCount) {
  const Instance inst = makeScenario("open-cross", 4, "unicycle1");
  const PlanResult a = plan(inst, "sipp", 1), b = plan(inst, "sipp", 2);
  test::expectSameAnswer(a, b);
  EXPECT_EQ(a.stats["ct_nodes_expanded"], b.stats["ct_nodes_expanded"]);
}

// The 16-robot open cross is not solved in 2 s: the search, the low-level trees and the
// constraint tree's nodes (tens of thousands in a long run, freed when the search ends) must
// all be done within the time limit.
TEST(Kcbs, EndsOnTime) {
  const Instance inst = makeScenario("open-cross", 16, "unicycle1");
  for (const char *low : {"sipp", "rrt"}) {
    PlanOptions o = test::planOptions(2, 1, 2);
    o.kcbsLowLevel = low;
    test::expectEndsOnTime("kcbs", inst, o);
  }
}

TEST(KcbsRrt, OpenCross2) {
  const Instance inst = makeScenario("open-cross", 2, "unicycle1");
  test::expectCbsAnswer(inst, plan(inst, "rrt"));
}

TEST(KcbsRrt, OpenCross4) {
  const Instance inst = makeScenario("open-cross", 4, "unicycle1");
  test::expectCbsAnswer(inst, plan(inst, "rrt"));
}

TEST(KcbsRrt, Swap2UnicycleSphere) {
  const Instance inst = test::dbcbsInstance("swap2_unicycle_sphere");
  test::expectCbsAnswer(inst, plan(inst, "rrt"));
}

// The quadrotor's goal region (0.5 in the 12-D state: near hover) is reached by the
// kinodynamic RRT's feedback steering (engine/kinorrt/feedback.hpp).
TEST(Kcbs, QuadrotorCross2) {
  const Instance inst = makeScenario("quadrotor-cross", 2, "quadrotor");
  test::expectCbsAnswer(inst, plan(inst));
}

TEST(KcbsRrt, QuadrotorCross2) {
  const Instance inst = makeScenario("quadrotor-cross", 2, "quadrotor");
  test::expectCbsAnswer(inst, plan(inst, "rrt"));
}

TEST(Kcbs, QuadrotorCross4SameAnswerAtAnyThreadCount) {
  const Instance inst = makeScenario("quadrotor-cross", 4, "quadrotor");
  const PlanResult a = plan(inst, "sipp", 1, 2), b = plan(inst, "sipp", 2, 2);
  test::expectCbsAnswer(inst, a);
  test::expectSameAnswer(a, b);
}

// With a merge bound of 1 the first conflict of a pair merges it: the pair is planned by
// the composite RRT, and the answer is still checked.
TEST(KcbsRrt, MergeBoundMergesThePair) {
  const Instance inst = makeScenario("open-cross", 2, "unicycle1");
  const PlanResult r = plan(inst, "rrt", 2, 1, 1);
  test::expectCbsAnswer(inst, r);
  EXPECT_EQ(r.stats["merges"].get<int>(), 1);
}

// A keep-out on the robot's unconstrained trajectory: the replan avoids it, the first plan did not.
void expectConstraintChangesReplan(const std::string &kind) {
  const Instance inst = makeScenario("open-cross", 2, "unicycle1");
  const auto low = makeKcbsLowLevel(inst, kind, 3);
  test::expectConstraintChangesAnswer(inst, *low);
}

TEST(Kcbs, ConstraintChangesTheTreeQuery) { expectConstraintChangesReplan("sipp"); }
TEST(KcbsRrt, ConstraintChangesTheReplan) { expectConstraintChangesReplan("rrt"); }

} // namespace
} // namespace karc
