// Free-time trajectory optimisation (K-ARC Eq. 2), see optimizer.hpp and docs/optimizer.md:
// warm start, pruned clearance constraints, IPOPT solve, Euler replay, exact check, and
// safety passes that add the constraints the check shows missing.
#include "karc/engine/optimize/optimizer.hpp"

#include "karc/check/checker.hpp"
#include "karc/check/footprint_check.hpp"
#include "karc/engine/optimize/clearance_rows.hpp"
#include "karc/engine/optimize/ipopt_solve.hpp"
#include "karc/engine/optimize/trajectory_nlp.hpp"
#include "karc/util/text.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace karc {

namespace {

using detail::NlpSetup;
using detail::RowContext;
using detail::SolveOutcome;

/// The goal constraint asks for this fraction of the tolerance (room for replay drift).
constexpr double kGoalShrink = 0.95;
/// Finite state and workspace bounds are tightened by this (relative) amount so that the
/// Euler replay, which differs from the NLP states by the remaining dynamics residual,
/// stays inside the checker's 1e-9 bound tolerance.
constexpr double kBoundShrink = 1e-5;
/// Constraint pairs are kept when the warm start comes this close to violating them.
constexpr double kWarmSlack = 0.3;
/// Knots next to a kept (knot, obstacle) pair are kept too (the path bends around obstacles).
constexpr int kWarmDilation = 2;
/// Safety passes add pairs the solution comes this close to violating: kSafetySlack in the
/// first kNearPasses solves, kWarmSlack in the kWidePasses after them. Among dense traffic
/// each solve moves the robot more than 0.1 m from the last and meets a keep-out no row
/// held; the wide passes hold those too (docs/optimizer.md, "Safety passes").
constexpr double kSafetySlack = 0.1;
constexpr int kNearPasses = 4;
constexpr int kWidePasses = 4;
/// Keep-out knots are matched over warm dt * [1 - w, 1 + w].
constexpr double kTimeWindow = 0.3;

/// The query's state sequence with angles unwrapped (consecutive differences wrapped) and
/// the first angle moved next to the start's.
std::vector<Vec> unwrap(const Model &model, const std::vector<Vec> &xs, const Vec &start) {
  std::vector<Vec> out;
  out.reserve(xs.size());
  for (const Vec &x : xs) {
    const Vec &ref = out.empty() ? start : out.back();
    Vec y = x;
    for (int i : model.angleIndices())
      y[i] = ref[i] + wrapAngle(x[i] - ref[i]);
    out.push_back(y);
  }
  return out;
}

/// count states, linearly interpolated at uniform parameters of the sequence's index.
std::vector<Vec> resample(const std::vector<Vec> &xs, int count) {
  if (static_cast<int>(xs.size()) == count)
    return xs;
  std::vector<Vec> out;
  const double last = static_cast<double>(xs.size() - 1);
  for (int k = 0; k < count; ++k) {
    const double s = count > 1 ? last * k / (count - 1) : 0.0;
    const size_t i = std::min(static_cast<size_t>(s), xs.size() - 1);
    if (i + 1 >= xs.size()) {
      out.push_back(xs.back());
      continue;
    }
    const double a = s - static_cast<double>(i);
    out.push_back((1 - a) * xs[i] + a * xs[i + 1]);
  }
  return out;
}

/// Least-squares control for x -> xn in one Euler step (exact for control-affine f).
Vec fitControl(const Model &model, const Vec &x, const Vec &xn, double dt) {
  Vec u0 = Vec::Zero(model.controlDim());
  for (int c = 0; c < model.controlDim(); ++c) {
    const double lo = model.controlLower()[c], hi = model.controlUpper()[c];
    if (std::isfinite(lo) && std::isfinite(hi))
      u0[c] = 0.5 * (lo + hi);
  }
  u0 = model.clampControl(u0);
  Mat fx, fu;
  model.jacobians(x, u0, fx, fu);
  const Vec r = (xn - x) / dt - model.dynamics(x, u0);
  return model.clampControl(u0 + fu.completeOrthogonalDecomposition().solve(r));
}

/// checkTrajectory plus continuous-time clearance from the keep-outs from t0 on (the robot's
/// motion before t0 is not this trajectory's): cover discs against cover discs, and with
/// `exact`, where those meet, the exact footprints (firstFootprintConflict).
std::vector<Violation> verify(const OptimizeProblem &p, const Trajectory &traj, bool exact) {
  std::vector<Violation> out = checkTrajectory(*p.env, p.query, traj, 0, p.t0);
  if (!out.empty())
    return out;
  const Motion me = motionOf(*p.query.model, p.query.footprint, traj, p.query.radius, p.t0);
  const double until = p.continued ? p.t0 + traj.duration() : 1e300;
  for (size_t j = 0; j < p.keepOuts.size(); ++j)
    if (auto c = exact ? firstFootprintConflict(me, p.keepOuts[j], p.t0, until)
                       : firstConflict(me, p.keepOuts[j], p.t0, until)) {
      Violation v;
      v.kind = ViolationKind::Collision;
      v.other = static_cast<int>(j);
      v.time = c->time;
      v.message = "closer than " + significant(me.radius + p.keepOuts[j].radius, 4) + " to keep-out " +
                  std::to_string(j) + " (distance " + significant(c->distance, 4) + ")";
      out.push_back(v);
    }
  for (size_t j = 0; j < p.timedKeepOuts.size(); ++j) {
    const KeepOut &t = p.timedKeepOuts[j];
    if (t.t1 < p.t0 || t.t0 > until)
      continue;
    Motion still;
    still.pos = {t.center, t.center};
    still.times = {t.t0, t.t1};
    still.radius = t.radius;
    if (auto c = firstConflict(me, still, std::max(p.t0, t.t0), std::min(t.t1, until))) {
      Violation v;
      v.kind = ViolationKind::Collision;
      v.other = static_cast<int>(j);
      v.time = c->time;
      v.message = "closer than " + significant(me.radius + t.radius, 4) + " to timed keep-out " + std::to_string(j);
      out.push_back(v);
    }
  }
  return out;
}

std::optional<std::string> invalid(const OptimizeProblem &p) {
  const Model *m = p.query.model;
  if (p.env == nullptr || m == nullptr)
    return "environment and model are required";
  if (p.steps < 1)
    return "steps must be positive";
  if (p.query.start.size() != m->stateDim() || p.query.goal.size() != m->stateDim() || !p.query.start.allFinite() ||
      !p.query.goal.allFinite())
    return "start or goal of wrong dimension or not finite";
  if (!(p.dtMin > 0.0 && p.dtMin <= p.dtMax && p.dtMax <= kMaxStepDuration))
    return "need 0 < dtMin <= dtMax <= " + significant(kMaxStepDuration, 4);
  for (const Vec &x : p.warmStates)
    if (x.size() != m->stateDim() || !x.allFinite())
      return "warm state of wrong dimension or not finite";
  for (const Motion &k : p.keepOuts)
    if (k.pos.empty() || k.pos.size() != k.times.size() || !std::is_sorted(k.times.begin(), k.times.end()))
      return "keep-out motion without knots or with unsorted times";
  return std::nullopt;
}

} // namespace

