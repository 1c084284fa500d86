// The robot that sets the makespan raised: held at a crossing by a robot planned before it,
// it goes first, the other is planned again after it, and the plan stays valid with a lower
// makespan; a robot nobody holds is left to the rounds; a robot in the way that has to leave
// its corridor to let it pass does so along a timed route.
#include "check/checker_scenes.hpp"
#include "karc/check/checker.hpp"
#include "karc/engine/guide/guide.hpp"
#include "karc/engine/optimize/routes.hpp"
#include "karc/planner/improve/improve.hpp"
#include "karc/planner/improve/raise.hpp"
#include "karc/planner/improve/replan.hpp"
#include "worlds.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace karc {
namespace {

RobotSpec unicycle(Vec start, Vec goal) { return test::robot("unicycle1", std::move(start), std::move(goal)); }

/// Robot 0 drives 8 m east along y = 5 (16 s at top speed); robot 1 drives 3 m north along
/// x = 2.5 and reaches y = 5 at about t = 3 s, when robot 0 gets there too. Planned in the
/// order 1, 0 (robot 0 among robot 1's trajectory), robot 0 gives way and arrives last.
struct HeldAtACrossing {
  Instance inst;
  std::vector<std::optional<GuidePath>> guides;
  Solution sol;

  HeldAtACrossing() {
    const double up = std::numbers::pi / 2;
    inst.env = test::area(10, 10);
    inst.robots = {unicycle(vec({1.0, 5.0, 0.0}), vec({9.0, 5.0, 0.0})),
                   unicycle(vec({2.5, 3.5, up}), vec({2.5, 6.5, up}))};
    guides = planGuides(inst, 1, Deadline(30), 2);
    sol.result.resize(2);
    const std::optional<Trajectory> first = replanRobot(inst, 1, *guides[1], {}, 1.0, Deadline(60));
    if (!first)
      return;
    sol.result[1] = *first;
    const std::optional<Trajectory> second =
        replanRobot(inst, 0, *guides[0], othersOf(inst, sol, 0), 1.0, Deadline(60));
    if (!second)
      return;
    sol.result[0] = *second;
    sol.solved = true;
    sol.updateCost();
  }
};

TEST(RaisePriority, TheHeldRobotGoesFirstAndTheMakespanFalls) {
  HeldAtACrossing c;
  ASSERT_TRUE(c.sol.solved);
  ASSERT_TRUE(checkSolution(c.inst, c.sol).valid());
  ASSERT_EQ(makespanRobot(c.sol), 0);
  const std::optional<RaisedPlan> raised = raisePriority(c.inst, c.sol, 0, c.guides, 1.0, Deadline(60));
  ASSERT_TRUE(raised);
  EXPECT_EQ(raised->replannedAfter, std::vector<int>{1});
  const CheckReport rep = checkSolution(c.inst, raised->solution);
  ASSERT_TRUE(rep.valid()) << describe(rep.violations.front());
  EXPECT_LT(raised->solution.makespan, c.sol.makespan - 0.1);
  EXPECT_LT(raised->solution.result[0].duration(), c.sol.result[0].duration());
}

TEST(RaisePriority, ARobotNobodyHoldsIsNotRaised) {
  HeldAtACrossing c;
  ASSERT_TRUE(c.sol.solved);
  // Robot 1 went first: nobody is in the way of its plan alone.
  EXPECT_FALSE(raisePriority(c.inst, c.sol, 1, c.guides, 1.0, Deadline(60)));
}

/// HeldAtACrossing with a passage 1.1 m wide on robot 0's lane (walls 3 m long at
/// 4.5 <= x <= 7.5) and a third robot parked in it at (6, 5), its start its goal. Robot 0
/// was planned after robot 1 along a timed route (routes.hpp) round the walls, and arrives
/// last. Raised, it drives straight through the passage: robot 2 can keep clear of it only
/// by leaving the passage, farther from its spot than its corridor reaches (4 radii), and
/// coming back.
struct ParkedOnTheLane {
  Instance inst;
  std::vector<std::optional<GuidePath>> guides;
  Solution sol;

