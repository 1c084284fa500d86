// Timed corridors for the car with its trailer: the car waits on, or curves around, what is
// in its way, and never turns on the spot; among a crossing robot the prioritised optimiser
// plans it from that warm start, and the checker accepts the plan.
#include "karc/engine/guide/car_corridor.hpp"

#include "engine/optimize/straight_robot.hpp"
#include "karc/check/checker.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace karc {
namespace {

const Model &carModel() { return *makeModel("car_first_order_with_1_trailers_0"); }

Environment field() {
  Environment env;
  env.min = {0, 0, 0};
  env.max = {6, 6, 0};
  return env;
}

/// A unicycle1 driving up the line x = 3 from y = 0.5 at 0.5 m/s: at (3, 3) after 5 s, when
/// the car, at its 0.4 m/s cruise speed from (1, 3), would be there too.
Trajectory crossing() {
  const Model &u = *makeModel("unicycle1");
  Trajectory t;
  t.states = {u.restState({3, 0.5, 0}, M_PI / 2)};
  for (int k = 0; k < 100; ++k)
    t.push(u, Eigen::Vector2d(0.5, 0.0), kMaxStepDuration);
  return t;
}

CorridorProblem carProblem(const Environment &env, std::vector<Motion> keepOuts) {
  CorridorProblem p;
  p.env = &env;
  p.query.model = &carModel();
  p.query.radius = carModel().radius();
  p.query.footprint = carModel().footprint();
  p.query.start = carModel().restState({1, 3, 0}, 0.0);
  p.query.goal = carModel().restState({5, 3, 0}, 0.0);
  p.path = {{1, 3, 0}, {5, 3, 0}};
  p.dt = 0.2;
  p.keepOuts = std::move(keepOuts);
  return p;
}

/// Drivable (each step along the heading, turning by at most its distance over the turning
/// radius, the hitch within its limit) and clear of every keep-out at every step and half
/// step by the radii; start first, end in the goal region.
void expectDrivableAndClear(const CorridorProblem &p, const CorridorResult &r) {
  ASSERT_TRUE(r.success) << statusName(r.status);
  const Model &m = *p.query.model;
  EXPECT_EQ(r.states.front(), p.query.start);
  EXPECT_LE((m.position(r.states.back()) - m.position(p.query.goal)).norm(), 0.1 + 1e-9);
  const double own = passRadius(p.query.footprint, p.query.radius);
  for (size_t k = 0; k + 1 < r.states.size(); ++k) {
    const Vec &a = r.states[k], &b = r.states[k + 1];
    const Eigen::Vector2d d = b.head<2>() - a.head<2>();
    const double ds = d.norm();
    EXPECT_LE(std::abs(wrapAngle(b[2] - a[2])), ds / m.minTurningRadius() + 1e-9) << "step " << k;
    const double mid = a[2] + 0.5 * wrapAngle(b[2] - a[2]);
    EXPECT_NEAR(std::abs(d.dot(Eigen::Vector2d(std::cos(mid), std::sin(mid)))), ds, 1e-3 * ds + 1e-12) << k;
    EXPECT_TRUE(m.withinBounds(b)) << "hitch " << b[2] - b[3] << " at step " << k + 1;
    for (const Motion &o : p.keepOuts)
      for (double s : {0.0, 0.5, 1.0}) {
        const Eigen::Vector3d q = m.position(a) + s * (m.position(b) - m.position(a));
        EXPECT_GE((q - o.at(p.t0 + (static_cast<double>(k) + s) * p.dt)).norm(), own + o.radius) << "step " << k;
      }
  }
}

TEST(CarCorridor, WaitsOnItsCurveForACrossingRobot) {
  const Environment env = field();
  const Model &u = *makeModel("unicycle1");
  const CorridorProblem alone = carProblem(env, {});
  const CorridorProblem p = carProblem(env, {motionOf(u, crossing(), u.radius())});
  const CorridorResult free = planCarCorridor(alone, GoalRegion{{5, 3, 0}, 0.1, p.restMargin});
  const CorridorResult r = planCarCorridor(p, GoalRegion{{5, 3, 0}, 0.1, p.restMargin});
  expectDrivableAndClear(alone, free);
  expectDrivableAndClear(p, r);
  EXPECT_GT(r.states.size(), free.states.size()); // it let the other robot pass
  // planCorridor takes the car's timing, not the grid's turns on the spot.
  EXPECT_EQ(planCorridor(p).states, r.states);
}

// A robot parked for good in the middle of the lane: waiting cannot get past it, so the
// car's curve goes around it.
TEST(CarCorridor, CurvesAroundARobotParkedOnTheWay) {
  const Environment env = field();
  Motion parked;
  parked.radius = 0.28;
  parked.pos = {{3, 3, 0}};
  parked.times = {0.0};
  const CorridorProblem p = carProblem(env, {parked});
  const CorridorResult r = planCarCorridor(p, GoalRegion{{5, 3, 0}, 0.1, p.restMargin});
  expectDrivableAndClear(p, r);
}

TEST(CarCorridor, PrioritizedCarAmongACrossingRobotPassesTheChecker) {
  const Environment env = field();
  // The warm start a straight guide gives: the corridor search times the car's own curve.
  std::vector<Vec> warm;
  for (int k = 0; k <= 100; ++k)
    warm.push_back(carModel().restState({1 + 0.04 * k, 3, 0}, 0.0));
  test::expectPlannedBesideAndChecked(env, carProblem(env, {}).query, warm, *makeModel("unicycle1"), crossing());
}

} // namespace
} // namespace karc
