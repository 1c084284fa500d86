// The robot that sets the makespan raised: held at a crossing by a robot planned before it,
// it goes first, the other is planned again after it, and the plan stays valid with a lower
// makespan; a robot nobody holds is left to the rounds.
#include "check/checker_scenes.hpp"
#include "karc/check/checker.hpp"
#include "karc/engine/guide/guide.hpp"
#include "karc/planner/improve/improve.hpp"
#include "karc/planner/improve/raise.hpp"
#include "karc/planner/improve/replan.hpp"
#include "worlds.hpp"

#include <gtest/gtest.h>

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
