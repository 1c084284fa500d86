// K-ARC's solver hierarchy behind SubproblemSolver: the order levels are tried in, what
// stops it, and the priority orders of the prioritised level. Fake levels stand in for the
// solvers here; the real ones are exercised by the planner tests (tests/planner/karc).
#include "karc/planner/karc/hierarchy.hpp"

#include "karc/check/checker.hpp"

#include "engine/optimize/straight_robot.hpp"

#include <gtest/gtest.h>

#include <set>

namespace karc {
namespace {

class FakeLevel final : public SubproblemSolver {
public:
  FakeLevel(std::string name, LevelResult::Outcome outcome, std::vector<std::string> &calls)
      : name_(std::move(name)), outcome_(outcome), calls_(calls) {}
  std::string name() const override { return name_; }
  LevelResult solve(const Subproblem &sp) override {
    calls_.push_back(name_);
    LevelResult r;
    r.outcome = outcome_;
    r.optimizations = 2;
    if (outcome_ == LevelResult::Outcome::Solved)
      for (const auto &q : sp.robots) {
        Trajectory t;
        t.states.push_back(q.start);
        r.trajs.push_back(t);
      }
    return r;
  }

private:
  std::string name_;
  LevelResult::Outcome outcome_;
  std::vector<std::string> &calls_;
};

using Outcome = LevelResult::Outcome;

Hierarchy make(const std::vector<Outcome> &outcomes, std::vector<std::string> &calls) {
  Hierarchy h;
  for (size_t l = 0; l < outcomes.size(); ++l)
    h.push_back(std::make_unique<FakeLevel>("level" + std::to_string(l), outcomes[l], calls));
  return h;
}

Subproblem twoRobots() {
  Subproblem sp;
  for (int i = 0; i < 2; ++i) {
    RobotQuery q;
    q.start = Vec::Constant(3, i);
    sp.robots.push_back(q);
  }
  return sp;
}

TEST(KarcHierarchy, FirstSolvingLevelWins) {
  std::vector<std::string> calls;
  const Hierarchy h = make({Outcome::Failed, Outcome::Solved, Outcome::Solved}, calls);
  const HierarchyResult r = solveWithHierarchy(h, twoRobots());
  EXPECT_EQ(r.level, 1);
  EXPECT_FALSE(r.hopeless);
  EXPECT_EQ(calls, (std::vector<std::string>{"level0", "level1"}));
  ASSERT_EQ(r.trajs.size(), 2u);
  EXPECT_EQ(r.trajs[1].states.front(), Vec::Constant(3, 1));
  EXPECT_EQ(r.optimizations, 4); // the failed level's work counts too
}

TEST(KarcHierarchy, HopelessStopsTheHierarchy) {
  std::vector<std::string> calls;
  const Hierarchy h = make({Outcome::Hopeless, Outcome::Solved}, calls);
  const HierarchyResult r = solveWithHierarchy(h, twoRobots());
  EXPECT_EQ(r.level, -1);
  EXPECT_TRUE(r.hopeless);
  EXPECT_EQ(calls, (std::vector<std::string>{"level0"}));
}

TEST(KarcHierarchy, AllLevelsFail) {
  std::vector<std::string> calls;
  const Hierarchy h = make({Outcome::Failed, Outcome::Failed, Outcome::Failed}, calls);
  const HierarchyResult r = solveWithHierarchy(h, twoRobots());
  EXPECT_EQ(r.level, -1);
  EXPECT_FALSE(r.hopeless);
  EXPECT_EQ(calls.size(), 3u);
  EXPECT_EQ(r.optimizations, 6);
}

TEST(KarcHierarchy, DefaultLevels) {
  const Hierarchy h = defaultHierarchy(KarcParams{});
  ASSERT_EQ(h.size(), 5u);
  EXPECT_EQ(h[0]->name(), "prioritized-opt");
  EXPECT_EQ(h[1]->name(), "give-way");
  EXPECT_EQ(h[2]->name(), "decoupled-rrt");
  EXPECT_EQ(h[3]->name(), "composite-rrt");
  EXPECT_EQ(h[4]->name(), "routes");
  // Only the sampling levels' answers are shortened before splicing.
  EXPECT_FALSE(h[0]->wanders() || h[1]->wanders() || h[4]->wanders());
  EXPECT_TRUE(h[2]->wanders() && h[3]->wanders());
  // The give-way and composite levels are for groups: a single robot is left to the others.
  EXPECT_EQ(h[1]->solve(Subproblem{}).outcome, Outcome::Failed);
  EXPECT_EQ(h[3]->solve(Subproblem{}).outcome, Outcome::Failed);
}

/// Two unicycles crossing an empty 6 x 6 field, each with a straight guide at cruise speed.
Subproblem crossing(const Environment &env) {
  Subproblem sp;
  sp.env = &env;
  for (const auto &r : {test::straightUnicycle(0.5, 3, 5.5, 3), test::straightUnicycle(3, 0.5, 3, 5.5)}) {
    sp.robots.push_back(r.query);
    sp.guides.push_back(r.warm);
  }
  sp.seed = 3;
  return sp;
}

// The RRT levels end on their extension budgets (work), not on their clocks: with a robot
// whose goal is walled in, both fail after their extensions though their wall-clock bounds
// are days away, and no budget counts as reached; with no time at all they fail on the
// clock, which counts.
TEST(KarcHierarchy, TheRrtLevelsEndOnTheirExtensionsNotOnTheClock) {
  Environment env;
  env.min = {0, 0, 0};
  env.max = {6, 6, 0};
  for (const auto &[c, size] : {std::pair{Eigen::Vector3d(3, 4.7, 0), Eigen::Vector3d(2.4, 0.2, 0)},
                                {Eigen::Vector3d(1.9, 5.3, 0), Eigen::Vector3d(0.2, 1.4, 0)},
                                {Eigen::Vector3d(4.1, 5.3, 0), Eigen::Vector3d(0.2, 1.4, 0)}}) {
    Obstacle o;
    o.type = Obstacle::Type::Box;
    o.center = c;
    o.half = size / 2;
    env.obstacles.push_back(o);
  }
  const Subproblem sp = crossing(env); // robot 1 ends at (3, 5.5), inside the walls
  KarcParams p;
  p.decoupledExtensions = 3'000;
  p.compositeExtensions = 1'000;
  p.decoupledPerRobot = p.compositePerRobot = 1e6;
  const Hierarchy roomy = defaultHierarchy(p);
  for (const size_t level : {2u, 3u}) {
    const LevelResult r = roomy[level]->solve(sp);
    EXPECT_EQ(r.outcome, Outcome::Failed) << level;
    EXPECT_FALSE(r.budgetReached) << level;
  }
  p.decoupledPerRobot = p.compositePerRobot = 1e-9;
  const Hierarchy hurried = defaultHierarchy(p);
  for (const size_t level : {2u, 3u}) {
    const LevelResult r = hurried[level]->solve(sp);
    EXPECT_EQ(r.outcome, Outcome::Failed) << level;
    EXPECT_TRUE(r.budgetReached) << level;
  }
}

TEST(KarcHierarchy, ShortenMembersKeepsAnRrtAnswerValidAndShortensIt) {
  Environment env;
  env.min = {0, 0, 0};
  env.max = {6, 6, 0};
  const Subproblem sp = crossing(env);
  const Hierarchy h = defaultHierarchy(KarcParams{});
  LevelResult rrt = h[2]->solve(sp); // decoupled RRT
  ASSERT_EQ(rrt.outcome, Outcome::Solved);
  std::vector<Trajectory> trajs = rrt.trajs;
  double saved = 0.0;
  int reached = 0;
  const int n = shortenMembers(sp, trajs, KarcParams{}.optimizeBudget, saved, reached);
  EXPECT_GE(n, 1);
  EXPECT_EQ(reached, 0);
  EXPECT_GT(saved, 0.0);
  double before = 0.0, after = 0.0;
  std::vector<Motion> ms;
  for (size_t a = 0; a < 2; ++a) {
    EXPECT_LE(trajs[a].duration(), rrt.trajs[a].duration() + 1e-9);
    before += rrt.trajs[a].duration();
    after += trajs[a].duration();
    EXPECT_TRUE(checkTrajectory(env, sp.robots[a], trajs[a]).empty());
    ms.push_back(motionOf(*sp.robots[a].model, trajs[a], sp.robots[a].radius));
  }
  EXPECT_NEAR(before - after, saved, 1e-9);
  EXPECT_FALSE(firstConflict(ms).has_value());
}

bool isPermutation(const std::vector<int> &o, size_t k) {
  std::vector<int> s = o;
  std::sort(s.begin(), s.end());
  for (size_t a = 0; a < k; ++a)
    if (s.size() != k || s[a] != static_cast<int>(a))
      return false;
  return true;
}

TEST(KarcHierarchy, PriorityOrdersOfSmallGroupsAreAllPermutations) {
  const KarcParams p;
  const auto orders = priorityOrders(3, p);
  ASSERT_EQ(orders.size(), 6u);
  EXPECT_EQ(std::set<std::vector<int>>(orders.begin(), orders.end()).size(), 6u);
  // Consecutive orders start with different robots.
  for (size_t a = 0; a < 3; ++a)
    EXPECT_EQ(orders[a][0], static_cast<int>(a));
  EXPECT_EQ(priorityOrders(1, p), (std::vector<std::vector<int>>{{0}}));
}

TEST(KarcHierarchy, PriorityOrdersOfLargeGroupsAreRotations) {
  const KarcParams p;
  const auto orders = priorityOrders(6, p);
  ASSERT_EQ(orders.size(), static_cast<size_t>(p.maxOrders));
  EXPECT_EQ(std::set<std::vector<int>>(orders.begin(), orders.end()).size(), orders.size());
  for (const auto &o : orders)
    EXPECT_TRUE(isPermutation(o, 6));
  EXPECT_EQ(orders[0], (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(orders[1], (std::vector<int>{1, 2, 3, 4, 5, 0}));
  EXPECT_EQ(orders[4], (std::vector<int>{5, 4, 3, 2, 1, 0}));
}

} // namespace
} // namespace karc
