// The exact checker in continuous time: obstacles grazed between two free knots, robots
// colliding at and between knots, a finished robot in the way, keep-outs, valid 2D and 3D passes.
#include "check/checker_scenes.hpp"
#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace karc {
namespace {

using namespace test;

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

// checkRobotInSolution: what checkSolution finds that involves one robot, and nothing else.
// Robot 1 drives through robot 0, which stands still; robot 2 stands far away.
TEST(Checker, OneRobotsPartOfTheCheck) {
  const Instance inst =
      instance({robot("unicycle1", v({2, 2, 0}), v({2, 2, 0})), robot("unicycle1", v({1, 2, 0}), v({3, 2, 0})),
                robot("unicycle1", v({6, 6, 0}), v({6, 6, 0}))},
               {}, 8.0);
  Trajectory through = from(v({1, 2, 0}));
  drive(through, unicycle(), v({0.5, 0}), 40);
  Solution sol = solution({from(v({2, 2, 0})), through, from(v({6, 6, 0}))});
  const CheckReport all = checkSolution(inst, sol);
  expectOne(all, "collision", 0, 1, 0);
  for (int i : {0, 1})
    expectOne(checkRobotInSolution(inst, sol, i), "collision", 0, 1, 0);
  const CheckReport far = checkRobotInSolution(inst, sol, 2);
  EXPECT_TRUE(far.valid()) << describe(far.violations.front());
  EXPECT_DOUBLE_EQ(far.cost, all.cost);
  EXPECT_DOUBLE_EQ(far.makespan, all.makespan);
  // A trajectory's own faults count for that robot only.
  sol.result[2] = from(v({6.5, 6, 0}));
  EXPECT_FALSE(checkRobotInSolution(inst, sol, 2).valid());
  expectOne(checkRobotInSolution(inst, sol, 0), "collision", 0, 1, 0);
}

} // namespace
} // namespace karc
