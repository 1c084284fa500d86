#include "karc/check/motion.hpp"
#include "karc/engine/guide/guide.hpp"
#include "karc/scenario/scenarios.hpp"

#include "worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

namespace karc {
namespace {

using test::box;

Vec vec3(double a, double b, double c) { return Eigen::Vector3d(a, b, c); }

/// [0,6]x[0,4] with a wall at x = 3 that leaves a gap near the top.
Environment wallEnv() {
  Environment env;
  env.min = {0, 0, 0};
  env.max = {6, 4, 0};
  env.obstacles = {box(3, 1.4, 0.2, 1.4)};
  return env;
}

Environment openEnv(double side) {
  Environment env;
  env.min = {0, 0, 0};
  env.max = {side, side, 0};
  return env;
}

RobotQuery query(const char *model, Vec start, Vec goal) {
  RobotQuery q;
  q.model = makeModel(model).get();
  q.radius = q.model->radius();
  q.start = std::move(start);
  q.goal = std::move(goal);
  return q;
}

/// Every step collision-free for the footprint, inside the workspace, no faster than cruise
/// speed and turn rate, on the common step; first state the start, last the goal.
void expectSound(const Environment &env, const RobotQuery &q, const GuidePath &g, double dt) {
  const Model &m = *q.model;
  ASSERT_GE(g.states.size(), 2u);
  ASSERT_EQ(g.states.size(), g.times.size());
  EXPECT_EQ(g.states.front(), q.start);
  EXPECT_LT(m.distance(g.states.back(), q.goal), 1e-12);
  const auto pos = g.positions();
  double travelled = 0.0;
  for (size_t k = 0; k + 1 < g.states.size(); ++k) {
    EXPECT_NEAR(g.times[k + 1] - g.times[k], dt, 1e-9);
    EXPECT_TRUE(env.inside(pos[k + 1]));
    EXPECT_LT(env.collidingObstacle(pos[k], pos[k + 1], q.radius), 0) << "step " << k;
    const double d = (pos[k + 1] - pos[k]).norm();
    EXPECT_LE(d, m.cruiseSpeed() * dt + 1e-9) << "step " << k;
    if (m.maxTurnRate() > 0)
      EXPECT_LE(std::abs(m.heading(g.states[k + 1]) - m.heading(g.states[k])), m.maxTurnRate() * dt + 1e-9)
          << "step " << k;
    travelled += d;
  }
  EXPECT_NEAR(travelled, g.length, 1e-6);
}

TEST(Guide, StraightLineWhenFree) {
  const Environment env = openEnv(6);
  const RobotQuery q = query("unicycle1", vec3(1, 3, 0), vec3(5, 3, 0));
  GuideOptions opt;
  auto g = planGuide(env, q, opt);
  ASSERT_TRUE(g);
  expectSound(env, q, *g, opt.dt);
  EXPECT_NEAR(g->length, 4.0, 1e-12);
  // 4 m at 0.4 m/s: 10 s.
  EXPECT_NEAR(g->times.back(), 10.0, 1e-9);
  for (const auto &x : g->states)
    EXPECT_EQ(x[1], 3.0);
}

TEST(Guide, AroundAWallWithTurnsInPlace) {
  const Environment env = wallEnv();
  // Start facing north, goal facing south: the guide turns in place at both ends.
  const RobotQuery q = query("unicycle1", vec3(1, 1, std::numbers::pi / 2), vec3(5, 1, -std::numbers::pi / 2));
  GuideOptions opt;
  opt.seed = 3;
  auto g = planGuide(env, q, opt);
  ASSERT_TRUE(g);
  expectSound(env, q, *g, opt.dt);
  EXPECT_GT(g->length, 4.0);
  // The first step turns without moving.
  EXPECT_EQ(g->positions()[1], g->positions()[0]);
  EXPECT_NE(g->states[1][2], g->states[0][2]);
  // The footprint passes through the gap above the wall, with the extra clearance.
  const auto pos = g->positions();
  double highest = 0;
  for (size_t k = 0; k + 1 < pos.size(); ++k) {
    highest = std::max(highest, pos[k].y());
    EXPECT_LT(env.collidingObstacle(pos[k], pos[k + 1], q.radius + opt.clearance - 1e-9), 0);
  }
  EXPECT_GT(highest, 2.8 + q.radius);
}

TEST(Guide, VelocitiesFollowTheTiming) {
  const Environment env = wallEnv();
  const RobotQuery q = query("double_integrator", Vec::Zero(4), Vec::Zero(4));
  RobotQuery di = q;
  di.start.head(2) << 1, 1;
  di.goal.head(2) << 5, 1;
  GuideOptions opt;
  auto g = planGuide(env, di, opt);
  ASSERT_TRUE(g);
  expectSound(env, di, *g, opt.dt);
  EXPECT_EQ(g->states.back(), di.goal);
  // Inner states carry the velocity of the step they start (x[k+1] = x[k] + v[k] dt).
  for (size_t k = 1; k + 1 < g->states.size(); ++k) {
    const Vec &x = g->states[k], &y = g->states[k + 1];
    EXPECT_NEAR((y.head(2) - x.head(2) - x.tail(2) * opt.dt).norm(), 0.0, 1e-9) << k;
  }
}

TEST(Guide, QuadrotorAroundASphere) {
  Environment env;
  env.dim = 3;
  env.min = {0, 0, 0};
  env.max = {4, 4, 4};
  Obstacle o;
  o.type = Obstacle::Type::Sphere;
  o.center = {2, 2, 2};
  o.radius = 0.8;
  env.obstacles = {o};
  RobotQuery q = query("quadrotor", Vec::Zero(12), Vec::Zero(12));
  q.start.head(3) << 0.5, 2, 2;
  q.goal.head(3) << 3.5, 2, 2;
  q.goal[5] = 1.0; // turn the yaw on the spot at the end
  GuideOptions opt;
  auto g = planGuide(env, q, opt);
  ASSERT_TRUE(g);
  expectSound(env, q, *g, opt.dt);
  EXPECT_EQ(g->states.back(), q.goal);
}

TEST(Guide, DeterministicPerSeedAndAcrossThreads) {
  const Environment env = wallEnv();
  const RobotQuery q = query("unicycle1", vec3(1, 1, 0), vec3(5, 1, 0));
  GuideOptions opt;
  opt.seed = 11;
  const auto a = planGuide(env, q, opt);
  const auto b = planGuide(env, q, opt);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->states, b->states);
  std::optional<GuidePath> t1, t2;
  std::thread th1([&] { t1 = planGuide(env, q, opt); });
  std::thread th2([&] { t2 = planGuide(env, q, opt); });
  th1.join();
  th2.join();
  ASSERT_TRUE(t1 && t2);
  EXPECT_EQ(t1->states, a->states);
  EXPECT_EQ(t2->states, a->states);
}

TEST(Guide, NoPathWhenWalledOff) {
  Environment env = openEnv(4);
  env.obstacles = {box(2, 2, 0.2, 2.0)};
  const RobotQuery q = query("unicycle1", vec3(1, 2, 0), vec3(3, 2, 0));
  GuideOptions opt;
  opt.deadline = Deadline(0.2);
  EXPECT_FALSE(planGuide(env, q, opt));
}

TEST(GroupGuide, SwapIsConflictFreeInContinuousTime) {
  const Environment env = openEnv(5);
  std::vector<RobotQuery> qs = {query("unicycle_first_order_0_sphere", vec3(1, 2.5, 0), vec3(4, 2.5, 0)),
                                query("unicycle_first_order_0_sphere", vec3(4, 2.5, 3.14), vec3(1, 2.5, 3.14))};
  GuideOptions opt;
  opt.seed = 5;
  auto gs = planGroupGuide(env, qs, opt);
  ASSERT_TRUE(gs);
  ASSERT_EQ(gs->size(), 2u);
  std::vector<Motion> motions;
  for (size_t i = 0; i < qs.size(); ++i) {
    const GuidePath &g = (*gs)[i];
    expectSound(env, qs[i], g, opt.dt);
    Motion m;
    m.pos = g.positions();
    m.times = g.times;
    m.radius = qs[i].radius;
    motions.push_back(m);
  }
  EXPECT_EQ((*gs)[0].times, (*gs)[1].times);
  EXPECT_FALSE(firstConflict(motions));
  // With the requested extra clearance, too.
  EXPECT_GE(minClearance(motions[0], motions[1]), opt.clearance - 1e-9);
  const auto again = planGroupGuide(env, qs, opt);
  ASSERT_TRUE(again);
  EXPECT_EQ((*again)[0].states, (*gs)[0].states);
}

// Two robots swapping ends of a corridor 1 m wide, too narrow to pass (two 0.28 m discs
// need 1.12 m): no joint path exists. With no clock at all the search ends on its
// iteration count, on any machine; without one it would run to the deadline.
TEST(GroupGuide, EndsOnItsIterationsWhereNoJointPathExists) {
  Environment env = openEnv(6);
  env.obstacles = {box(3, 0.5, 3, 0.5), box(3, 4, 3, 2)}; // the corridor: 1 <= y <= 2
  const std::vector<RobotQuery> qs = {query("unicycle1", vec3(0.5, 1.5, 0), vec3(5.5, 1.5, 0)),
                                      query("unicycle1", vec3(5.5, 1.5, 3.14), vec3(0.5, 1.5, 3.14))};
  GuideOptions opt;
  opt.seed = 3;
  opt.deadline = Deadline::never();
  opt.maxIterations = 2'000;
  EXPECT_FALSE(planGroupGuide(env, qs, opt));
  // A corridor wide enough to pass: found within the same count.
  env.obstacles.pop_back();
  EXPECT_TRUE(planGroupGuide(env, qs, opt));
}

TEST(GroupGuide, FindsTheWayThroughACorridorOneRobotWide) {
  // The quadrotor inlet: the corridor leaves each centre 0.1 m of play in y and z, so joint
  // samples must put every robot in free space for RRT-Connect to get through quickly.
  const Instance inst = makeScenario("quadrotor-inlet", 2);
  const std::vector<RobotQuery> qs = {queryOf(inst, 0), queryOf(inst, 1)};
  GuideOptions go;
  go.seed = 1;
  go.deadline = Deadline(60.0);
  const auto gg = planGroupGuide(inst.env, qs, go);
  ASSERT_TRUE(gg.has_value());
  std::vector<Motion> ms;
  for (size_t a = 0; a < 2; ++a) {
    Motion m;
    m.pos = (*gg)[a].positions();
    m.times = (*gg)[a].times;
    m.radius = qs[a].radius;
    ms.push_back(std::move(m));
  }
  EXPECT_FALSE(firstConflict(ms).has_value());
  // One of them leaves the corridor (y <= 1.35) for the pocket.
  double deepest = 0.0;
  for (const auto &m : ms)
    for (const auto &p : m.pos)
      deepest = std::max(deepest, p.y());
  EXPECT_GT(deepest, 1.35);
}

} // namespace
} // namespace karc
