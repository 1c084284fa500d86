// The slowest robots planned again: a shorter plan the checker accepts, slowest first, and
// the same answer at any thread count.
#include "karc/check/checker.hpp"
#include "karc/planner/improve/replan.hpp"
#include "karc/planner/planner.hpp"
#include "karc/scenario/scenarios.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

/// A valid plan whose trajectories wander (the decoupled RRT's), and every robot's guide.
struct Wandering {
  Instance inst = makeScenario("open-cross", 4, "unicycle1");
  Solution sol;
  std::vector<GuidePath> guides;

  /// With `apart`, a second copy of the crossing beside the first, out of its reach.
  explicit Wandering(unsigned seed, bool apart = false) {
    if (apart) {
      const double shift = inst.env.max.x() - inst.env.min.x() + 2.0;
      const size_t n = inst.robots.size();
      for (size_t i = 0; i < n; ++i) {
        RobotSpec r = inst.robots[i];
        r.start[0] += shift;
        r.goal[0] += shift;
        inst.robots.push_back(r);
      }
      inst.env.max.x() += shift;
    }
    PlanOptions o;
    o.seed = seed;
    o.threads = 2;
    o.timeLimit = 300;
    sol = makePlanner("decoupled-rrt")->solve(inst, o).solution;
    for (auto &g : planGuides(inst, seed, Deadline(60), 2))
      guides.push_back(*g);
  }
};

TEST(ReplanSlowest, ShortensAWanderingPlanAndKeepsItValid) {
  Wandering w(2);
  ASSERT_TRUE(w.sol.solved);
  const double before = w.sol.cost;
  ReplanOptions ro;
  ro.threads = 2;
  const ReplanStats st = replanSlowest(w.inst, w.sol, w.guides, ro);
  const CheckReport rep = checkSolution(w.inst, w.sol);
  ASSERT_TRUE(rep.valid()) << describe(rep.violations.front());
  EXPECT_GE(st.accepted, 1);
  EXPECT_NEAR(before - w.sol.cost, st.saved, 1e-6);
  EXPECT_LT(w.sol.cost, 0.8 * before);
  // Nobody is left far slower than its guide at top speed allows.
  for (size_t i = 0; i < w.sol.result.size(); ++i)
    EXPECT_LT(w.sol.result[i].duration(), 2.0 * w.guides[i].length / w.inst.robots[i].model->maxSpeed())
        << "robot " << i;
}

// A robot is planned again only after a change near what it planned: two crossings out of
// each other's reach, so that the changes of one never make the other's robots planned again
// (they are, with every change counted as near: a huge activeDistance); both plans stay valid
// and no longer than before.
TEST(ReplanSlowest, PlansAgainOnlyAfterANearbyChange) {
  Wandering a(2, true), b(2, true);
  ASSERT_TRUE(a.sol.solved);
  const double before = a.sol.cost;
  ReplanOptions ro;
  ro.threads = 2;
  ro.passes = 3;
  const ReplanStats near = replanSlowest(a.inst, a.sol, a.guides, ro);
  ro.activeDistance = 1e6;
  const ReplanStats any = replanSlowest(b.inst, b.sol, b.guides, ro);
  for (const Solution *s : {&a.sol, &b.sol}) {
    const CheckReport rep = checkSolution(a.inst, *s);
    ASSERT_TRUE(rep.valid()) << describe(rep.violations.front());
    EXPECT_LE(s->cost, before);
  }
  EXPECT_LT(near.attempts, any.attempts);
  EXPECT_GT(near.skipped, any.skipped);
}

TEST(ReplanSlowest, SameAnswerWithOneAndTwoThreads) {
  Wandering a(3), b(3);
  ASSERT_TRUE(a.sol.solved);
  ReplanOptions ro;
  ro.threads = 1;
  replanSlowest(a.inst, a.sol, a.guides, ro);
  ro.threads = 2;
  replanSlowest(b.inst, b.sol, b.guides, ro);
  for (size_t i = 0; i < a.sol.result.size(); ++i) {
    EXPECT_EQ(a.sol.result[i].states, b.sol.result[i].states) << "robot " << i;
    EXPECT_EQ(a.sol.result[i].durations, b.sol.result[i].durations) << "robot " << i;
  }
}

} // namespace
} // namespace karc
