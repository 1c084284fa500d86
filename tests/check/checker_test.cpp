// The exact checker: one hand-made solution per kind of violation, and valid ones it must accept.
// A trajectory on its own here; obstacles and robots in continuous time in checker_contact_test.cpp.
#include "check/checker_scenes.hpp"
#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace karc {
namespace {

using namespace test;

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

} // namespace
} // namespace karc
