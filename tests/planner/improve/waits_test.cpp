// Waits cut out of a plan: a wait nobody needs goes wholly, a wait that keeps two robots
// apart only as far as the checker still accepts the plan.
#include "check/checker_scenes.hpp"
#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"
#include "karc/planner/improve/waits.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace karc {
namespace {

RobotSpec unicycle(Vec start, Vec goal) { return test::robot("unicycle1", std::move(start), std::move(goal)); }

/// `seconds` of hold, then `drive` seconds at 0.5 m/s straight on, then `after` s of hold.
Trajectory holdDriveHold(const RobotSpec &r, double seconds, double drive, double after) {
  Trajectory t;
  t.states.push_back(r.start);
  for (int k = 0; k < static_cast<int>(seconds * 10 + 0.5); ++k)
    t.push(*r.model, vec({0.0, 0.0}), 0.1);
  for (int k = 0; k < static_cast<int>(drive * 10 + 0.5); ++k)
    t.push(*r.model, vec({0.5, 0.0}), 0.1);
  for (int k = 0; k < static_cast<int>(after * 10 + 0.5); ++k)
    t.push(*r.model, vec({0.0, 0.0}), 0.1);
  return t;
}

// Robot 0 drives east along y = 3 after a 3 s wait; robot 1 drives south along x = 3 and
// crosses y = 3 at t = 4 s, so robot 0 (at x = 3 at t = 4 s without its wait) needs at
// least 1.58 s of it (closest approach 0.354 h for a wait of h seconds, radii 0.28).
// Robot 1's 2 s at its goal are needed by nobody.
TEST(Waits, CutWhereTheOthersAllowAndNoFurther) {
  Instance inst;
  inst.env.dim = 2;
  inst.env.max = Eigen::Vector3d(6, 6, 0);
  inst.robots = {unicycle(vec({1, 3, 0}), vec({5, 3, 0})),
                 unicycle(vec({3, 5, -std::numbers::pi / 2}), vec({3, 0.5, -std::numbers::pi / 2}))};
  validateInstance(inst);
  Solution sol;
  sol.result = {holdDriveHold(inst.robots[0], 3.0, 8.0, 0.0), holdDriveHold(inst.robots[1], 0.0, 9.0, 2.0)};
  sol.updateCost();
  ASSERT_TRUE(checkSolution(inst, sol).valid());
  const double before = sol.cost;

  const WaitStats st = cutWaits(inst, sol);
  const CheckReport rep = checkSolution(inst, sol);
  ASSERT_TRUE(rep.valid()) << describe(rep.violations.front());
  EXPECT_NEAR(sol.result[1].duration(), 9.0, 1e-9); // the wait at the goal, wholly
  const double wait0 = sol.result[0].duration() - 8.0;
  EXPECT_LT(wait0, 3.0 - 0.5);
  EXPECT_GE(wait0, 1.58);
  EXPECT_NEAR(sol.cost, rep.cost, 1e-9);
  EXPECT_NEAR(before - sol.cost, st.saved, 1e-9);
  EXPECT_GE(st.cut, 2);

  // What is left is needed: a second pass cuts nothing.
  Solution again = sol;
  EXPECT_EQ(cutWaits(inst, again).cut, 0);
  EXPECT_EQ(again.result[0].states, sol.result[0].states);
}

} // namespace
} // namespace karc
