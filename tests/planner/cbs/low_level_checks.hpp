// The CBS planners' shared checks (K-CBS with its SIPP and RRT low levels, CB-MPC with its
// optimiser): an answer the checker accepts with the constraint tree's stats, and a
// constraint placed on a robot's unconstrained trajectory changes its replan.
#pragma once

#include "karc/check/checker.hpp"
#include "karc/planner/cbs/constraint_tree.hpp"

#include "planner/plan_helpers.hpp"

#include <gtest/gtest.h>

namespace karc::test {

/// r is an answer the checker accepts, with the stats both CBS planners report.
inline void expectCbsAnswer(const Instance &inst, const PlanResult &r) {
  expectAccepted(inst, r,
                 {"runtime", "cost", "makespan", "conflicts_found", "conflicts_resolved", "ct_nodes_expanded",
                  "low_level_calls", "phases"});
}

/// Robot 0's plans and the constraint of expectConstraintChangesAnswer.
struct ConstraintReplan {
  Trajectory first, second;
  Constraint constraint;
};

/// Robot 0's first plan from `low` meets a keep-out on it (robot 1's disc at the plan's
/// mid-time position for 2 s); the replan under that constraint passes the checker and
/// keeps clear of the keep-out. The plans and the constraint go to `out` when given.
inline void expectConstraintChangesAnswer(const Instance &inst, LowLevel &low, ConstraintReplan *out = nullptr) {
  const auto first = low.plan({0}, {}, {}, {}, Deadline(30.0));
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
  const auto second = low.plan({0}, {&c}, {&first->front()}, {}, Deadline(30.0));
  ASSERT_TRUE(second);
  EXPECT_TRUE(checkTrajectory(inst.env, queryOf(inst, 0), second->front()).empty());
  const Motion after = motionOf(*r.model, second->front(), r.radius);
  EXPECT_FALSE(firstConflict(after, c.keepOut, c.keepOut.start(), c.keepOut.end()));
  if (out)
    *out = {first->front(), second->front(), c};
}

} // namespace karc::test
