// Car-like guides: the car with its trailer never turns on the spot nor tighter than its
// turning radius, keeps its hitch within the limit, backs out where it cannot turn, and
// the answer depends on the seed only.
#include "karc/engine/guide/car_guide.hpp"

#include "worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace karc {
namespace {

using test::box;

RobotQuery car(Vec start, Vec goal) {
  RobotQuery q;
  q.model = makeModel("car_first_order_with_1_trailers_0").get();
  q.radius = q.model->radius();
  q.footprint = q.model->footprint();
  q.start = std::move(start);
  q.goal = std::move(goal);
  return q;
}

Vec pose(double x, double y, double yaw) { return Eigen::Vector4d(x, y, yaw, yaw); }

/// Per step: no faster than the cruise speed forward (0.8 of the reverse speed backward),
/// the heading turning by at most the travelled distance over the model's turning radius
/// (so never on the spot), moving along the heading, the hitch within its limit and the
/// centre clear of the obstacles by the cover discs' radius; start first, goal last.
/// Returns the distance driven backwards.
double expectDrivable(const Environment &env, const RobotQuery &q, const GuidePath &g) {
  const Model &m = *q.model;
  EXPECT_GE(g.states.size(), 2u);
  EXPECT_EQ(g.states.front(), q.start);
  EXPECT_LT(m.distance(g.states.back(), q.goal), 1e-9);
  const double rmin = m.minTurningRadius(), dt = kMaxStepDuration, r = q.footprint.coverRadius();
  double reverse = 0.0;
  for (size_t k = 0; k + 1 < g.states.size(); ++k) {
    const Vec &a = g.states[k], &b = g.states[k + 1];
    const Eigen::Vector2d d = b.head<2>() - a.head<2>();
    const double ds = d.norm(), turn = std::abs(wrapAngle(b[2] - a[2]));
    EXPECT_LE(ds, m.cruiseSpeed() * dt + 1e-9) << k;
    EXPECT_LE(turn, ds / rmin + 1e-9) << "step " << k << " turns " << turn << " over " << ds << " m";
    // Along the heading of the step's middle, forwards or backwards.
    const double mid = a[2] + 0.5 * wrapAngle(b[2] - a[2]);
    const double along = d.dot(Eigen::Vector2d(std::cos(mid), std::sin(mid)));
    EXPECT_NEAR(std::abs(along), ds, 1e-3 * ds + 1e-12) << k;
    if (along < 0) {
      EXPECT_LE(ds, 0.8 * m.maxReverseSpeed() * dt + 1e-9) << k;
      reverse += ds;
    }
    EXPECT_TRUE(m.withinBounds(b)) << "hitch " << b[2] - b[3] << " at step " << k + 1;
    EXPECT_LT(env.collidingObstacle(m.position(b), r), 0) << k + 1;
  }
  return reverse;
}

TEST(CarGuide, TurningRadiusOfTheCarWithItsTrailer) {
  // d / sin(pi / 4) for the hitch 0.5 m: the steering's 0.25 / tan(pi / 3) = 0.14 m is tighter.
  EXPECT_NEAR(makeModel("car_first_order_with_1_trailers_0")->minTurningRadius(), 0.5 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(makeModel("unicycle_first_order_0")->minTurningRadius(), 0.0);
}

TEST(CarGuide, UTurnAroundAnObstacleOnArcs) {
  // Start facing away from the goal, a block between: the car must turn around on arcs.
  Environment env;
  env.min = {0, 0, 0};
  env.max = {6, 5, 0};
  env.obstacles = {box(3, 2.5, 0.3, 0.8)};
  const RobotQuery q = car(pose(1.5, 2.5, std::numbers::pi), pose(4.8, 2.5, 0));
  GuideOptions opt;
  opt.seed = 3;
  const auto g = planCarGuide(env, q, opt);
  ASSERT_TRUE(g);
  EXPECT_EQ(expectDrivable(env, q, *g), 0.0); // room to turn: forward only
  // Half a turn at least, and farther than the straight line.
  double turned = 0.0;
  for (size_t k = 0; k + 1 < g->states.size(); ++k)
    turned += std::abs(wrapAngle(g->states[k + 1][2] - g->states[k][2]));
  EXPECT_GT(turned, std::numbers::pi - 1e-6);
  EXPECT_GT(g->length, 3.3);
  // planGuide takes this guide for car-like models.
  const auto viaPlanGuide = planGuide(env, q, opt);
  ASSERT_TRUE(viaPlanGuide);
  EXPECT_EQ(viaPlanGuide->states, g->states);
}

TEST(CarGuide, BacksOutOfADeadEndTooNarrowToTurnIn) {
  // A dead-end corridor 0.9 m wide (its centre band far narrower than a turning circle),
  // the car in it facing the end: only a Reeds-Shepp path with a reverse piece gets out.
  Environment env;
  env.min = {0, 0, 0};
  env.max = {6, 4, 0};
  env.obstacles = {box(1.25, 2.65, 1.25, 0.2), box(1.25, 1.35, 1.25, 0.2), box(0.1, 2.0, 0.1, 0.45)};
  const RobotQuery q = car(pose(1.3, 2.0, std::numbers::pi), pose(4.5, 2.0, 0));
  GuideOptions opt;
  opt.seed = 1;
  opt.deadline = Deadline(4.0);
  const auto g = planCarGuide(env, q, opt);
  ASSERT_TRUE(g);
  EXPECT_GT(expectDrivable(env, q, *g), 0.5);
}

TEST(CarGuide, SameSeedSameGuide) {
  Environment env;
  env.min = {0, 0, 0};
  env.max = {5, 5, 0};
  env.obstacles = {box(2.5, 2.5, 0.25, 0.25), box(1.5, 3.8, 0.4, 0.3)};
  const RobotQuery q = car(pose(0.8, 0.8, 1.0), pose(4.2, 4.2, -2.0));
  GuideOptions opt;
  opt.seed = 7;
  const auto a = planCarGuide(env, q, opt), b = planCarGuide(env, q, opt);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->states, b->states);
  expectDrivable(env, q, *a);
}

} // namespace
} // namespace karc