OptimizeResult optimizeTrajectory(const OptimizeProblem &problem) { return detail::optimizeTrajectory(problem, {}); }

OptimizeResult detail::optimizeTrajectory(const OptimizeProblem &p, const SolverOptions &options) {
  Stopwatch watch;
  OptimizeResult res;
  auto finish = [&](std::string status) {
    res.status = std::move(status);
    res.seconds = watch.seconds();
    return res;
  };
  if (auto why = invalid(p))
    return finish("invalid problem: " + *why);
  if (p.steps > kMaxOptimizeSteps)
    return finish("too large: " + std::to_string(p.steps) + " steps (at most " + std::to_string(kMaxOptimizeSteps) +
                  ")");
  const Model &model = *p.query.model;
  RowContext c(p, model);
  c.T = p.steps;
  c.n = model.stateDim();
  c.m = model.controlDim();
  c.wd = model.workspaceDim();
  c.vmax = model.maxSpeed();
  const double reach = c.T * p.dtMax * c.vmax;
  const double gap = (model.position(p.query.goal) - model.position(p.query.start)).norm() - p.query.goalTolerance;
  if (gap > reach)
    return finish("unreachable: goal is " + significant(gap, 4) +
                  " beyond the tolerance, T dtMax maxSpeed = " + significant(reach, 4));

  // Warm states: unwrapped, resampled to T+1, x_0 = start; straight line without any.
  std::vector<Vec> xs;
  if (p.warmStates.empty()) {
    Vec goal = p.query.goal;
    for (int i : model.angleIndices())
      goal[i] = p.query.start[i] + wrapAngle(goal[i] - p.query.start[i]);
    for (int k = 0; k <= c.T; ++k)
      xs.push_back(p.query.start + (goal - p.query.start) * (static_cast<double>(k) / c.T));
  } else {
    xs = resample(unwrap(model, p.warmStates, p.query.start), c.T + 1);
  }
  xs.front() = p.query.start;
  double warmDt = p.warmDt;
  if (!(warmDt > 0.0)) {
    double length = 0.0;
    for (size_t k = 1; k < xs.size(); ++k)
      length += (model.position(xs[k]) - model.position(xs[k - 1])).norm();
    warmDt = length > 0.0 ? length / (c.T * model.cruiseSpeed()) : p.dtMax;
  }
  warmDt = std::clamp(warmDt, p.dtMin, p.dtMax);

  NlpSetup s;
  s.model = &model;
  s.steps = c.T;
  s.t0 = p.t0;
  s.dtMin = p.dtMin;
  s.dtMax = p.dtMax;
  s.beta = p.beta;
  s.exactHessian = options.exactHessian;
  s.start = p.query.start;
  s.goal = p.query.goal;
  for (int i : model.angleIndices())
    s.goal[i] = xs.back()[i] + wrapAngle(s.goal[i] - xs.back()[i]);
  s.goalRadius = kGoalShrink * p.query.goalTolerance;
  s.controlScale = Vec::Ones(c.m);
  for (int j = 0; j < c.m; ++j) {
    const double b = std::max(std::abs(model.controlLower()[j]), std::abs(model.controlUpper()[j]));
    if (std::isfinite(b) && b > 0.0)
      s.controlScale[j] = b;
  }
  s.stateLower = model.stateLower();
  s.stateUpper = model.stateUpper();
  for (int a = 0; a < c.wd; ++a) {
    s.stateLower[a] = std::max(s.stateLower[a], p.env->min[a]);
    s.stateUpper[a] = std::min(s.stateUpper[a], p.env->max[a]);
  }
  for (int i = 0; i < c.n; ++i) {
    if (std::isfinite(s.stateLower[i]))
      s.stateLower[i] += kBoundShrink * std::max(1.0, std::abs(s.stateLower[i]));
    if (std::isfinite(s.stateUpper[i]))
      s.stateUpper[i] -= kBoundShrink * std::max(1.0, std::abs(s.stateUpper[i]));
  }
  if (p.restAtEnd)
    s.zeroAtEnd = model.restIndices();
  s.obstacles = &p.env->obstacles;
  c.duplicate = detail::duplicateObstacles(p.env->obstacles);
  // Knot clearance that keeps the whole Euler segment clear: a segment of length L whose
  // ends are D from a set stays sqrt(D^2 - L^2/4) away, with L <= vmax dtMax.
  const double half = 0.5 * c.vmax * p.dtMax, want = p.query.radius + p.margin;
  c.obstacleClearance = std::sqrt(want * want + half * half);
  // A box footprint keeps its cover discs clear; a disc's centre moves at most
  // vmax + (angle rate) |offset|.
  const bool box = !p.query.footprint.isDiscOfRadius();
  if (box) {
    c.discs = p.query.footprint.cover().parts;
    s.discs = c.discs;
    for (const FootprintPart &d : c.discs) {
      const double rate = d.angle >= 0 ? model.maxAngleRate(d.angle) : 0.0;
      const double h = 0.5 * (c.vmax + rate * d.offset.norm()) * p.dtMax, w = d.radius + p.margin;
      c.discClearance.push_back(std::sqrt(w * w + h * h));
      const double turn = std::min(rate * p.dtMax, std::numbers::pi);
      c.discRadius.push_back(d.radius + turnSagitta(d.offset.norm(), turn));
      c.discSpeed.push_back(c.vmax + rate * d.offset.norm());
    }
  }
  for (const Motion &k : p.keepOuts)
    for (Motion &d : discMotions(k))
      c.motions.push_back(std::move(d));
  if (p.shrinkAtRest && box) {
    // The keep-outs' discs, shrunk where the own discs overlap them at the start or goal
    // (keepOutDiscs); verify() then judges the keep-outs by their exact footprints.
    RestDiscs rest;
    rest.disc = false;
    rest.start = placedDiscs(model, p.query.footprint, p.query.radius, p.query.start);
    rest.goal = placedDiscs(model, p.query.footprint, p.query.radius, p.query.goal);
    for (size_t d = 0; d < c.discs.size(); ++d)
      rest.start[d].radius = rest.goal[d].radius = c.discRadius[d];
    const double ownSpeed = *std::max_element(c.discSpeed.begin(), c.discSpeed.end());
    std::vector<Motion> shrunk = keepOutDiscs(p.keepOuts, p.t0, rest, p.margin, ownSpeed, p.dtMax);
    for (size_t j = 0; j < shrunk.size() && !res.shrunkAtRest; ++j)
      res.shrunkAtRest = shrunk[j].radius != c.motions[j].radius;
    if (res.shrunkAtRest)
      c.motions = std::move(shrunk);
  }
  s.motions = &c.motions;
  for (const Motion &mo : c.motions)
    c.keepOutSpeed.push_back(detail::maxMotionSpeed(mo));

  const double dtLo = std::max(p.dtMin, (1 - kTimeWindow) * warmDt);
  const double dtHi = std::min(p.dtMax, (1 + kTimeWindow) * warmDt);
  detail::addRows(c, s, xs, dtLo, dtHi, kWarmSlack, kWarmDilation);

  s.initial.assign(static_cast<size_t>((c.T + 1) * c.n + c.T * c.m + 1), 0.0);
  for (int k = 0; k <= c.T; ++k)
    std::copy(xs[static_cast<size_t>(k)].data(), xs[static_cast<size_t>(k)].data() + c.n, s.initial.begin() + k * c.n);
  for (int k = 0; k < c.T; ++k) {
    Vec u = static_cast<int>(p.warmControls.size()) == c.T && p.warmControls[static_cast<size_t>(k)].size() == c.m
                ? model.clampControl(p.warmControls[static_cast<size_t>(k)])
                : fitControl(model, xs[static_cast<size_t>(k)], xs[static_cast<size_t>(k) + 1], warmDt);
    for (int j = 0; j < c.m; ++j)
      s.initial[static_cast<size_t>((c.T + 1) * c.n + k * c.m + j)] = u[j] / s.controlScale[j];
  }
  s.initial.back() = warmDt;

  const std::vector<double> warm = s.initial;
  std::string last;
  for (int pass = 0; pass < kNearPasses + kWidePasses; ++pass) {
    if (p.deadline.expired())
      return finish(last.empty() ? "deadline passed before solving" : last + "; deadline passed");
    if (const size_t rows = s.obstacleRows.size() + s.clearanceRows.size(); rows > kMaxClearanceRows)
      return finish((last.empty() ? "" : last + "; ") + "too large: " + std::to_string(rows) +
                    " clearance rows (at most " + std::to_string(kMaxClearanceRows) + ")");
    SolveOutcome out = detail::solveNlp(s, p, options.linearSolver);
    res.iterations += out.iterations;
    if (out.z.empty())
      return finish(out.status);
    const double dt = out.z.back();
    Trajectory traj;
    traj.states.push_back(p.query.start);
    for (int k = 0; k < c.T; ++k) {
      Vec u = Eigen::Map<const Vec>(out.z.data() + (c.T + 1) * c.n + k * c.m, c.m).cwiseProduct(s.controlScale);
      traj.push(model, model.clampControl(u), dt);
    }
    if (p.restAtEnd)
      // The replay leaves rounding residue where the NLP has exact zeros; well inside the
      // checker's dynamics tolerance, and then the model can hold the state exactly.
      for (int i : model.restIndices())
        if (std::abs(traj.states.back()[i]) < 1e-7)
          traj.states.back()[i] = 0.0;
    res.traj = traj;
    res.dt = dt;
    res.objective = out.objective;
    const std::vector<Violation> viol = verify(p, traj, res.shrunkAtRest);
    if (viol.empty()) {
      res.success = true;
      return finish(out.status);
    }
    const Violation &v = viol.front();
    if (v.kind == ViolationKind::Goal)
      last = out.status + "; replay ends outside the goal region: " + v.message;
    else
      last = out.status + "; " + describe(v);
    // More rows only help a converged solve whose result the exact check finds too close.
    const bool clearance = std::all_of(viol.begin(), viol.end(), [](const Violation &x) {
      return x.kind == ViolationKind::Obstacle || x.kind == ViolationKind::Collision;
    });
    if (out.deadlineHit || !out.converged || !clearance)
      return finish(last);
    // Safety pass: constrain what the solution came close to and solve again, from the
    // warm start. Not from the solution: it went through a keep-out or obstacle where no
    // row held it, often right across (0.2-0.6 m deep), and IPOPT rarely finds its way
    // out from inside (cluttered cross 16: 26 of 47 second passes "infeasible" from the
    // solution, 4 of 51 from the warm start; docs/optimizer.md).
    const double slack = pass < kNearPasses ? kSafetySlack : kWarmSlack;
    int changed = detail::addRows(c, s, unwrap(model, traj.states, p.query.start), dt, dt, slack, 1);
    const Motion me = motionOf(model, p.query.footprint, traj, p.query.radius, p.t0);
    const std::vector<Motion> mine = discMotions(me);
    const std::vector<int> own = detail::ownDiscs(c);
    for (size_t d = 0; d < own.size(); ++d)
      for (size_t j = 0; j < c.motions.size(); ++j)
        if (auto cf = firstConflict(mine[d], c.motions[j], p.t0); cf && cf->time < p.t0 + c.T * dt)
          changed += detail::strengthen(c, s, static_cast<int>(j), own[d], cf->time, cf->distance, dt);
    if (changed == 0)
      return finish(last);
    s.initial = warm;
  }
  return finish(last);
}

} // namespace karc
