#include "karc/engine/guide/corridor.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

Environment openEnv(double side) {
  Environment env;
  env.min = {0, 0, 0};
  env.max = {side, side, 0};
  return env;
}

/// A robot of radius 0.28 driving straight from a to b at `speed`, starting at time 0.
Motion straight(const Eigen::Vector3d &a, const Eigen::Vector3d &b, double speed) {
  Motion m;
  m.radius = 0.28;
  const int steps = static_cast<int>(std::ceil((b - a).norm() / (speed * 0.1)));
  for (int k = 0; k <= steps; ++k) {
    m.pos.push_back(a + (b - a) * (static_cast<double>(k) / steps));
    m.times.push_back(0.1 * k);
  }
  return m;
}

/// The same robot standing at a from time 0 and driving off only at `leave`.
Motion leavingAt(const Eigen::Vector3d &a, const Eigen::Vector3d &b, double speed, double leave) {
  Motion m = straight(a, b, speed);
  for (double &t : m.times)
    t += leave;
  m.pos.insert(m.pos.begin(), m.pos.front());
  m.times.insert(m.times.begin(), 0.0);
  return m;
}

struct Fixture {
  ModelPtr model = makeModel("unicycle1");
  Environment env = openEnv(6);
  CorridorProblem problem(const Eigen::Vector3d &from, const Eigen::Vector3d &to, double yaw) {
    CorridorProblem p;
    p.env = &env;
    p.query.model = model.get();
    p.query.radius = model->radius();
    p.query.start = model->restState(from, yaw);
    p.query.goal = model->restState(to, yaw);
    p.query.goalTolerance = 0.2;
    p.path = {from, to};
    p.dt = 0.2;
    return p;
  }
  /// Along the lane y = 3 from x = 5 to x = 1, a robot coming the other way on it at 0.4 m/s.
  CorridorProblem headOn() {
    CorridorProblem p = problem({5, 3, 0}, {1, 3, 0}, M_PI);
    p.keepOuts = {straight({1, 3, 0}, {5, 3, 0}, 0.4)};
    return p;
  }
};

/// Starts at the start, ends near the goal, no faster than the model's top speed, and at
/// every step (and half way through it) clear of every keep-out.
void expectSound(const CorridorProblem &p, const CorridorResult &r) {
  ASSERT_TRUE(r.success) << statusName(r.status);
  const Model &m = *p.query.model;
  EXPECT_EQ(r.states.front(), p.query.start);
  EXPECT_LE((m.position(r.states.back()) - m.position(p.query.goal)).norm(), 0.1 + 1e-9);
  for (size_t k = 0; k + 1 < r.states.size(); ++k) {
    const Eigen::Vector3d a = m.position(r.states[k]), b = m.position(r.states[k + 1]);
    EXPECT_LE((b - a).norm(), m.maxSpeed() * p.dt + 1e-9) << "step " << k;
    for (const Motion &o : p.keepOuts)
      for (double s : {0.0, 0.5, 1.0})
        EXPECT_GE(((1 - s) * a + s * b - o.at(p.t0 + (static_cast<double>(k) + s) * p.dt)).norm(),
                  p.query.radius + o.radius)
            << "step " << k;
  }
}

TEST(Corridor, StraightWithoutKeepOuts) {
  Fixture f;
  const CorridorProblem p = f.problem({1, 3, 0}, {5, 3, 0}, 0.0);
  const CorridorResult r = planCorridor(p);
  expectSound(p, r);
  // Along the axis at full speed: 4 m at 0.5 m/s in 0.2 s steps, give or take the goal region.
  EXPECT_LE(r.states.size(), 41u);
}

