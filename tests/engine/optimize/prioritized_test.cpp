#include "karc/engine/optimize/prioritized.hpp"

#include "engine/optimize/straight_robot.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace karc {
namespace {

/// Three unicycles crossing the middle of an empty 6 x 6 field, each with a straight warm start.
PrioritizedProblem crossing(const Environment &env) {
  PrioritizedProblem p;
  p.env = &env;
  for (const auto &r : {test::straightUnicycle(0.5, 3, 5.5, 3), test::straightUnicycle(3, 0.5, 3, 5.5),
                        test::straightUnicycle(0.8, 0.8, 5.2, 5.2)}) {
    p.robots.push_back(r.query);
    p.steps.push_back(stepsForWarmStart(*r.query.model, r.warm.size()));
    p.warm.push_back(r.warm);
  }
  return p;
}

Environment field() {
  Environment env;
  env.min = {0, 0, 0};
  env.max = {6, 6, 0};
  return env;
}

// A robot parked 0.5 m beside another's goal, nearer than the timed corridor's 0.05 m
// margin allows anywhere in its goal region but not nearer than the optimiser's 0.02 m:
// the timed warm start rests on the far side (the goal is not taken), and the plan passes
// the checker.
TEST(Prioritized, ReachesAGoalBesideAParkedRobot) {
  const Environment env = field();
  const test::StraightRobot r = test::straightUnicycle(1, 3, 5, 3);
  const Model &m = *r.query.model;
  Trajectory parked;
  parked.states = {m.restState({5, 3.5, 0}, 0.0)};
  test::expectPlannedBesideAndChecked(env, r.query, r.warm, m, parked);
}

TEST(Prioritized, OrderMemoSharesPrefixesWithoutChangingAnswers) {
  const Environment env = field();
  PrioritizedProblem a = crossing(env), b = crossing(env);
  a.order = {0, 1, 2};
  b.order = {0, 2, 1};
  const PrioritizedResult plainA = prioritizedOptimize(a), plainB = prioritizedOptimize(b);
  ASSERT_TRUE(plainA.success && plainB.success) << plainA.status << " / " << plainB.status;

  OrderMemo memo;
  const PrioritizedResult memoA = prioritizedOptimize(a, &memo), memoB = prioritizedOptimize(b, &memo);
  ASSERT_TRUE(memoA.success && memoB.success);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(memoA.trajs[i].states, plainA.trajs[i].states);
    EXPECT_EQ(memoB.trajs[i].states, plainB.trajs[i].states);
  }
  // Robot 0 (the common prefix) was optimised once.
  EXPECT_EQ(memoA.optimizations, plainA.optimizations);
  EXPECT_LT(memoB.optimizations, plainB.optimizations);

  // Concurrent askers of the same prefixes get the same answers.
  OrderMemo shared;
  PrioritizedResult t1, t2;
  std::thread th1([&] { t1 = prioritizedOptimize(a, &shared); });
  std::thread th2([&] { t2 = prioritizedOptimize(b, &shared); });
  th1.join();
  th2.join();
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(t1.trajs[i].states, plainA.trajs[i].states);
    EXPECT_EQ(t2.trajs[i].states, plainB.trajs[i].states);
  }
}

} // namespace
} // namespace karc
