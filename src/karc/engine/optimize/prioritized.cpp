#include "karc/engine/optimize/prioritized.hpp"

#include <cmath>
#include <limits>

namespace karc {

double lastTimeNear(const Motion &m, const Eigen::Vector3d &p, double clearance) {
  if ((m.pos.back() - p).norm() < clearance)
    return std::numeric_limits<double>::infinity(); // it stays there for ever
  for (size_t k = m.pos.size(); k-- > 1;) {
    // Reverse the interval so that closestApproach's "first below" is the last instant.
    const Approach a = closestApproach(m.pos[k] - p, m.pos[k - 1] - p, clearance);
    if (a.firstBelow >= 0)
      return m.times[k] - a.firstBelow * (m.times[k] - m.times[k - 1]);
  }
  return -std::numeric_limits<double>::infinity();
}

PrioritizedResult prioritizedOptimize(const PrioritizedProblem &p) {
  PrioritizedResult res;
  const size_t n = p.robots.size();
  res.trajs.assign(n, Trajectory{});
  std::vector<Motion> keepOuts = p.keepOuts;
  for (int i : p.order) {
    const RobotQuery &q = p.robots[static_cast<size_t>(i)];
    OptimizeProblem op;
    op.env = p.env;
    op.query = q;
    op.steps = p.steps[static_cast<size_t>(i)];
    op.t0 = p.t0;
    op.warmStates = p.warm[static_cast<size_t>(i)];
    op.warmDt = p.warmDt.empty() ? 0.0 : p.warmDt[static_cast<size_t>(i)];
    op.keepOuts = keepOuts;
    op.margin = p.margin;
    op.deadline = p.deadline;
    // A robot that has finished stays at its goal, so it must not arrive before the last
    // robot ahead of it has passed that spot: lengthen its duration where needed.
    const Eigen::Vector3d g = q.model->position(q.goal);
    double arriveAfter = -std::numeric_limits<double>::infinity();
    for (const auto &m : keepOuts)
      arriveAfter = std::max(arriveAfter, lastTimeNear(m, g, q.radius + m.radius + q.goalTolerance + p.margin));
    if (std::isinf(arriveAfter) && arriveAfter > 0) {
      res.failedRobot = i;
      res.status = "goal of robot " + std::to_string(i) + " is occupied for ever";
      return res;
    }
    if (arriveAfter > p.t0) {
      const double need = arriveAfter - p.t0 + 0.1;
      op.steps = std::max(op.steps, static_cast<int>(std::ceil(need / kMaxStepDuration)) + 1);
      op.dtMin = std::min(kMaxStepDuration, need / op.steps);
    }
    ++res.optimizations;
    OptimizeResult r = optimizeTrajectory(op);
    if (!r.success) {
      res.failedRobot = i;
      res.status = "robot " + std::to_string(i) + ": " + r.status;
      return res;
    }
    keepOuts.push_back(motionOf(*q.model, r.traj, q.radius, p.t0));
    res.trajs[static_cast<size_t>(i)] = std::move(r.traj);
    if (p.deadline.expired()) {
      res.status = "time limit";
      res.failedRobot = i;
      return res;
    }
  }
  res.success = true;
  return res;
}

} // namespace karc
