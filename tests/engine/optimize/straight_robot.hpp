// Test set-up shared by the optimiser-level tests: a unicycle on a straight line with the
// warm start the guides would give it, and one robot planned by the prioritised optimiser
// beside another robot's fixed trajectory, the two judged by the checker.
#pragma once

#include "karc/check/checker.hpp"
#include "karc/core/query.hpp"
#include "karc/engine/optimize/prioritized.hpp"
#include "karc/model/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace karc::test {

struct StraightRobot {
  RobotQuery query;
  std::vector<Vec> warm; ///< start to goal in equal steps at the guide's pace
};

/// A unicycle1 from (x0, y0) to (x1, y1), heading along the line, at rest at both ends; its
/// warm start at cruise speed, as planGuides times its paths.
inline StraightRobot straightUnicycle(double x0, double y0, double x1, double y1) {
  StraightRobot r;
  RobotQuery &q = r.query;
  q.model = makeModel("unicycle1").get();
  q.radius = q.model->radius();
  const double yaw = std::atan2(y1 - y0, x1 - x0);
  q.start = q.model->restState({x0, y0, 0}, yaw);
  q.goal = q.model->restState({x1, y1, 0}, yaw);
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int n = static_cast<int>(std::ceil(len / (kMaxStepDuration * q.model->cruiseSpeed())));
  for (int k = 0; k <= n; ++k)
    r.warm.push_back(q.start + (q.goal - q.start) * (static_cast<double>(k) / n));
  return r;
}

/// Robot `q`'s prioritised problem from `warm` with the whole trajectory `other` of a robot
/// of model `otherModel` as its keep-out.
inline PrioritizedProblem besideProblem(const Environment &env, const RobotQuery &q, const std::vector<Vec> &warm,
                                        const Model &otherModel, const Trajectory &other) {
  PrioritizedProblem p;
  p.env = &env;
  p.robots = {q};
  p.warm = {warm};
  p.steps = {stepsForWarmStart(*q.model, warm.size())};
  p.keepOuts = {motionOf(otherModel, other, otherModel.radius())};
  p.order = {0};
  return p;
}

/// Robot `q` planned by the prioritised optimiser from `warm` with the whole trajectory
/// `other` of a robot of model `otherModel` (one state: parked for good) as its keep-out:
/// solved, its warm start timed by the corridor search, and the plan of the two (the
/// other's start and goal the ends of its trajectory) accepted by the checker. With
/// `horizonSteps` (PrioritizedProblem::horizonSteps); the result in `out` where given.
inline void expectPlannedBesideAndChecked(const Environment &env, const RobotQuery &q, const std::vector<Vec> &warm,
                                          const Model &otherModel, const Trajectory &other,
                                          int horizonSteps = kMaxPrioritizedSteps, PrioritizedResult *out = nullptr) {
  PrioritizedProblem p = besideProblem(env, q, warm, otherModel, other);
  p.horizonSteps = horizonSteps;
  const PrioritizedResult res = prioritizedOptimize(p);
  if (out)
    *out = res;
  ASSERT_TRUE(res.success) << res.status;
  EXPECT_EQ(res.timedWarmStarts, 1);

  Instance inst;
  inst.env = env;
  RobotSpec own;
  own.model = makeModel(q.model->name());
  own.footprint = q.footprint;
  own.radius = q.radius;
  own.start = q.start;
  own.goal = q.goal;
  RobotSpec beside;
  beside.model = makeModel(otherModel.name());
  beside.radius = otherModel.radius();
  beside.start = other.states.front();
  beside.goal = other.states.back();
  inst.robots = {own, beside};
  Solution sol;
  sol.result = {res.trajs[0], other};
  sol.solved = true;
  const CheckReport rep = checkSolution(inst, sol);
  EXPECT_TRUE(rep.valid()) << describe(rep.violations.front());
}

} // namespace karc::test
