#include "karc/engine/optimize/routes.hpp"

#include "karc/check/checker.hpp"
#include "karc/engine/guide/guide.hpp"
#include "karc/engine/optimize/optimizer.hpp"
#include "karc/scenario/scenarios.hpp"

#include "engine/optimize/straight_robot.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

/// Every robot of `inst` from its start to its goal along its own guide.
RouteProblem routesOf(const Instance &inst) {
  RouteProblem p;
  p.env = &inst.env;
  const auto guides = planGuides(inst, 1, Deadline(60.0), 2);
  for (size_t i = 0; i < inst.robots.size(); ++i) {
    p.robots.push_back(queryOf(inst, static_cast<int>(i)));
    EXPECT_TRUE(guides[i].has_value());
    p.warm.push_back(guides[i]->states);
  }
  return p;
}

// Maze 4 (docs/scenarios.md): two teams of two cross a maze of 1 m corridors, each robot to
// a bay where one of the other team starts. The routes are optimised in pieces (the
// longest trip is well over two pieces long), and the plan passes the checker; planned
// again, it is the same plan.
TEST(Routes, CrossTheMazeAndPassTheChecker) {
  const Instance inst = makeScenario("maze", 4, "unicycle1");
  const RouteProblem p = routesOf(inst);
  const RouteResult r = planRoutes(p);
  ASSERT_TRUE(r.success) << r.status;
  Solution sol;
  sol.result = r.trajs;
  sol.updateCost();
  const CheckReport rep = checkSolution(inst, sol);
  EXPECT_TRUE(rep.valid()) << (rep.violations.empty() ? "" : rep.violations.front().message);
  size_t longest = 0;
  for (const Trajectory &t : r.trajs)
    longest = std::max(longest, t.steps());
  EXPECT_GT(longest, 2u * static_cast<size_t>(p.pieceSteps));
  EXPECT_GE(r.optimizations, static_cast<int>(inst.robots.size()));
  const RouteResult again = planRoutes(p);
  ASSERT_TRUE(again.success);
  for (size_t i = 0; i < r.trajs.size(); ++i)
    EXPECT_EQ(again.trajs[i].states, r.trajs[i].states) << i;
}

// A robot parked for good on another's goal: no order can help, and the result says so.
TEST(Routes, AGoalTakenForGoodIsReported) {
  Environment env;
  env.min = {0, 0, 0};
  env.max = {6, 6, 0};
  const test::StraightRobot r = test::straightUnicycle(1, 3, 5, 3);
  RouteProblem p;
  p.env = &env;
  p.robots = {r.query};
  p.warm = {r.warm};
  Trajectory parked;
  parked.states = {r.query.model->restState({5, 3, 0}, 0.0)};
  p.keepOuts = {motionOf(*r.query.model, parked, r.query.radius)};
  const RouteResult res = planRoutes(p);
  EXPECT_FALSE(res.success);
  EXPECT_TRUE(res.blocked);
  EXPECT_NE(res.status.find("goal occupied for ever"), std::string::npos) << res.status;
  EXPECT_EQ(res.orders, 1);
}

// A piece that another continues (OptimizeProblem::continued) is not held to keep clear of
// robots that pass its end after it: a robot that stops at (3, 3) while another crosses that
// spot later fails as a whole trajectory and succeeds as a piece.
TEST(Routes, APieceIsNotJudgedStandingAtItsEnd) {
  Environment env;
  env.min = {0, 0, 0};
  env.max = {6, 6, 0};
  const test::StraightRobot r = test::straightUnicycle(1, 3, 3, 3);
  const test::StraightRobot other = test::straightUnicycle(3, 0.5, 3, 5.5);
  Trajectory crossing; // the other robot crosses (3, 3) at 15-17 s
  const Model &m = *other.query.model;
  crossing.states.push_back(other.query.start);
  for (int k = 0; k < 200; ++k)
    crossing.push(m, vec({k < 40 ? 0.0 : 0.25, 0.0}), kMaxStepDuration);
  OptimizeProblem op;
  op.env = &env;
  op.query = r.query;
  op.steps = 60;
  op.warmStates = r.warm;
  op.keepOuts = {motionOf(m, crossing, other.query.radius)};
  EXPECT_FALSE(optimizeTrajectory(op).success);
  op.continued = true;
  const OptimizeResult piece = optimizeTrajectory(op);
  ASSERT_TRUE(piece.success) << piece.status;
  EXPECT_LT(piece.traj.duration() + 1e-9, 15.0); // it is gone before the other comes
}

} // namespace
} // namespace karc