  ParkedOnTheLane() {
    const double up = std::numbers::pi / 2;
    inst.env = test::area(10, 10, {test::box(6.0, 6.05, 1.5, 0.5), test::box(6.0, 3.95, 1.5, 0.5)});
    inst.robots = {unicycle(vec({1.0, 5.0, 0.0}), vec({9.0, 5.0, 0.0})),
                   unicycle(vec({2.5, 3.5, up}), vec({2.5, 6.5, up})),
                   unicycle(vec({6.0, 5.0, 0.0}), vec({6.0, 5.0, 0.0}))};
    guides = planGuides(inst, 1, Deadline(30), 2);
    if (!guides[0] || !guides[1] || !guides[2])
      return;
    sol.result.resize(3);
    sol.result[2].states = {inst.robots[2].start};
    const std::optional<Trajectory> crossing =
        replanRobot(inst, 1, *guides[1], {motionOf(inst.robots[2], sol.result[2])}, 1.0, Deadline(60));
    if (!crossing)
      return;
    sol.result[1] = *crossing;
    RouteProblem rp;
    rp.env = &inst.env;
    rp.robots = {queryOf(inst, 0)};
    rp.warm = {guides[0]->states};
    rp.keepOuts = othersOf(inst, sol, 0);
    rp.maxOrders = 1;
    rp.deadline = Deadline(60);
    RouteResult around = planRoutes(rp);
    if (!around.success)
      return;
    sol.result[0] = std::move(around.trajs.front());
    sol.solved = true;
    sol.updateCost();
  }
};

TEST(RaisePriority, ARobotInTheWayLeavesItsCorridorAlongATimedRoute) {
  ParkedOnTheLane c;
  ASSERT_TRUE(c.sol.solved);
  ASSERT_TRUE(checkSolution(c.inst, c.sol).valid());
  ASSERT_EQ(makespanRobot(c.sol), 0);
  const std::optional<RaisedPlan> raised = raisePriority(c.inst, c.sol, 0, c.guides, 1.0, Deadline(120));
  ASSERT_TRUE(raised);
  EXPECT_EQ(raised->replannedAfter, (std::vector<int>{1, 2}));
  const CheckReport rep = checkSolution(c.inst, raised->solution);
  ASSERT_TRUE(rep.valid()) << describe(rep.violations.front());
  EXPECT_LT(raised->solution.result[0].duration(), c.sol.result[0].duration());
  // Robot 2 went farther from its spot than its corridor reaches, and came back.
  const Trajectory &parked = raised->solution.result[2];
  double farthest = 0.0;
  for (const Vec &x : parked.states)
    farthest = std::max(farthest, std::hypot(x[0] - 6.0, x[1] - 5.0));
  EXPECT_GT(farthest, 4.0 * c.inst.robots[2].radius);
  EXPECT_LT(std::hypot(parked.states.back()[0] - 6.0, parked.states.back()[1] - 5.0), 0.3);
}

// improveSolution tries the raise after its rounds: the makespan falls, the cost does not
// rise, and the plan stays valid.
TEST(RaisePriority, ImprovementTriesTheRaiseAndStaysValid) {
  HeldAtACrossing c;
  ASSERT_TRUE(c.sol.solved);
  Solution sol = c.sol;
  ImproveOptions io;
  io.threads = 2;
  const ImproveStats st = improveSolution(c.inst, sol, io);
  const CheckReport rep = checkSolution(c.inst, sol);
  ASSERT_TRUE(rep.valid()) << describe(rep.violations.front());
  EXPECT_GE(st.raiseAttempts, 1); // tried; here the rounds already free robot 0, so not kept
  EXPECT_LE(sol.cost, c.sol.cost);
  EXPECT_LT(sol.makespan, c.sol.makespan);
}

} // namespace
} // namespace karc