// unicycle2 accelerates at 0.25 m/s^2: the search keeps to what it reaches from rest in
// 1.6 s (0.4 m/s, not its 0.5 m/s top speed), so that the optimiser can follow the timing.
TEST(Corridor, SlowAcceleratorsKeepToTheSpeedTheyReachSoon) {
  Fixture f;
  f.model = makeModel("unicycle2");
  const CorridorProblem p = f.problem({1, 3, 0}, {5, 3, 0}, 0.0);
  const CorridorResult r = planCorridor(p);
  expectSound(p, r);
  for (size_t k = 0; k + 1 < r.states.size(); ++k)
    EXPECT_LE((f.model->position(r.states[k + 1]) - f.model->position(r.states[k])).norm(), 0.4 * p.dt + 1e-9);
  EXPECT_GE(r.states.size(), 49u); // 3.9 m or more at 0.4 m/s in 0.2 s steps
}

// Issue 16: a goal tolerance of 10 km made the goal region's loop as large as the tolerance
// (and overflowed the packed cells); the search's goal region is at most 16 cells.
TEST(Corridor, HugeGoalToleranceKeepsTheGoalRegionSmall) {
  Fixture f;
  CorridorProblem p = f.problem({1, 3, 0}, {5, 3, 0}, 0.0);
  p.query.goalTolerance = 1e4;
  p.keepOuts = {straight({3, 1, 0}, {3, 5, 0}, 0.5)};
  const CorridorResult r = planCorridor(p);
  ASSERT_TRUE(r.success) << statusName(r.status);
  EXPECT_LE((f.model->position(r.states.back()) - f.model->position(p.query.goal)).norm(), 16 * 0.05 + 1e-9);
}

TEST(Corridor, GoalsBeyondTheHorizonFailAtOnce) {
  Fixture f;
  f.env = openEnv(2000);
  CorridorProblem p = f.problem({1, 3, 0}, {1500, 3, 0}, 0.0);
  p.keepOuts = {straight({3, 1, 0}, {3, 5, 0}, 0.5)};
  const CorridorResult r = planCorridor(p);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.status == CorridorStatus::BeyondHorizon) << statusName(r.status);
  EXPECT_EQ(r.expansions, 0);
}

// A robot crosses the goal 70 s from now, after the 60 s horizon (300 steps of 0.2 s): the
// goal is not free for good within the horizon, and the search says so before expanding.
// Crossed at 40 s instead, it is reached after the crossing (3,496 expansions; with ties
// to the later arrival alone the search ran out of its 150,000).
TEST(Corridor, GoalsCrossedAfterTheHorizonFailAtOnce) {
  Fixture f;
  CorridorProblem p = f.problem({1, 3, 0}, {5, 3, 0}, 0.0);
  p.maxSteps = 300;
  p.keepOuts = {leavingAt({5, 1, 0}, {5, 5, 0}, 0.5, 70.0)};
  const CorridorResult r = planCorridor(p);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.status == CorridorStatus::BeyondHorizon) << statusName(r.status);
  EXPECT_EQ(r.expansions, 0);
  p.keepOuts = {leavingAt({5, 1, 0}, {5, 5, 0}, 0.5, 40.0)}; // the robot waits for it, in few expansions
  const CorridorResult w = planCorridor(p);
  expectSound(p, w);
  EXPECT_LT(w.expansions, 20'000);
}

/// How far the robot leaves its lane y = 3.
double offLane(const CorridorResult &r) {
  double side = 0;
  for (const Vec &x : r.states)
    side = std::max(side, std::abs(x[1] - 3.0));
  return side;
}

TEST(Corridor, StepsAsideForAHeadOnRobot) {
  Fixture f;
  CorridorProblem p = f.headOn();
  const CorridorResult r = planCorridor(p);
  expectSound(p, r);
  EXPECT_GT(offLane(r), 0.5); // the two lanes' footprints cannot overlap
}

/// The largest heading change of one step over the step's duration.
double maxTurnRate(const CorridorProblem &p, const CorridorResult &r) {
  double w = 0;
  for (size_t k = 0; k + 1 < r.states.size(); ++k)
    w = std::max(w, std::abs(std::remainder(r.states[k + 1][2] - r.states[k][2], 2 * M_PI)) / p.dt);
  return w;
}

