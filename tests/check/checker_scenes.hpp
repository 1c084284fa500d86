// Hand-made problems and solutions shared by the checker's tests (checker_test.cpp,
// checker_contact_test.cpp; the improvement's tests build their robots with robot()):
// robots, obstacles and trajectories driven by their models.
#pragma once

#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <string>
#include <vector>

namespace karc::test {

inline constexpr double kPi = std::numbers::pi;

/// The checker tests' short name for vec() (model/model.hpp).
inline Vec v(std::initializer_list<double> l) { return vec(l); }

inline Obstacle box(Eigen::Vector3d center, Eigen::Vector3d size) {
  Obstacle o;
  o.type = Obstacle::Type::Box;
  o.center = center;
  o.half = size / 2;
  return o;
}

inline Obstacle sphere(Eigen::Vector3d center, double r) {
  Obstacle o;
  o.type = Obstacle::Type::Sphere;
  o.center = center;
  o.radius = r;
  return o;
}

inline RobotSpec robot(const std::string &type, Vec start, Vec goal, double radius = 0.0) {
  RobotSpec r;
  r.type = type;
  r.model = makeModel(type);
  r.start = std::move(start);
  r.goal = std::move(goal);
  r.radius = radius > 0 ? radius : r.model->radius();
  return r;
}

/// A valid problem (validateInstance would throw otherwise) in [0, hi]^dim.
inline Instance instance(std::vector<RobotSpec> robots, std::vector<Obstacle> obstacles = {}, double hi = 4.0,
                         int dim = 2) {
  Instance inst;
  inst.env.dim = dim;
  inst.env.max = Eigen::Vector3d::Zero();
  inst.env.max.head(dim).setConstant(hi);
  inst.env.obstacles = std::move(obstacles);
  inst.robots = std::move(robots);
  validateInstance(inst);
  return inst;
}

inline Trajectory from(const Vec &x0) {
  Trajectory t;
  t.states = {x0};
  return t;
}

inline void drive(Trajectory &t, const Model &m, const Vec &u, int steps, double dt = kMaxStepDuration) {
  for (int k = 0; k < steps; ++k)
    t.push(m, u, dt);
}

inline Solution solution(std::vector<Trajectory> trajs) {
  Solution s;
  s.result = std::move(trajs);
  s.updateCost();
  return s;
}

inline const Model &unicycle() { return *makeModel("unicycle1"); }

/// Exactly one violation, of this kind, robot, other and step.
inline void expectOne(const CheckReport &rep, const std::string &kind, int robot, int other, int step) {
  ASSERT_EQ(rep.violations.size(), 1u) << (rep.violations.empty() ? "" : describe(rep.violations[0]));
  const Violation &x = rep.violations[0];
  EXPECT_EQ(kindName(x.kind), kind) << describe(x);
  EXPECT_EQ(x.robot, robot) << describe(x);
  EXPECT_EQ(x.other, other) << describe(x);
  EXPECT_EQ(x.step, step) << describe(x);
}

/// One unicycle from (1, 1) to (1.5, 1): ten steps at full speed.
inline Instance straightLine() { return instance({robot("unicycle1", v({1, 1, 0}), v({1.5, 1, 0}))}); }
inline Trajectory straightTraj() {
  Trajectory t = from(v({1, 1, 0}));
  drive(t, unicycle(), v({0.5, 0}), 10);
  return t;
}

} // namespace karc::test
