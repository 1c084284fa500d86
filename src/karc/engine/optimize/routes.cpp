#include "karc/engine/optimize/routes.hpp"

#include "karc/engine/guide/corridor.hpp"
#include "karc/engine/optimize/optimizer.hpp"

#include <algorithm>
#include <optional>

namespace karc {

namespace {

/// The region around a piece's end on the route (state norm, angles wrapped): the next
/// piece starts wherever this one ended.
constexpr double kPieceTolerance = 0.2;

/// How far beyond what it keeps a piece is optimised, as a fraction of a piece.
constexpr double kLookahead = 0.5;

struct RouteAttempt {
  std::optional<Trajectory> traj;
  std::string status;
  int optimizations = 0;
  bool noRoute = false; ///< the search found no timed route
};

/// The robot's guide timed among `keepOuts` over the whole workspace, on the optimiser's
/// clock (kMaxStepDuration a state); nullopt and the search's status in `why` if none.
std::optional<std::vector<Vec>> timedRoute(const RouteProblem &p, const RobotQuery &q, const std::vector<Vec> &warm,
                                           const std::vector<Motion> &keepOuts, bool timeTurns, CorridorStatus &why,
                                           std::string &what) {
  CorridorProblem cp = corridorAlong(*p.env, q, warm, p.t0, keepOuts);
  // The whole workspace: a robot may have to leave its guide's corridor to let others by.
  cp.width = (p.env->max - p.env->min).norm();
  cp.maxSteps = p.maxSteps / kCorridorSubsteps;
  cp.timeTurns = timeTurns;
  cp.deadline = p.deadline;
  return timedStates(cp, why, &what);
}

/// Robot i among `keepOuts`: its timed route followed by the optimiser; for a robot that
/// turns on the spot, again with the turns timed where the optimiser cannot follow it.
RouteAttempt routeRobot(const RouteProblem &p, size_t i, const std::vector<Motion> &keepOuts, int &searches) {
  const RobotQuery &q = p.robots[i];
  RouteAttempt out;
  for (const bool timeTurns : {false, true}) {
    if (timeTurns && !q.model->turnsOnTheSpot())
      continue;
    if (p.deadline.expired()) {
      out.status = "time limit";
      break;
    }
    ++searches;
    CorridorStatus why = CorridorStatus::NoPath;
    std::string what;
    const auto route = timedRoute(p, q, p.warm[i], keepOuts, timeTurns, why, what);
    if (!route) {
      // Timing the turns only adds waits: where the first search finds nothing, so does it.
      out.status = "timed route: " + what;
      out.noRoute = why != CorridorStatus::Deadline;
      break;
    }
    FollowedRoute f = followRoute(*p.env, q, *route, keepOuts, p.t0, p.pieceSteps, p.beta, p.restAtEnd, p.deadline);
    out.optimizations += f.optimizations;
    out.status = std::move(f.status);
    if (f.traj) {
      out.traj = std::move(f.traj);
      return out;
    }
  }
  return out;
}

} // namespace

// Each piece is optimised kLookahead of a piece beyond what it keeps, to the route's state
// there (within the goal tolerance). What a piece keeps ends in the middle of a motion that
// can go on, which matters for a robot with velocity states: one stopped at a piece's end
// where the route goes on could only catch up with it too late.
FollowedRoute followRoute(const Environment &env, const RobotQuery &q, const std::vector<Vec> &route,
                          const std::vector<Motion> &keepOuts, double t0, int pieceSteps, double beta, bool restAtEnd,
                          const Deadline &deadline) {
  FollowedRoute out;
  const int total = static_cast<int>(route.size()) - 1;
  const int half = pieceSteps / 2;
  Trajectory traj;
  Vec at = q.start;
  int shift = 0; // steps the pieces so far took beyond the route's
  for (int a = 0; a < total;) {
    // What the piece keeps ends at b, what it optimises at e; no piece is left shorter
    // than half of one.
    int b = std::min(total, a + pieceSteps);
    if (total - b < half)
      b = total;
    int e = std::min(total, b + static_cast<int>(kLookahead * pieceSteps));
    if (total - e < half)
      e = total;
    OptimizeProblem op;
    op.env = &env;
    op.query = q;
    op.query.start = at;
    if (e < total) {
      op.query.goal = route[static_cast<size_t>(e)];
      op.query.goalTolerance = std::max(q.goalTolerance, kPieceTolerance);
    }
    op.steps = e - a;
    op.t0 = t0 + (a + shift) * kMaxStepDuration;
    op.warmDt = op.dtMin = op.dtMax = kMaxStepDuration;
    op.warmStates.assign(route.begin() + a, route.begin() + e + 1);
    op.warmStates.front() = at;
    op.keepOuts = keepOuts;
    op.beta = beta;
    op.restAtEnd = e == total && restAtEnd;
    op.continued = e < total;
    op.deadline = deadline;
    ++out.optimizations;
    OptimizeResult r = optimizeTrajectory(op);
    int keep = b - a;
    if (!r.success && !deadline.expired()) {
      // Half as much time again, waiting at the end of the piece's route: the route turns
      // on the spot and passes walls more closely than the dynamics and the margins allow.
      // All of it is kept: the rest of the route comes that much later.
      const int more = op.steps / 2;
      op.warmStates.insert(op.warmStates.end(), static_cast<size_t>(more), op.warmStates.back());
      op.steps += more;
      ++out.optimizations;
      r = optimizeTrajectory(op);
      keep = op.steps;
      b = e;
      shift += more;
    }
    if (!r.success) {
      out.status = "piece of steps " + std::to_string(a) + "-" + std::to_string(e) + ": " + r.status;
      return out;
    }
    const Trajectory kept = r.traj.slice(0, static_cast<size_t>(keep));
    at = kept.states.back();
    traj.append(kept);
    a = b;
  }
  if (total == 0)
    traj.states = {q.start};
  out.traj = std::move(traj);
  return out;
}

RouteResult planRoutes(const RouteProblem &p) {
  RouteResult res;
  const size_t k = p.robots.size();
  std::vector<int> order(k);
  for (size_t a = 0; a < k; ++a)
    order[a] = static_cast<int>(a);
  std::vector<bool> raised(k, false);
  bool blocked = true;
  for (int o = 0; o < p.maxOrders && !p.deadline.expired(); ++o) {
    ++res.orders;
    res.order = order;
    res.trajs.assign(k, Trajectory{});
    std::vector<Motion> keepOuts = p.keepOuts;
    int failed = -1;
    for (const int i : order) {
      const auto ui = static_cast<size_t>(i);
      RouteAttempt a = routeRobot(p, ui, keepOuts, res.searches);
      res.optimizations += a.optimizations;
      if (!a.traj) {
        failed = i;
        res.status = "robot " + std::to_string(i) + ": " + a.status;
        blocked = blocked && a.noRoute;
        break;
      }
      const RobotQuery &q = p.robots[ui];
      keepOuts.push_back(motionOf(*q.model, q.footprint, *a.traj, q.radius, p.t0));
      res.trajs[ui] = std::move(*a.traj);
    }
    if (failed < 0) {
      res.success = true;
      return res;
    }
    // The robot that found no way goes first: the others then plan around it. One that
    // went first before and fails again behind another excludes that one: stop.
    const auto uf = static_cast<size_t>(failed);
    if (failed == order.front() || raised[uf])
      break;
    raised[uf] = true;
    order.erase(std::find(order.begin(), order.end(), failed));
    order.insert(order.begin(), failed);
  }
  res.blocked = blocked && res.orders > 0;
  if (p.deadline.expired() && res.status.empty())
    res.status = "time limit";
  return res;
}

} // namespace karc