// Stepping aside, the untimed search turns the unicycle across its lane within a step, which
// its dynamics cannot follow; with timeTurns it waits for every turn at 0.5 rad/s.
TEST(Corridor, TimedTurnsKeepTheTurnRate) {
  Fixture f;
  CorridorProblem p = f.headOn();
  const CorridorResult fast = planCorridor(p);
  expectSound(p, fast);
  EXPECT_GT(maxTurnRate(p, fast), 2 * f.model->maxTurnRate());
  p.timeTurns = true;
  const CorridorResult r = planCorridor(p);
  expectSound(p, r);
  EXPECT_LE(maxTurnRate(p, r), f.model->maxTurnRate() + 1e-9);
  EXPECT_GT(offLane(r), 0.5);
  EXPECT_GT(r.states.size(), fast.states.size()); // turning takes time
  EXPECT_NEAR(std::remainder(r.states.back()[2] - M_PI, 2 * M_PI), 0.0, 1e-9);
}

TEST(Corridor, WaitsForACrossingRobot) {
  Fixture f;
  CorridorProblem p = f.problem({1, 3, 0}, {5, 3, 0}, 0.0);
  p.width = 0.3; // too narrow to dodge
  p.keepOuts = {straight({3, 1, 0}, {3, 5, 0}, 0.5)};
  const CorridorResult r = planCorridor(p);
  expectSound(p, r);
}

// A robot parked across the corridor for 40 s, then driving off: the search waits in front
// of it. Safe intervals make waiting one search state per cell instead of one per step: the
// old per-step A* needed far more than its 150,000 expansions for a wait this long.
TEST(Corridor, WaitsLongInFewExpansions) {
  Fixture f;
  f.env = openEnv(12);
  CorridorProblem p = f.problem({1, 3, 0}, {9, 3, 0}, 0.0);
  p.width = 0.3; // too narrow to dodge
  p.keepOuts = {leavingAt({5, 3, 0}, {5, 11, 0}, 0.5, 40.0)};
  const CorridorResult r = planCorridor(p);
  expectSound(p, r);
  EXPECT_GE(static_cast<double>(r.states.size() - 1) * p.dt, 40.0);
  EXPECT_LT(r.expansions, 20'000);
}

// A keep-out that is there only during its own time span (a CBS constraint): the robot
// waits while it crosses the lane, and may stand where it ended once it is gone; the same
// motion as a robot that stays at its last position takes the goal for good.
TEST(Corridor, PassingKeepOutsAreGoneAfterTheirSpan) {
  Fixture f;
  CorridorProblem p = f.problem({1, 3, 0}, {5, 3, 0}, 0.0);
  p.width = 0.3; // too narrow to dodge
  const Motion crossing = straight({3, 1, 0}, {3, 5, 0}, 0.5);
  Motion ending = straight({5, 1, 0}, {5, 3.1, 0}, 0.5);
  ending.pos.push_back({5, 3.1, 0});
  ending.times.push_back(6.0);
  p.passing = {crossing, ending};
  const CorridorResult r = planCorridor(p);
  ASSERT_TRUE(r.success) << statusName(r.status);
  const Model &m = *f.model;
  for (size_t k = 0; k < r.states.size(); ++k) {
    const double t = static_cast<double>(k) * p.dt;
    for (const Motion &o : p.passing)
      if (t >= o.start() && t <= o.end())
        EXPECT_GE((m.position(r.states[k]) - o.at(t)).norm(), p.query.radius + o.radius) << "step " << k;
  }
  EXPECT_GE(static_cast<double>(r.states.size() - 1) * p.dt, ending.end()); // waited for the goal
  p.keepOuts = {ending};
  p.passing = {crossing};
  EXPECT_EQ(planCorridor(p).status, CorridorStatus::GoalTaken);
}

TEST(Corridor, GoalTakenForGood) {
  Fixture f;
  CorridorProblem p = f.problem({1, 3, 0}, {5, 3, 0}, 0.0);
  p.keepOuts = {straight({5, 1, 0}, {5, 3.1, 0}, 0.5)};
  const CorridorResult r = planCorridor(p);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, CorridorStatus::GoalTaken);
}

