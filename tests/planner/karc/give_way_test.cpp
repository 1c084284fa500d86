// The give-way step of K-ARC's hierarchy (give_way.hpp) on its own: a parking spot found
// from the workspace, and two robots meeting head-on in a 1 m corridor with one side
// pocket (the pocket scenario with two robots), one backing into the pocket while the
// other passes, judged by the checker.
#include "karc/planner/karc/give_way.hpp"

#include "karc/check/checker.hpp"
#include "karc/scenario/scenarios.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace karc {
namespace {

/// Robot i's straight guide from start to goal at its cruise speed (what planGuides gives
/// a robot in the empty corridor).
std::vector<Vec> straightGuide(const RobotQuery &q) {
  const double len = (q.model->position(q.goal) - q.model->position(q.start)).norm();
  const int n = static_cast<int>(std::ceil(len / (kMaxStepDuration * q.model->cruiseSpeed())));
  std::vector<Vec> out;
  for (int k = 0; k <= n; ++k)
    out.push_back(q.start + (q.goal - q.start) * (static_cast<double>(k) / n));
  return out;
}

/// Both robots of the instance as one subproblem over the whole problem.
Subproblem wholeProblem(const Instance &inst) {
  Subproblem sp;
  sp.env = &inst.env;
  for (int i = 0; i < static_cast<int>(inst.robots.size()); ++i) {
    sp.robots.push_back(queryOf(inst, i));
    sp.guides.push_back(straightGuide(sp.robots.back()));
  }
  return sp;
}

double reach(const RobotQuery &q) { return passRadius(q.footprint, q.radius); }

TEST(GiveWay, ParkingSpotIsInThePocketOffTheOtherRobotsPath) {
  // pocket_2: the corridor y in [1, 2] along x in [0, 3], the pocket x in [1, 2], y in [2, 3].
  const Instance inst = makeScenario("pocket", 2, "unicycle1");
  const RobotQuery a = queryOf(inst, 0), b = queryOf(inst, 1);
  ParkingQuery pq;
  pq.env = &inst.env;
  pq.robot = a;
  const double clearance = reach(a) + reach(b) + 0.2;
  pq.keep.push_back({{b.model->position(b.start), b.model->position(b.goal)}, clearance});
  pq.standing.push_back(b.model->position(b.start));
  pq.standingRadius.push_back(reach(a) + reach(b));
  const auto p = findParking(pq);
  ASSERT_TRUE(p.has_value());
  EXPECT_GE(p->spot.y() - 1.5, clearance - 1e-9); // off the corridor's centre line
  EXPECT_GT(p->spot.x(), 1.0);
  EXPECT_LT(p->spot.x(), 2.0);
  EXPECT_EQ(p->toSpot.front(), a.model->position(a.start));
  EXPECT_EQ(p->fromSpot.back(), a.model->position(a.goal));
  EXPECT_EQ(p->toSpot.back(), p->spot);
  EXPECT_EQ(p->fromSpot.front(), p->spot);
  // The way there keeps the robot's disc off the walls (cell centres; the ends are exact).
  for (size_t k = 1; k + 1 < p->toSpot.size(); ++k)
    EXPECT_LT(inst.env.collidingObstacle(p->toSpot[k], a.radius), 0) << k;
  // A passed deadline ends the search without a spot (the give-way level's time limit).
  ParkingQuery late = pq;
  late.deadline = Deadline(0.0);
  EXPECT_FALSE(findParking(late).has_value());
  // Nowhere is far enough from a line through the whole corridor and pocket.
  pq.keep.front().clearance = 2.0;
  EXPECT_FALSE(findParking(pq).has_value());
}

TEST(GiveWay, OneRobotBacksIntoThePocketWhileTheOtherPasses) {
  const Instance inst = makeScenario("pocket", 2, "unicycle1");
  const Subproblem sp = wholeProblem(inst);
  for (const size_t yielder : {size_t{0}, size_t{1}}) {
    int optimizations = 0;
    std::string why;
    const auto trajs = giveWay(sp, {yielder}, Deadline::never(), optimizations, &why);
    ASSERT_TRUE(trajs.has_value()) << "yielder " << yielder << ": " << why;
    EXPECT_GE(optimizations, 3); // parking, the passer, the way on
    Solution sol;
    sol.solved = true;
    sol.result = *trajs;
    sol.updateCost();
    const CheckReport rep = checkSolution(inst, sol);
    EXPECT_TRUE(rep.valid()) << (rep.valid() ? "" : describe(rep.violations.front()));
    // The yielder left the corridor: its farthest point from the centre line is in the pocket.
    double off = 0.0;
    for (const Vec &x : (*trajs)[yielder].states)
      off = std::max(off, std::abs(sp.robots[yielder].model->position(x).y() - 1.5));
    EXPECT_GT(off, 0.5);
    // Same problem, same answer.
    int again = 0;
    const auto second = giveWay(sp, {yielder}, Deadline::never(), again);
    ASSERT_TRUE(second.has_value());
    for (size_t a = 0; a < 2; ++a)
      EXPECT_EQ((*second)[a].states, (*trajs)[a].states);
  }
}

TEST(GiveWay, TheTwoQueuesAreTheOpposedSides) {
  // pocket_4: robots 0 and 2 go right, 1 and 3 left, all along the corridor's centre line.
  const Instance inst = makeScenario("pocket", 4, "unicycle1");
  const Subproblem sp = wholeProblem(inst);
  EXPECT_EQ(opposedSides(sp), (std::vector<std::vector<size_t>>{{0, 2}, {1, 3}}));
  const auto sets = yielderSets(sp, 4);
  ASSERT_EQ(sets.size(), 14u); // the two sides, then the 12 other sets of 1 to 3 robots
  EXPECT_EQ(sets[0], (std::vector<size_t>{0, 2}));
  EXPECT_EQ(sets[1], (std::vector<size_t>{1, 3}));
  EXPECT_EQ(sets[2], (std::vector<size_t>{0}));
  EXPECT_EQ(yielderSets(sp, 3).size(), 2u); // larger groups: only the sides
  // open_cross_4: robots 0 and 1 swap along the horizontal lane, 2 and 3 along the
  // vertical one; robots that cross at right angles are opposed to nobody.
  const Instance cross = makeScenario("open-cross", 4, "unicycle1");
  Subproblem crossing = wholeProblem(cross);
  EXPECT_EQ(opposedSides(crossing), (std::vector<std::vector<size_t>>{{0, 2}, {1, 3}}));
  crossing.robots = {crossing.robots[0], crossing.robots[2]};
  crossing.guides = {crossing.guides[0], crossing.guides[2]};
  EXPECT_TRUE(opposedSides(crossing).empty());
}

TEST(GiveWay, NeedsAYielderAndAPasser) {
  const Instance inst = makeScenario("pocket", 2, "unicycle1");
  const Subproblem sp = wholeProblem(inst);
  int optimizations = 0;
  EXPECT_FALSE(giveWay(sp, {}, Deadline::never(), optimizations).has_value());
  EXPECT_FALSE(giveWay(sp, {0, 1}, Deadline::never(), optimizations).has_value());
  EXPECT_EQ(optimizations, 0);
}

TEST(GiveWay, TheLevelSolvesTheHeadOnMeeting) {
  const Instance inst = makeScenario("pocket", 2, "unicycle1");
  const Subproblem sp = wholeProblem(inst);
  const auto level = makeGiveWayLevel(KarcParams{});
  EXPECT_EQ(level->name(), "give-way");
  EXPECT_FALSE(level->wanders());
  const LevelResult r = level->solve(sp);
  ASSERT_EQ(r.outcome, LevelResult::Outcome::Solved);
  Solution sol;
  sol.solved = true;
  sol.result = r.trajs;
  sol.updateCost();
  EXPECT_TRUE(checkSolution(inst, sol).valid());
  // A single robot has nobody to give way to.
  Subproblem one = sp;
  one.robots.resize(1);
  one.guides.resize(1);
  EXPECT_EQ(level->solve(one).outcome, LevelResult::Outcome::Failed);
}

} // namespace
} // namespace karc
