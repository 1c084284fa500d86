// The exact checker: one hand-made solution per kind of violation, and valid ones it must accept.
#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace karc {
namespace {

constexpr double kPi = std::numbers::pi;

Vec v(std::initializer_list<double> l) {
  Vec r(static_cast<Eigen::Index>(l.size()));
  Eigen::Index i = 0;
  for (double d : l)
    r[i++] = d;
  return r;
}

Obstacle box(Eigen::Vector3d center, Eigen::Vector3d size) {
  Obstacle o;
  o.type = Obstacle::Type::Box;
  o.center = center;
  o.half = size / 2;
  return o;
}

Obstacle sphere(Eigen::Vector3d center, double r) {
  Obstacle o;
  o.type = Obstacle::Type::Sphere;
  o.center = center;
  o.radius = r;
  return o;
}

RobotSpec robot(const std::string &type, Vec start, Vec goal, double radius = 0.0) {
  RobotSpec r;
  r.type = type;
  r.model = makeModel(type);
  r.start = std::move(start);
  r.goal = std::move(goal);
  r.radius = radius > 0 ? radius : r.model->radius();
  return r;
}

/// A valid problem (validateInstance would throw otherwise) in [0, hi]^dim.
Instance instance(std::vector<RobotSpec> robots, std::vector<Obstacle> obstacles = {}, double hi = 4.0, int dim = 2) {
  Instance inst;
  inst.env.dim = dim;
  inst.env.max = Eigen::Vector3d::Zero();
  inst.env.max.head(dim).setConstant(hi);
  inst.env.obstacles = std::move(obstacles);
  inst.robots = std::move(robots);
  validateInstance(inst);
  return inst;
}

Trajectory from(const Vec &x0) {
  Trajectory t;
  t.states = {x0};
  return t;
}

void drive(Trajectory &t, const Model &m, const Vec &u, int steps, double dt = kMaxStepDuration) {
  for (int k = 0; k < steps; ++k)
    t.push(m, u, dt);
}

Solution solution(std::vector<Trajectory> trajs) {
  Solution s;
  s.result = std::move(trajs);
  s.updateCost();
  return s;
}

const Model &unicycle() { return *makeModel("unicycle1"); }

/// Exactly one violation, of this kind, robot, other and step.
void expectOne(const CheckReport &rep, const std::string &kind, int robot, int other, int step) {
  ASSERT_EQ(rep.violations.size(), 1u) << (rep.violations.empty() ? "" : describe(rep.violations[0]));
  const Violation &x = rep.violations[0];
  EXPECT_EQ(kindName(x.kind), kind) << describe(x);
  EXPECT_EQ(x.robot, robot) << describe(x);
  EXPECT_EQ(x.other, other) << describe(x);
  EXPECT_EQ(x.step, step) << describe(x);
}

// One unicycle from (1, 1) to (1.5, 1): ten steps at full speed.
Instance straightLine() { return instance({robot("unicycle1", v({1, 1, 0}), v({1.5, 1, 0}))}); }
Trajectory straightTraj() {
  Trajectory t = from(v({1, 1, 0}));
  drive(t, unicycle(), v({0.5, 0}), 10);
  return t;
}

TEST(Checker, AcceptsAStraightLine) {
  const CheckReport rep = checkSolution(straightLine(), solution({straightTraj()}));
  EXPECT_TRUE(rep.valid()) << describe(rep.violations[0]);
  EXPECT_NEAR(rep.cost, 1.0, 1e-12);
  EXPECT_NEAR(rep.makespan, 1.0, 1e-12);
}

TEST(Checker, RejectsWrongStart) {
  Trajectory t = from(v({1.2, 1, 0}));
  drive(t, unicycle(), v({0.5, 0}), 6);
  expectOne(checkSolution(straightLine(), solution({t})), "start", 0, -1, 0);
}

// Issue 16: [1e308, -1e308] made the pairwise check read past a buffer at t = NaN. The
// reader refuses such files; a program handing them over gets a state violation.
TEST(Checker, StatesBeyondTheNumericRangeAreViolationsNotOverflows) {
  const Instance two =
      instance({robot("unicycle1", v({1, 1, 0}), v({1.5, 1, 0})), robot("unicycle1", v({1, 3, 0}), v({1.5, 3, 0}))});
  Trajectory wild = from(v({1, 1, 0}));
  wild.states.push_back(v({1e308, -1e308, 0}));
  wild.actions.push_back(v({0.5, 0}));
  wild.durations.push_back(0.1);
  Trajectory other = from(v({1, 3, 0}));
  drive(other, unicycle(), v({0.5, 0}), 10);
  const CheckReport rep = checkSolution(two, solution({wild, other}));
  ASSERT_FALSE(rep.valid());
  bool outOfRange = false;
  for (const Violation &x : rep.violations) {
    EXPECT_NE(x.kind, ViolationKind::Collision) << describe(x);
    outOfRange |= x.kind == ViolationKind::State && x.step == 1 && x.message.find("numeric range") != std::string::npos;
  }
  EXPECT_TRUE(outOfRange);
}

TEST(Checker, RejectsGoalNotReached) {
  Trajectory t = from(v({1, 1, 0}));
  drive(t, unicycle(), v({0.5, 0}), 4); // ends 0.3 short, tolerance 0.2
  expectOne(checkSolution(straightLine(), solution({t})), "goal", 0, -1, 4);
}

TEST(Checker, RejectsWrongLengths) {
  const Instance inst = straightLine();
  std::vector<Trajectory> bad(6, straightTraj());
  bad[0].actions.pop_back();
  bad[1].durations.pop_back();
  bad[2].states[3] = v({1, 1});
  bad[3].actions[2] = v({0.5, 0, 0});
  bad[4].states.clear();
  bad[5].states.push_back(bad[5].states.back());
  for (size_t i = 0; i < bad.size(); ++i) {
    SCOPED_TRACE(i);
    expectOne(checkSolution(inst, solution({bad[i]})), "length", 0, -1, -1);
  }
  // One trajectory for two robots.
  const Instance two =
      instance({robot("unicycle1", v({1, 1, 0}), v({1.5, 1, 0})), robot("unicycle1", v({1, 3, 0}), v({1.5, 3, 0}))});
  expectOne(checkSolution(two, solution({straightTraj()})), "length", -1, -1, -1);
}

TEST(Checker, RejectsDurationsOutsideTheInterval) {
  const Instance inst =
      instance({robot("unicycle1", v({1, 1, 0}), v({1.5, 1, 0})), robot("unicycle1", v({1, 3, 0}), v({1.5, 3, 0}))});
  Trajectory other = from(v({1, 3, 0}));
  drive(other, unicycle(), v({0.5, 0}), 10);
  for (double dt : {0.0, -0.05, 0.2, 0.1000001}) {
    SCOPED_TRACE(dt);
    Trajectory t = from(v({1, 1, 0}));
    drive(t, unicycle(), v({0.5, 0}), 3);
    t.push(unicycle(), v({0.5, 0}), dt);
    drive(t, unicycle(), v({0.5, 0}), 6);
    expectOne(checkSolution(inst, solution({t, other})), "duration", 0, -1, 3);
  }
  // Shorter steps are fine.
  Trajectory fine = from(v({1, 1, 0}));
  drive(fine, unicycle(), v({0.5, 0}), 20, 0.05);
  EXPECT_TRUE(checkSolution(inst, solution({fine, other})).valid());
}

TEST(Checker, RejectsEulerStepsOffByMoreThanTheTolerance) {
  const Instance inst = straightLine();
  Trajectory t = straightTraj();
  t.states.back()[1] += 2 * kDynamicsTolerance;
  expectOne(checkSolution(inst, solution({t})), "dynamics", 0, -1, 9);
  t = straightTraj();
  t.states[4][0] -= 2 * kDynamicsTolerance; // breaks the step into it and the step out of it
  const CheckReport rep = checkSolution(inst, solution({t}));
  ASSERT_EQ(rep.violations.size(), 2u);
  EXPECT_EQ(rep.violations[0].kind, ViolationKind::Dynamics);
  EXPECT_EQ(rep.violations[0].step, 3);
  EXPECT_EQ(rep.violations[1].step, 4);
  // Within the tolerance, and a full turn of the heading, are accepted.
  t = straightTraj();
  t.states.back()[1] += 0.5 * kDynamicsTolerance;
  t.states.back()[2] += 2 * kPi;
  EXPECT_TRUE(checkSolution(inst, solution({t})).valid());
}

TEST(Checker, RejectsControlsOutOfBounds) {
  const Instance inst = straightLine();
  Trajectory t = from(v({1, 1, 0}));
  drive(t, unicycle(), v({0.5, 0}), 2);
  t.push(unicycle(), v({0.6, 0}), 0.1);
  drive(t, unicycle(), v({0.5, 0}), 7);
  expectOne(checkSolution(inst, solution({t})), "control", 0, -1, 2);
  t = from(v({1, 1, 0}));
  t.push(unicycle(), v({0, -0.6}), 0.1);
  t.push(unicycle(), v({0, 0.6}), 0.1);
  drive(t, unicycle(), v({0.5, 0}), 10);
  const CheckReport rep = checkSolution(inst, solution({t}));
  ASSERT_EQ(rep.violations.size(), 2u);
  EXPECT_EQ(rep.violations[0].kind, ViolationKind::Control);
  EXPECT_EQ(rep.violations[1].kind, ViolationKind::Control);
  EXPECT_EQ(rep.violations[1].step, 1);
}

TEST(Checker, RejectsStatesOutOfBounds) {
  // unicycle2 speeds up past its 0.5 m/s limit, then brakes to rest at the goal.
  const Model &m = *makeModel("unicycle2");
  Trajectory t = from(v({0.5, 1, 0, 0, 0}));
  drive(t, m, v({0.25, 0}), 24);
  drive(t, m, v({-0.25, 0}), 24);
  const Instance inst = instance({robot("unicycle2", v({0.5, 1, 0, 0, 0}), v({t.states.back()[0], 1, 0, 0, 0}))});
  const CheckReport rep = checkSolution(inst, solution({t}));
  ASSERT_FALSE(rep.violations.empty());
  EXPECT_EQ(rep.violations.front().step, 21); // v = 0.525
  for (const auto &x : rep.violations) {
    EXPECT_EQ(x.kind, ViolationKind::State) << describe(x);
    EXPECT_EQ(x.robot, 0);
    EXPECT_GT(t.states[static_cast<size_t>(x.step)][3], 0.5);
  }
}

TEST(Checker, RejectsFootprintCentreOutsideTheWorkspace) {
  // Steps of exactly 1/32 m: the centre reaches x = 3 (the border, allowed) at state 8.
  const Instance inst = instance({robot("unicycle1", v({2.75, 1.5, 0}), v({2.75, 1.5, 0}))}, {}, 3.0);
  Trajectory t = from(v({2.75, 1.5, 0}));
  drive(t, unicycle(), v({0.5, 0}), 10, 0.0625);
  drive(t, unicycle(), v({-0.5, 0}), 10, 0.0625);
  ASSERT_EQ(t.states[8][0], 3.0);
  const CheckReport rep = checkSolution(inst, solution({t}));
  ASSERT_EQ(rep.violations.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(rep.violations[static_cast<size_t>(i)].kind, ViolationKind::Workspace);
    EXPECT_EQ(rep.violations[static_cast<size_t>(i)].step, 9 + i);
  }
}

/// Precondition of the between-knots tests: no knot of the trajectory touches an obstacle.
void expectKnotsFree(const Instance &inst, const Trajectory &t) {
  const auto &r = inst.robots[0];
  for (const auto &x : t.states)
    ASSERT_EQ(inst.env.collidingObstacle(r.model->position(x), r.radius), -1);
}

TEST(Checker, RejectsGrazingASphereBetweenTwoFreeStates) {
  // Centre passes 0.3795 from the centre of a 0.1 sphere: closer than 0.28 + 0.1 only mid-step.
  const double y = 2.0 - 0.3795;
  const Instance inst = instance({robot("unicycle1", v({1.975, y, 0}), v({2.025, y, 0}))},
                                 {box({3.5, 3.5, 0}, {0.2, 0.2, 0}), sphere({2, 2, 0}, 0.1)});
  Trajectory t = from(v({1.975, y, 0}));
  t.push(unicycle(), v({0.5, 0}), 0.1);
  expectKnotsFree(inst, t);
  expectOne(checkSolution(inst, solution({t})), "obstacle", 0, 1, 0);
}

TEST(Checker, RejectsCuttingABoxCornerBetweenTwoFreeStates) {
  // The box [1, 2]^2; the centre passes its corner (2, 2) at 0.2795 < 0.28 mid-step.
  const Eigen::Vector2d dir(std::cos(-kPi / 4), std::sin(-kPi / 4));
  const Eigen::Vector2d mid = Eigen::Vector2d(2, 2) + 0.2795 * Eigen::Vector2d(1, 1).normalized();
  const Eigen::Vector2d a = mid - 0.025 * dir;
  Trajectory t = from(v({a.x(), a.y(), -kPi / 4}));
  t.push(unicycle(), v({0.5, 0}), 0.1);
  const Vec &end = t.states.back();
  const Instance inst = instance({robot("unicycle1", t.states[0], end)},
                                 {box({1.5, 1.5, 0}, {1, 1, 0}), box({3.5, 0.5, 0}, {0.2, 0.2, 0})});
  expectKnotsFree(inst, t);
  expectOne(checkSolution(inst, solution({t})), "obstacle", 0, 0, 0);
}

TEST(Checker, RejectsAQuadrotorCuttingABoxEdgeBetweenTwoFreeStates) {
  // 3D: diagonal flight past the box edge x = 2, z = 2 at 0.195 < 0.2.
  const Model &q = *makeModel("quadrotor");
  const Eigen::Vector3d mid = Eigen::Vector3d(2, 2, 2) + 0.195 * Eigen::Vector3d(1, 0, 1).normalized();
  const Eigen::Vector3d a = mid - Eigen::Vector3d(0.05, 0, -0.05);
  Vec x0 = q.restState(a, 0);
  x0[6] = 1.0;
  x0[8] = -1.0;
  Trajectory t = from(x0);
  t.push(q, *q.holdControl(q.restState(a, 0)), 0.1);
  const Instance inst = instance({robot("quadrotor", x0, t.states.back())}, {box({1.5, 2, 1.5}, {1, 4, 1})}, 4.0, 3);
  expectKnotsFree(inst, t);
  expectOne(checkSolution(inst, solution({t})), "obstacle", 0, 0, 0);
}

// Conflict times are found with a slack of 1e-9 on the radii (check/motion.hpp): hence 1e-6 below.

TEST(Checker, RejectsRobotsCollidingAtAKnot) {
  // Robot 1 drives into the waiting robot 0 and back out.
  const Instance inst =
      instance({robot("unicycle1", v({1, 1, 0}), v({1, 1, 0})), robot("unicycle1", v({2, 1, kPi}), v({2, 1, kPi}))});
  Trajectory a = from(v({1, 1, 0}));
  drive(a, unicycle(), v({0, 0}), 22);
  Trajectory b = from(v({2, 1, kPi}));
  drive(b, unicycle(), v({0.5, 0}), 11);
  drive(b, unicycle(), v({-0.5, 0}), 11);
  ASSERT_LT((b.states[10] - a.states[10]).head<2>().norm(), 0.56);
  const CheckReport rep = checkSolution(inst, solution({a, b}));
  expectOne(rep, "collision", 0, 1, 8);
  EXPECT_NEAR(rep.violations[0].time, 0.88, 1e-6); // 2 - 0.5 t = 1 + 0.56
}

TEST(Checker, RejectsRobotsPassingThroughEachOtherBetweenKnots) {
  // Two small double integrators on one line swap sides within one step: apart at every knot.
  const Model &di = *makeModel("double_integrator");
  const Instance inst = instance({robot("double_integrator", v({1, 1, 0.5, 0}), v({2, 1, 0.5, 0}), 0.01),
                                  robot("double_integrator", v({2.03, 1, -0.5, 0}), v({1.03, 1, -0.5, 0}), 0.01)});
  Trajectory a = from(inst.robots[0].start), b = from(inst.robots[1].start);
  drive(a, di, v({0, 0}), 20);
  drive(b, di, v({0, 0}), 20);
  for (size_t k = 0; k < a.states.size(); ++k)
    ASSERT_GE((a.states[k] - b.states[k]).head<2>().norm(), 0.02) << k;
  const CheckReport rep = checkSolution(inst, solution({a, b}));
  expectOne(rep, "collision", 0, 1, 10);
  EXPECT_NEAR(rep.violations[0].time, 1.01, 1e-6);
}

TEST(Checker, RejectsRobotsGrazingBetweenKnots) {
  // Opposite lanes 0.559 apart (footprints need 0.56), passing each other mid-step.
  const Instance inst = instance({robot("unicycle1", v({1, 1, 0}), v({3.05, 1, 0})),
                                  robot("unicycle1", v({3.05, 1.559, kPi}), v({1, 1.559, kPi}))});
  Trajectory a = from(inst.robots[0].start), b = from(inst.robots[1].start);
  drive(a, unicycle(), v({0.5, 0}), 41);
  drive(b, unicycle(), v({0.5, 0}), 41);
  for (size_t k = 0; k < a.states.size(); ++k)
    ASSERT_GE((a.states[k] - b.states[k]).head<2>().norm(), 0.56) << k;
  const CheckReport rep = checkSolution(inst, solution({a, b}));
  expectOne(rep, "collision", 0, 1, 20);
  EXPECT_NEAR(rep.violations[0].time, 2.05 - std::sqrt(0.56 * 0.56 - 0.559 * 0.559), 1e-6);
}

TEST(Checker, AFinishedRobotStaysInTheWay) {
  // Robot 0 stops at (1.5, 1) after 1 s; robot 1 comes down x = 1.5 later and runs into it.
  const Instance inst = instance({robot("unicycle1", v({1, 1, 0}), v({1.5, 1, 0})),
                                  robot("unicycle1", v({1.5, 2.5, -kPi / 2}), v({1.5, 0.3, -kPi / 2}))});
  Trajectory b = from(inst.robots[1].start);
  drive(b, unicycle(), v({0.5, 0}), 44);
  const CheckReport rep = checkSolution(inst, solution({straightTraj(), b}));
  expectOne(rep, "collision", 0, 1, 10);
  EXPECT_NEAR(rep.violations[0].time, 1.88, 1e-6);
  EXPECT_NE(describe(rep.violations[0]).find("robot 0 step 10 t=1.88: collision"), std::string::npos);
}

TEST(Checker, AcceptsRobotsThatClearTheWayIn2D) {
  // As above, but robot 0 drives on to (2.2, 1): the closest approach is 0.707 at t = 2.
  const Instance inst = instance({robot("unicycle1", v({1, 1, 0}), v({2.2, 1, 0})),
                                  robot("unicycle1", v({1.5, 2.5, -kPi / 2}), v({1.5, 0.3, -kPi / 2}))});
  Trajectory a = from(inst.robots[0].start), b = from(inst.robots[1].start);
  drive(a, unicycle(), v({0.5, 0}), 24);
  drive(b, unicycle(), v({0.5, 0}), 44);
  const CheckReport rep = checkSolution(inst, solution({a, b}));
  EXPECT_TRUE(rep.valid()) << describe(rep.violations[0]);
  EXPECT_NEAR(rep.cost, 6.8, 1e-9);
  EXPECT_NEAR(rep.makespan, 4.4, 1e-9);
}

TEST(Checker, AcceptsQuadrotorsIn3D) {
  // Robot 0 climbs 1 m and settles; robot 1 hovers nearby for longer.
  const Model &q = *makeModel("quadrotor");
  const Vec s0 = q.restState({1, 1, 1}, 0), s1 = q.restState({2, 1, 1.5}, 0.5);
  Trajectory a = from(s0);
  drive(a, q, v({12.0, 0, 0, 0}), 4);
  drive(a, q, *q.holdControl(s0), 5);
  drive(a, q, v({2 * 9.81 - 12.0, 0, 0, 0}), 4);
  Trajectory b = from(s1);
  drive(b, q, *q.holdControl(s1), 30);
  ASSERT_NEAR(a.states.back()[8], 0.0, 1e-12);
  const Instance inst =
      instance({robot("quadrotor", s0, q.restState(q.position(a.states.back()), 0)), robot("quadrotor", s1, s1)},
               {box({1, 3, 1}, {1, 1, 1}), sphere({3, 3, 3}, 0.5)}, 4.0, 3);
  const CheckReport rep = checkSolution(inst, solution({a, b}));
  EXPECT_TRUE(rep.valid()) << describe(rep.violations[0]);
  EXPECT_NEAR(rep.makespan, 3.0, 1e-9);
  // Hovering leaves the state bit for bit where it was.
  EXPECT_EQ(b.states.back(), s1);
}

TEST(Checker, KeepOutsAreCheckedInContinuousTime) {
  const Trajectory t = straightTraj();
  const Motion m = motionOf(unicycle(), t, 0.28);
  Motion parked;
  parked.pos = {{1.3, 1.5, 0}};
  parked.times = {0.0};
  parked.radius = 0.28;
  Motion far = parked;
  far.pos = {{3, 3, 0}};
  const auto v = checkKeepOuts(m, {far, parked}, 4);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].kind, ViolationKind::Collision);
  EXPECT_EQ(v[0].robot, 4);
  EXPECT_EQ(v[0].other, 1);
  EXPECT_EQ(v[0].step, 0);
  // |(0.5 t - 0.3, -0.5)| = 0.56 first at t = 0.6 - 2 sqrt(0.56^2 - 0.5^2).
  EXPECT_NEAR(v[0].time, 0.6 - 2 * std::sqrt(0.56 * 0.56 - 0.25), 1e-6);
  EXPECT_TRUE(checkKeepOuts(m, {far}, 4).empty());
}

} // namespace
} // namespace karc