// A robot parked 0.5 m beside the goal: no point of the goal region (0.1 m around the goal)
// clears it by the full margin (0.28 + 0.28 + 0.05 m), but the goal cells on the far side
// clear it by the rest margin, the optimiser's own 0.02 m: the goal is not taken.
TEST(Corridor, RestsBesideARobotParkedNextToTheGoal) {
  Fixture f;
  CorridorProblem p = f.problem({1, 3, 0}, {5, 3, 0}, 0.0);
  Motion parked;
  parked.radius = 0.28;
  parked.pos = {{5, 3.5, 0}};
  parked.times = {0.0};
  p.keepOuts = {parked};
  ASSERT_LT(0.5 + 0.1, 2 * 0.28 + p.margin);
  const CorridorResult r = planCorridor(p);
  expectSound(p, r);
  const Eigen::Vector3d end = f.model->position(r.states.back());
  EXPECT_GE((end - parked.pos.front()).norm(), 2 * 0.28 + p.restMargin - 1e-9);
  // The same goal region held to the full margin is taken for good.
  p.restMargin = p.margin;
  EXPECT_EQ(planCorridor(p).status, CorridorStatus::GoalTaken);
}

// A start 0.30 m from an obstacle, nearer than the radius and the margin (0.33 m) allow a
// cell (a box robot whose cover disc is that near): the search leaves it moving away from
// the obstacle, the clearance it asks for growing from what the start has, and never
// touches it.
TEST(Corridor, LeavesAStartNearerAnObstacleThanTheMargin) {
  Fixture f;
  Obstacle below;
  below.center = {1.0, 2.2, 0.0};
  below.half = {0.5, 0.5, 0.0};
  f.env.obstacles = {below};
  const CorridorProblem p = f.problem({1, 3, 0}, {5, 3, 0}, 0.0);
  ASSERT_NEAR(f.env.obstacleDistance({1, 3, 0}), 0.30, 1e-9);
  ASSERT_LT(0.30, p.query.radius + p.margin);
  const CorridorResult r = planCorridor(p);
  expectSound(p, r);
  for (const Vec &x : r.states)
    EXPECT_GT(f.env.obstacleDistance(f.model->position(x)), p.query.radius);
}

TEST(Corridor, NoPathPastARobotParkedInANarrowCorridor) {
  Fixture f;
  CorridorProblem p = f.problem({1, 3, 0}, {5, 3, 0}, 0.0);
  p.width = 0.3;
  p.maxSteps = 100;
  p.keepOuts = {straight({3, 1, 0}, {3, 3, 0}, 0.5)};
  const CorridorResult r = planCorridor(p);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, CorridorStatus::NoPath);
  // The detail says how far it got: short of the robot parked at x = 3, 2 m from the
  // goal; nobody comes near its start.
  const std::string lead = "came within ";
  ASSERT_EQ(r.detail.rfind(lead, 0), 0u) << r.detail;
  const double nearest = std::stod(r.detail.substr(lead.size()));
  EXPECT_GT(nearest, 2.0);
  EXPECT_LT(nearest, 4.0);
  EXPECT_NE(r.detail.find("the start is clear until"), std::string::npos) << r.detail;
}

TEST(Corridor, Deterministic) {
  Fixture f;
  CorridorProblem p = f.headOn();
  p.keepOuts.push_back(straight({3, 1, 0}, {3, 5, 0}, 0.5));
  const CorridorResult a = planCorridor(p), b = planCorridor(p);
  ASSERT_TRUE(a.success) << statusName(a.status);
  EXPECT_EQ(a.states, b.states);
  EXPECT_EQ(a.expansions, b.expansions);
}

} // namespace
} // namespace karc
