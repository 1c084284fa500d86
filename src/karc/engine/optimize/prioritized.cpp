#include "karc/engine/optimize/prioritized.hpp"

#include "karc/engine/guide/corridor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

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

namespace {

/// Push warm-start positions off the keep-outs they run through (timed as the warm start
/// is, dt per state), sideways to the right of the direction of travel where the
/// approach is head-on: a warm start straight through a moving robot leaves IPOPT at a
/// symmetric point with no side to choose.
void sidestep(const Model &model, double radius, double t0, double dt, double margin,
              const std::vector<Motion> &keepOuts, std::vector<Vec> &warm) {
  const int d = model.workspaceDim();
  for (size_t k = 1; k + 1 < warm.size(); ++k) {
    Eigen::Vector3d p = model.position(warm[k]);
    const Eigen::Vector3d dir = model.position(warm[k + 1]) - model.position(warm[k - 1]);
    for (const auto &m : keepOuts) {
      const Eigen::Vector3d q = m.at(t0 + static_cast<double>(k) * dt);
      const double need = radius + m.radius + 2 * margin;
      Eigen::Vector3d off = p - q;
      if (off.norm() >= need)
        continue;
      Eigen::Vector3d side = off;
      if (dir.norm() > 1e-9)
        side -= off.dot(dir.normalized()) * dir.normalized();
      if (side.norm() < 0.2 * need) // head-on: keep right
        side = dir.norm() > 1e-9 ? Eigen::Vector3d(dir.y(), -dir.x(), 0.0) : Eigen::Vector3d::UnitY();
      p = q + side.normalized() * need;
    }
    warm[k].head(d) = p.head(d);
  }
}

/// The corridor search steps this many optimiser steps at a time (a coarser grid in
/// space and time: 8 times fewer search states for the same corridor).
constexpr int kCorridorStep = 2;

/// A warm start that keeps clear of the keep-outs in time (engine/guide/corridor), along
/// the given one; nullopt (and the search's status in `why`) when it finds none.
std::optional<std::vector<Vec>> timedWarmStart(const Environment &env, const RobotQuery &q, double t0,
                                               const std::vector<Vec> &warm, const std::vector<Motion> &keepOuts,
                                               const Deadline &deadline, std::string &why) {
  CorridorProblem cp;
  cp.env = &env;
  cp.query = q;
  for (const Vec &x : warm)
    cp.path.push_back(q.model->position(x));
  cp.t0 = t0;
  cp.dt = kCorridorStep * kMaxStepDuration;
  cp.keepOuts = keepOuts;
  cp.width = 4.0 * q.radius;
  cp.maxSteps = kMaxPrioritizedSteps / kCorridorStep;
  cp.deadline = deadline;
  CorridorResult r = planCorridor(cp);
  why = r.status;
  if (!r.success)
    return std::nullopt;
  // On the optimiser's clock: kCorridorStep states per search step (angles the short way).
  std::vector<Vec> out{r.states.front()};
  for (size_t k = 1; k < r.states.size(); ++k) {
    const Vec d = q.model->difference(r.states[k], r.states[k - 1]);
    for (int s = 1; s <= kCorridorStep; ++s)
      out.push_back(r.states[k - 1] + d * (static_cast<double>(s) / kCorridorStep));
  }
  return out;
}

} // namespace

int stepsForWarmStart(const Model &model, size_t warmStates) {
  const int guideSteps = static_cast<int>(warmStates) - 1;
  const int slack = model.stateDim() > 3 ? 12 : 4;
  return std::max(8, static_cast<int>(std::ceil(1.3 * guideSteps)) + slack);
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
    const double warmDt = op.warmDt > 0 ? op.warmDt : kMaxStepDuration;
    bool timed = false;
    // Among other robots the warm start is timed around them: the optimiser's own timing
    // of a guide (stretched to its step count) runs into them where the guide's did not.
    if (!keepOuts.empty()) {
      std::string why;
      auto w = timedWarmStart(*p.env, q, p.t0, op.warmStates, keepOuts, p.deadline, why);
      if (w) {
        op.warmStates = std::move(*w);
        // On the search's clock: with dt fixed the keep-outs are where the search saw them.
        op.warmDt = op.dtMin = op.dtMax = kMaxStepDuration;
        op.steps = static_cast<int>(op.warmStates.size()) - 1;
        timed = true;
        ++res.timedWarmStarts;
      } else if (why == "deadline") {
        sidestep(*q.model, q.radius, p.t0, warmDt, p.margin, keepOuts, op.warmStates);
      } else {
        // No timed path in the corridor: the optimiser, local to the same corridor, would
        // only spend its iterations finding that out.
        res.failedRobot = i;
        res.status = "robot " + std::to_string(i) + ": timed warm start: " + why;
        return res;
      }
    }
    op.keepOuts = keepOuts;
    op.margin = p.margin;
    op.restAtEnd = p.restAtEnd;
    op.deadline = p.deadline;
    // A robot that has finished stays at its goal, so it must not arrive before the last
    // robot ahead of it has passed that spot: lengthen its duration where needed (a timed
    // warm start already arrives late enough).
    const Eigen::Vector3d g = q.model->position(q.goal);
    double arriveAfter = -std::numeric_limits<double>::infinity();
    for (const auto &m : timed ? std::vector<Motion>{} : keepOuts) {
      double t = lastTimeNear(m, g, q.radius + m.radius + q.goalTolerance + p.margin);
      if (std::isinf(t) && t > 0) {
        // It ends near the goal: some spot of the goal region must stay clear of it.
        if ((m.pos.back() - g).norm() < q.radius + m.radius + p.margin - 0.9 * q.goalTolerance) {
          res.failedRobot = i;
          res.status = "goal of robot " + std::to_string(i) + " is occupied for ever";
          return res;
        }
        t = m.end();
      }
      arriveAfter = std::max(arriveAfter, t);
    }
    if (arriveAfter > p.t0) {
      const double need = arriveAfter - p.t0 + 0.1;
      op.steps = std::max(op.steps, static_cast<int>(std::ceil(need / kMaxStepDuration)) + 1);
      op.dtMin = std::min(kMaxStepDuration, need / op.steps);
    }
    if (op.steps > kMaxPrioritizedSteps) {
      // IPOPT iterations on larger problems outlast the deadlines; leave those to the RRTs.
      res.failedRobot = i;
      res.status = "robot " + std::to_string(i) + " would need " + std::to_string(op.steps) + " steps";
      return res;
    }
    ++res.optimizations;
    OptimizeResult r = optimizeTrajectory(op);
    if (!r.success && !keepOuts.empty() && !p.deadline.expired()) {
      // Giving way may take longer than the guide's pace allows: twice the steps.
      if (timed) {
        // Half as much time again, waiting at the end of the timed warm start.
        const int more = std::min(op.steps / 2, kMaxPrioritizedSteps - op.steps);
        op.warmStates.insert(op.warmStates.end(), static_cast<size_t>(more), op.warmStates.back());
        op.steps += more;
      } else {
        op.steps = std::min(2 * op.steps, kMaxPrioritizedSteps);
        op.dtMin = std::min(op.dtMin, kMaxStepDuration / 4);
      }
      ++res.optimizations;
      r = optimizeTrajectory(op);
    }
    if (!r.success) {
      res.failedRobot = i;
      res.status = "robot " + std::to_string(i) + " (" + (timed ? "timed" : "guide") + " warm start): " + r.status;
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
