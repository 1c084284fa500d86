#include "karc/engine/optimize/prioritized.hpp"

#include "karc/engine/guide/corridor.hpp"
#include "karc/engine/optimize/routes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

namespace karc {

namespace {

/// How a robot is tried among keep-outs: with their discs shrunk where they overlap it at
/// its start or goal (keepOutDiscs), and whether any was.
struct AtRest {
  bool shrink = false;
  bool shrunk = false;
};

/// A warm start that keeps clear of the keep-outs in time (engine/guide/corridor), along
/// the given one; nullopt (and the search's status in `why`, with its detail in `what`
/// when given) when it finds none.
std::optional<std::vector<Vec>> timedWarmStart(const Environment &env, const RobotQuery &q, double t0,
                                               const std::vector<Vec> &warm, const std::vector<Motion> &keepOuts,
                                               const std::vector<Motion> &passing, int horizonSteps,
                                               const Deadline &deadline, bool timeTurns, AtRest &rest,
                                               CorridorStatus &why, std::string *what = nullptr) {
  // A box keep-out by its cover discs, as the optimiser sees it; with rest.shrink shrunk
  // where they overlap the search's own disc (passRadius) at the start or goal.
  CorridorProblem cp = corridorAlong(env, q, warm, t0, keepOuts);
  if (rest.shrink && !q.footprint.isDiscOfRadius()) {
    RestDiscs own;
    own.disc = false;
    const double r = passRadius(q.footprint, q.radius);
    own.start = {{q.model->position(q.start), r}};
    own.goal = {{q.model->position(q.goal), r}};
    std::vector<Motion> shrunk = keepOutDiscs(keepOuts, t0, own, cp.margin, 0.0, 0.0);
    for (size_t j = 0; j < shrunk.size(); ++j)
      rest.shrunk = rest.shrunk || shrunk[j].radius != cp.keepOuts[j].radius;
    cp.keepOuts = std::move(shrunk);
  }
  for (const Motion &k : passing)
    for (Motion &d : discMotions(k))
      cp.passing.push_back(std::move(d));
  cp.width = 4.0 * q.radius;
  cp.maxSteps = horizonSteps / kCorridorSubsteps;
  cp.deadline = deadline;
  cp.timeTurns = timeTurns;
  return timedStates(cp, why, what);
}

} // namespace

int stepsForWarmStart(const Model &model, size_t warmStates) {
  const int guideSteps = static_cast<int>(warmStates) - 1;
  const int slack = model.stateDim() > 3 ? 12 : 4;
  return std::max(8, static_cast<int>(std::ceil(1.3 * guideSteps)) + slack);
}

namespace {

/// Robot i of the order, after the robots whose trajectories are in keepOuts (Sec. IV-C),
/// with or without the keep-outs' discs shrunk at rest (`rest`).
OrderMemo::Entry solveRobotOnce(const PrioritizedProblem &p, int i, const std::vector<Motion> &keepOuts, AtRest &rest) {
  OrderMemo::Entry e;
  const RobotQuery &q = p.robots[static_cast<size_t>(i)];
  OptimizeProblem op;
  op.env = p.env;
  op.query = q;
  op.steps = p.steps[static_cast<size_t>(i)];
  op.t0 = p.t0;
  op.warmStates = p.warm[static_cast<size_t>(i)];
  op.warmDt = p.warmDt.empty() ? 0.0 : p.warmDt[static_cast<size_t>(i)];
  bool timed = false;
  // Among other robots the warm start is timed around them: the optimiser's own timing
  // of a guide (stretched to its step count) runs into them where the guide's did not.
  if (!keepOuts.empty() || !p.passing.empty()) {
    CorridorStatus why = CorridorStatus::NoPath;
    std::string what;
    auto w = timedWarmStart(*p.env, q, p.t0, op.warmStates, keepOuts, p.passing, p.horizonSteps, p.deadline, false,
                            rest, why, &what);
    if (!w) {
      // No timed path in the corridor: the optimiser, local to the same corridor, would
      // only spend its iterations finding that out.
      e.failure = why == CorridorStatus::GoalTaken ? PrioritizedFailure::GoalTaken : PrioritizedFailure::NoWarmStart;
      e.status = "robot " + std::to_string(i) + ": timed warm start: " + what;
      return e;
    }
    op.warmStates = std::move(*w);
    // On the search's clock: with dt fixed the keep-outs are where the search saw them.
    op.warmDt = op.dtMin = op.dtMax = kMaxStepDuration;
    op.steps = static_cast<int>(op.warmStates.size()) - 1;
    timed = true;
    ++e.timedWarmStarts;
  }
  op.keepOuts = keepOuts;
  for (const Motion &k : p.passing) {
    const std::vector<KeepOut> discs = spanKeepOuts(k);
    op.timedKeepOuts.insert(op.timedKeepOuts.end(), discs.begin(), discs.end());
  }
  op.margin = p.margin;
  op.beta = p.beta;
  op.restAtEnd = p.restAtEnd;
  op.shrinkAtRest = rest.shrink;
  op.deadline = p.deadline;
  if (op.steps > kMaxPrioritizedSteps && timed && p.passing.empty()) {
    // A long wait among keep-outs that move on for long: IPOPT iterations on one problem
    // this large outlast the deadlines, so the timed warm start is optimised in pieces.
    FollowedRoute f =
        followRoute(*p.env, q, op.warmStates, keepOuts, p.t0, kPrioritizedPieceSteps, p.beta, p.restAtEnd, p.deadline);
    e.optimizations += f.optimizations;
    if (f.traj) {
      e.traj = std::move(f.traj);
      return e;
    }
    e.failure = PrioritizedFailure::Optimizer;
    e.status = "robot " + std::to_string(i) + " (timed warm start of " + std::to_string(op.steps) +
               " steps, in pieces): " + f.status;
    return e;
  }
  if (op.steps > kMaxPrioritizedSteps) {
    // IPOPT iterations on larger problems outlast the deadlines; leave those to the RRTs.
    e.failure = PrioritizedFailure::TooManySteps;
    e.status = "robot " + std::to_string(i) + " would need " + std::to_string(op.steps) + " steps";
    return e;
  }
  ++e.optimizations;
  OptimizeResult r = optimizeTrajectory(op);
  rest.shrunk = rest.shrunk || r.shrunkAtRest;
  if (!r.success && timed && q.model->turnsOnTheSpot() && !p.deadline.expired()) {
    // Among the keep-outs the optimiser cannot follow a warm start that turns at once
    // (without them it can, measured: docs/engines.md): time the turns, and try again.
    CorridorStatus why = CorridorStatus::NoPath;
    if (auto w = timedWarmStart(*p.env, q, p.t0, p.warm[static_cast<size_t>(i)], keepOuts, p.passing,
                                kMaxPrioritizedSteps, p.deadline, true, rest, why);
        w && static_cast<int>(w->size()) - 1 <= kMaxPrioritizedSteps) {
      OptimizeProblem turned = op;
      turned.warmStates = std::move(*w);
      turned.steps = static_cast<int>(turned.warmStates.size()) - 1;
      ++e.optimizations;
      ++e.timedWarmStarts;
      if (OptimizeResult rt = optimizeTrajectory(turned); rt.success) {
        r = std::move(rt);
        op = std::move(turned);
      }
    }
  }
  if (!r.success && timed && !p.deadline.expired()) {
    // Half as much time again, waiting at the end of the timed warm start.
    const int more = std::min(op.steps / 2, kMaxPrioritizedSteps - op.steps);
    op.warmStates.insert(op.warmStates.end(), static_cast<size_t>(more), op.warmStates.back());
    op.steps += more;
    ++e.optimizations;
    r = optimizeTrajectory(op);
  }
  if (!r.success) {
    e.failure = PrioritizedFailure::Optimizer;
    e.status = "robot " + std::to_string(i) + " (" + (timed ? "timed" : "guide") + " warm start): " + r.status;
    return e;
  }
  e.traj = std::move(r.traj);
  return e;
}

OrderMemo::Entry solveRobot(const PrioritizedProblem &p, int i, const std::vector<Motion> &keepOuts) {
  AtRest rest;
  rest.shrink = true;
  OrderMemo::Entry e = solveRobotOnce(p, i, keepOuts, rest);
  if (e.traj || !rest.shrunk || p.deadline.expired())
    return e;
  // The shrunk discs let the robot come where only the exact footprints can judge, and it
  // failed (boxes that touch, or no solution): again on the whole cover discs.
  AtRest whole;
  OrderMemo::Entry plain = solveRobotOnce(p, i, keepOuts, whole);
  plain.optimizations += e.optimizations;
  plain.timedWarmStarts += e.timedWarmStarts;
  if (!plain.traj) {
    // Failed both ways, for the first attempt's reason: a goal the whole discs call taken
    // for good is not, when the shrunk ones reach it (K-ARC would widen at no cost).
    plain.failure = e.failure;
    plain.status = "with discs shrunk at rest: " + e.status + "; without: " + plain.status;
  }
  return plain;
}

} // namespace

OrderMemo::Entry OrderMemo::get(const std::vector<int> &prefix, const std::function<Entry()> &compute, bool &computed) {
  for (;;) {
    std::unique_lock lock(mutex_);
    if (auto it = entries_.find(prefix); it != entries_.end()) {
      const std::shared_future<Entry> f = it->second;
      lock.unlock();
      const Entry &e = f.get();
      if (!e.stopped) {
        computed = false;
        return e;
      }
      continue; // cut short and already out of the map: compute it anew
    }
    std::promise<Entry> promise;
    entries_.emplace(prefix, promise.get_future().share());
    lock.unlock();
    computed = true;
    try {
      Entry e = compute();
      // An entry cut short leaves the map before anyone waiting on it sees it, so that
      // they ask again and the first of them computes it anew.
      if (e.stopped) {
        const std::lock_guard relock(mutex_);
        entries_.erase(prefix);
      }
      promise.set_value(e);
      return e;
    } catch (...) {
      promise.set_exception(std::current_exception());
      throw;
    }
  }
}

PrioritizedResult prioritizedOptimize(const PrioritizedProblem &p, OrderMemo *memo) {
  PrioritizedResult res;
  res.trajs.assign(p.robots.size(), Trajectory{});
  std::vector<Motion> keepOuts = p.keepOuts;
  std::vector<int> prefix;
  for (int i : p.order) {
    prefix.push_back(i);
    const auto compute = [&] {
      OrderMemo::Entry e = solveRobot(p, i, keepOuts);
      e.stopped = p.deadline.stopped();
      return e;
    };
    bool computed = true;
    const OrderMemo::Entry e = memo ? memo->get(prefix, compute, computed) : compute();
    if (computed) {
      res.optimizations += e.optimizations;
      res.timedWarmStarts += e.timedWarmStarts;
    }
    if (!e.traj) {
      res.failedRobot = i;
      res.failure = e.failure;
      res.status = e.status;
      return res;
    }
    const RobotQuery &q = p.robots[static_cast<size_t>(i)];
    keepOuts.push_back(motionOf(*q.model, q.footprint, *e.traj, q.radius, p.t0));
    res.trajs[static_cast<size_t>(i)] = *e.traj;
    if (p.deadline.expired()) {
      res.failure = PrioritizedFailure::TimeLimit;
      res.status = "time limit";
      res.failedRobot = i;
      return res;
    }
  }
  res.success = true;
  return res;
}

PrioritizedResult optimizeOne(const Environment &env, const RobotQuery &q, std::vector<Vec> warm,
                              const std::vector<Motion> &keepOuts, double t0, double beta, bool restAtEnd,
                              const Deadline &deadline) {
  PrioritizedProblem p;
  p.env = &env;
  p.robots = {q};
  p.steps = {stepsForWarmStart(*q.model, warm.size())};
  p.warm = {std::move(warm)};
  p.t0 = t0;
  p.keepOuts = keepOuts;
  p.order = {0};
  p.beta = beta;
  p.restAtEnd = restAtEnd;
  p.deadline = deadline;
  return prioritizedOptimize(p);
}

std::optional<Trajectory> optimizeOneAmong(const Environment &env, const RobotQuery &q, std::vector<Vec> warm,
                                           const std::vector<Motion> &keepOuts, double t0, double beta, bool restAtEnd,
                                           const Deadline &deadline) {
  PrioritizedResult r = optimizeOne(env, q, std::move(warm), keepOuts, t0, beta, restAtEnd, deadline);
  if (!r.success)
    return std::nullopt;
  return std::move(r.trajs.front());
}

} // namespace karc
