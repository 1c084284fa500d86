#include "karc/check/checker.hpp"

#include "karc/io/error.hpp"
#include "karc/io/limits.hpp"
#include "karc/util/text.hpp"

#include <algorithm>
#include <cmath>

namespace karc {

namespace {

const std::string kOutOfRange = "state is outside karc's numeric range (+-" + formatDouble(kMaxMagnitude) + ")";

Violation make(ViolationKind kind, int robot, int step, double time, std::string msg) {
  Violation v;
  v.kind = kind;
  v.robot = robot;
  v.step = step;
  v.time = time;
  v.message = std::move(msg);
  return v;
}

/// The step of `m` under way at time t (motion from knot k to k+1), or its last knot once finished.
int stepAt(const Motion &m, double t) {
  const auto it = std::upper_bound(m.times.begin(), m.times.end(), t);
  return static_cast<int>(std::max<std::ptrdiff_t>(0, it - m.times.begin() - 1));
}

} // namespace

const char *kindName(ViolationKind k) {
  switch (k) {
  case ViolationKind::Start:
    return "start";
  case ViolationKind::Goal:
    return "goal";
  case ViolationKind::Length:
    return "length";
  case ViolationKind::Duration:
    return "duration";
  case ViolationKind::Dynamics:
    return "dynamics";
  case ViolationKind::Control:
    return "control";
  case ViolationKind::State:
    return "state";
  case ViolationKind::Workspace:
    return "workspace";
  case ViolationKind::Obstacle:
    return "obstacle";
  case ViolationKind::Collision:
    return "collision";
  }
  return "?";
}

std::vector<Violation> checkTrajectory(const Environment &env, const RobotQuery &q, const Trajectory &traj, int robot,
                                       double t0) {
  std::vector<Violation> out;
  const Model &m = *q.model;
  if (traj.states.empty() || traj.actions.size() + 1 != traj.states.size() ||
      traj.durations.size() != traj.actions.size()) {
    out.push_back(make(ViolationKind::Length, robot, -1, t0, "needs T+1 states, T actions and T durations"));
    return out;
  }
  for (const auto &x : traj.states)
    if (x.size() != m.stateDim()) {
      out.push_back(make(ViolationKind::Length, robot, -1, t0, "state of wrong dimension"));
      return out;
    }
  for (const auto &u : traj.actions)
    if (u.size() != m.controlDim()) {
      out.push_back(make(ViolationKind::Length, robot, -1, t0, "control of wrong dimension"));
      return out;
    }
  const bool disc = q.footprint.isDiscOfRadius();
  if (m.distance(traj.states.front(), q.start) > 1e-9)
    out.push_back(make(ViolationKind::Start, robot, 0, t0, "first state is not the start"));
  double t = t0;
  for (size_t k = 0; k < traj.states.size(); ++k) {
    const Vec &x = traj.states[k];
    const int ki = static_cast<int>(k);
    if (!x.allFinite()) {
      out.push_back(make(ViolationKind::State, robot, ki, t, "state is not finite"));
      return out;
    }
    // Beyond it differences of positions may overflow (docs/formats.md, numeric range).
    if (x.cwiseAbs().maxCoeff() > kMaxMagnitude) {
      out.push_back(make(ViolationKind::State, robot, ki, t, kOutOfRange));
      return out;
    }
    for (Eigen::Index i = 0; i < x.size(); ++i)
      if (x[i] < m.stateLower()[i] - 1e-9 || x[i] > m.stateUpper()[i] + 1e-9)
        out.push_back(make(ViolationKind::State, robot, ki, t,
                           "component " + std::to_string(i) + " = " + significant(x[i], 4) + " out of bounds"));
    for (const AngleLimit &l : m.angleLimits())
      if (const double gap = wrapAngle(x[l.a] - x[l.b]); std::abs(gap) > l.limit + 1e-9)
        out.push_back(make(ViolationKind::State, robot, ki, t,
                           "components " + std::to_string(l.a) + " and " + std::to_string(l.b) + " differ by " +
                               significant(gap, 4) + ", beyond " + significant(l.limit, 4)));
    const Eigen::Vector3d p = m.position(x);
    if (!env.inside(p))
      out.push_back(make(ViolationKind::Workspace, robot, ki, t, "footprint centre outside the workspace"));
    if (k + 1 == traj.states.size()) {
      if (k == 0)
        if (int o = disc ? env.collidingObstacle(p, q.radius) : place(q.footprint, m, x).collidingObstacle(env);
            o >= 0) {
          out.push_back(
              make(ViolationKind::Obstacle, robot, ki, t, "footprint overlaps obstacle " + std::to_string(o)));
          out.back().other = o;
        }
      break;
    }
    const Vec &u = traj.actions[k];
    const double dt = traj.durations[k];
    if (!(dt > 0.0 && dt <= kMaxStepDuration + 1e-12))
      out.push_back(
          make(ViolationKind::Duration, robot, ki, t, "duration " + significant(dt, 4) + " outside (0, 0.1]"));
    if (!u.allFinite()) {
      out.push_back(make(ViolationKind::Control, robot, ki, t, "control is not finite"));
      return out;
    }
    for (Eigen::Index i = 0; i < u.size(); ++i)
      if (u[i] < m.controlLower()[i] - 1e-9 || u[i] > m.controlUpper()[i] + 1e-9)
        out.push_back(make(ViolationKind::Control, robot, ki, t,
                           "component " + std::to_string(i) + " = " + significant(u[i], 4) + " out of bounds"));
    const double err = m.difference(traj.states[k + 1], m.step(x, u, dt)).lpNorm<Eigen::Infinity>();
    if (!(err <= kDynamicsTolerance))
      out.push_back(make(ViolationKind::Dynamics, robot, ki, t, "Euler step off by " + significant(err, 4)));
    const Eigen::Vector3d pn = m.position(traj.states[k + 1]);
    if (int o =
            disc ? env.collidingObstacle(p, pn, q.radius) : sweptObstacle(env, q.footprint, m, x, traj.states[k + 1]);
        o >= 0) {
      out.push_back(make(ViolationKind::Obstacle, robot, ki, t, "footprint overlaps obstacle " + std::to_string(o)));
      out.back().other = o;
    }
    t += dt;
  }
  const double gd = m.distance(traj.states.back(), q.goal);
  if (!(gd <= q.goalTolerance))
    out.push_back(make(ViolationKind::Goal, robot, static_cast<int>(traj.states.size()) - 1, t,
                       "last state is " + significant(gd, 4) + " from the goal (tolerance " +
                           significant(q.goalTolerance, 4) + ")"));
  return out;
}

std::vector<Violation> checkKeepOuts(const Motion &motion, const std::vector<Motion> &others, int robot) {
  std::vector<Violation> out;
  for (size_t j = 0; j < others.size(); ++j)
    if (auto c = firstConflict(motion, others[j])) {
      out.push_back(make(ViolationKind::Collision, robot, stepAt(motion, c->time), c->time,
                         "closer than " + significant(motion.radius + others[j].radius, 4) + " to keep-out " +
                             std::to_string(j)));
      out.back().other = static_cast<int>(j);
    }
  return out;
}

namespace {

/// checkSolution, or with only >= 0 the part of it that involves robot `only`.
CheckReport check(const Instance &inst, const Solution &sol, int only) {
  CheckReport rep;
  if (sol.result.size() != inst.robots.size()) {
    rep.violations.push_back(make(ViolationKind::Length, -1, -1, 0,
                                  "solution has " + std::to_string(sol.result.size()) + " trajectories for " +
                                      std::to_string(inst.robots.size()) + " robots"));
    return rep;
  }
  std::vector<Motion> motions;
  bool wellFormed = true;
  const auto involved = [only](size_t i) { return only < 0 || static_cast<int>(i) == only; };
  for (size_t i = 0; i < inst.robots.size(); ++i) {
    if (!involved(i)) {
      rep.cost += sol.result[i].duration();
      rep.makespan = std::max(rep.makespan, sol.result[i].duration());
      continue;
    }
    auto v = checkTrajectory(inst.env, queryOf(inst, static_cast<int>(i)), sol.result[i], static_cast<int>(i));
    for (const auto &x : v)
      wellFormed &=
          x.kind != ViolationKind::Length &&
          !(x.kind == ViolationKind::State && (x.message == "state is not finite" || x.message == kOutOfRange));
    // Continuous-time motions need non-decreasing, finite knot times.
    for (double d : sol.result[i].durations)
      wellFormed &= d >= 0.0;
    wellFormed &= std::isfinite(sol.result[i].duration());
    rep.violations.insert(rep.violations.end(), v.begin(), v.end());
    rep.cost += sol.result[i].duration();
    rep.makespan = std::max(rep.makespan, sol.result[i].duration());
  }
  if (!wellFormed)
    return rep;
  std::vector<Footprint> shapes;
  for (const auto &r : inst.robots)
    shapes.push_back(r.shape());
  std::vector<BodyMotion> bodies;
  for (size_t i = 0; i < inst.robots.size(); ++i) {
    const auto &r = inst.robots[i];
    // Disc footprints: the closed form; others: the bisection of check/footprint_check.hpp.
    motions.push_back(motionOf(*r.model, sol.result[i], r.radius));
    bodies.push_back(bodyMotionOf(*r.model, shapes[i], sol.result[i]));
  }
  auto conflict = [&](size_t i, size_t j) {
    if (shapes[i].isDisc() && shapes[j].isDisc())
      return firstConflict(motions[i], motions[j], 0.0, rep.makespan);
    return firstContact(bodies[i], bodies[j], 0.0, rep.makespan);
  };
  for (size_t i = 0; i < motions.size(); ++i)
    for (size_t j = i + 1; j < motions.size(); ++j) {
      if (!involved(i) && !involved(j))
        continue;
      if (auto c = conflict(i, j)) {
        const bool discs = shapes[i].isDisc() && shapes[j].isDisc();
        Violation v =
            make(ViolationKind::Collision, static_cast<int>(i), stepAt(motions[i], c->time), c->time,
                 discs ? "closer than " + significant(motions[i].radius + motions[j].radius, 4) + " to robot " +
                             std::to_string(j) + " (min distance " + significant(c->distance, 4) + ")"
                       : "footprint meets robot " + std::to_string(j) + "'s (separation " +
                             significant(c->distance, 4) + ")");
        v.other = static_cast<int>(j);
        rep.violations.push_back(v);
      }
    }
  return rep;
}

} // namespace

CheckReport checkSolution(const Instance &inst, const Solution &sol) { return check(inst, sol, -1); }

CheckReport checkRobotInSolution(const Instance &inst, const Solution &sol, int robot) {
  return check(inst, sol, robot);
}

std::string describe(const Violation &v) {
  std::string s;
  if (v.robot >= 0)
    s += "robot " + std::to_string(v.robot);
  if (v.step >= 0)
    s += " step " + std::to_string(v.step);
  s += " t=" + significant(v.time, 4) + ": " + kindName(v.kind) + ": " + v.message;
  return s;
}

} // namespace karc
