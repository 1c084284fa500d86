#include "karc/engine/optimize/prioritized.hpp"

#include "engine/optimize/straight_robot.hpp"

#include <gtest/gtest.h>

#include <atomic>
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

/// A 0.5 x 0.25 m box unicycle at rest heading +x, with its straight warm start.
test::StraightRobot boxUnicycle(double x0, double y0, double x1, double y1) {
  test::StraightRobot r = test::straightUnicycle(x0, y0, x1, y1);
  r.query.model = makeModel("unicycle_first_order_0").get();
  r.query.footprint = r.query.model->footprint();
  r.query.radius = r.query.model->radius();
  return r;
}

// Two box unicycles start nose to tail 0.056 m apart (db-CBS gen_p10_n16_0, robots 4 and
// 15): their cover discs overlap at the start though the boxes do not. Before the keep-out
// discs were shrunk there (keepOutDiscs) and the exact footprints judged them
// (firstFootprintConflict), the robot behind failed at t = 0 in every priority order; now
// it follows the one ahead, and the checker accepts the plan.
TEST(Prioritized, BoxesStartingNoseToTailCloserThanTheirCoverDiscs) {
  const Environment env = field();
  const test::StraightRobot front = boxUnicycle(1.556, 3, 4.5, 3), rear = boxUnicycle(1, 3, 3.5, 3);
  PrioritizedProblem p;
  p.env = &env;
  for (const test::StraightRobot *r : {&front, &rear}) {
    p.robots.push_back(r->query);
    p.warm.push_back(r->warm);
    p.steps.push_back(stepsForWarmStart(*r->query.model, r->warm.size()));
  }
  p.order = {0, 1};
  const PrioritizedResult res = prioritizedOptimize(p);
  ASSERT_TRUE(res.success) << res.status;
  Instance inst;
  inst.env = env;
  for (const test::StraightRobot *r : {&front, &rear}) {
    RobotSpec s;
    s.model = makeModel("unicycle_first_order_0");
    s.footprint = r->query.footprint;
    s.radius = r->query.radius;
    s.start = r->query.start;
    s.goal = r->query.goal;
    inst.robots.push_back(s);
  }
  Solution sol;
  sol.result = res.trajs;
  sol.solved = true;
  const CheckReport rep = checkSolution(inst, sol);
  EXPECT_TRUE(rep.valid()) << describe(rep.violations.front());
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

// An order called off (its deadline's stop flag set) leaves a cut-short prefix in the memo;
// the next order asking for it computes it anew and gets the answer it gets alone.
TEST(Prioritized, OrderMemoRecomputesWhatAStoppedOrderLeft) {
  const Environment env = field();
  PrioritizedProblem a = crossing(env), b = crossing(env);
  a.order = {0, 1, 2};
  b.order = {0, 2, 1};
  const PrioritizedResult plainB = prioritizedOptimize(b);
  ASSERT_TRUE(plainB.success) << plainB.status;

  OrderMemo memo;
  const std::atomic<bool> stop{true};
  a.deadline = Deadline::never().stoppable(&stop);
  EXPECT_FALSE(prioritizedOptimize(a, &memo).success);
  const PrioritizedResult memoB = prioritizedOptimize(b, &memo);
  ASSERT_TRUE(memoB.success) << memoB.status;
  for (size_t i = 0; i < 3; ++i)
    EXPECT_EQ(memoB.trajs[i].states, plainB.trajs[i].states);
  EXPECT_EQ(memoB.optimizations, plainB.optimizations); // robot 0 optimised again
}

// A robot parked on another's goal for 75 s, then leaving (the others in a window widened
// to the whole problem drive on for minutes). With the 60 s horizon the timed warm start
// finds the goal taken beyond it; with a horizon long enough to wait, the robot waits in
// front of its goal, its 760-odd steps are optimised in pieces, and the checker accepts
// the plan of the two.
TEST(Prioritized, WaitsBeyondOnePieceWhereTheHorizonAllows) {
  const Environment env = field();
  const test::StraightRobot r = test::straightUnicycle(1, 3, 4, 3);
  const Model &m = *r.query.model;
  Trajectory parked;
  parked.states = {m.restState({4, 3, 0}, 0.0)};
  for (int k = 0; k < 750; ++k)
    parked.push(m, Vec::Zero(2), kMaxStepDuration);
  for (int k = 0; k < 32; ++k)
    parked.push(m, vec({0.5, 0.0}), kMaxStepDuration);
  const PrioritizedResult within60s = prioritizedOptimize(test::besideProblem(env, r.query, r.warm, m, parked));
  ASSERT_FALSE(within60s.success);
  EXPECT_NE(within60s.status.find("beyond the search horizon"), std::string::npos) << within60s.status;

  PrioritizedResult res;
  test::expectPlannedBesideAndChecked(env, r.query, r.warm, m, parked, 1000, &res);
  EXPECT_GT(res.trajs.at(0).duration(), 75.0);
  EXPECT_GT(res.optimizations, 3); // in pieces of kPrioritizedPieceSteps
}

} // namespace
} // namespace karc
