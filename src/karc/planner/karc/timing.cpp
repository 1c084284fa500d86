#include "karc/planner/karc/timing.hpp"

#include "karc/engine/kinorrt/layout.hpp"
#include "karc/engine/optimize/optimizer.hpp"

#include <cmath>
#include <optional>

namespace karc {

namespace {

/// Re-optimise robot i over the window with its duration fixed to D. The others' current
/// window motions are keep-outs, so that stretching does not undo a resolved conflict;
/// failing that, it is stretched alone and the conflict search takes over.
bool resolveFixed(KarcRun &run, Window &w, int i, double D) {
  Trajectory &t = w.traj[static_cast<size_t>(i)];
  std::vector<Motion> others = w.motions(run.inst);
  others.erase(others.begin() + i);
  for (const bool avoid : {true, false})
    for (double stretch : {1.0, run.params.stretchRetry}) {
      OptimizeProblem op;
      if (avoid)
        op.keepOuts = others;
      op.env = &run.inst.env;
      op.query = run.segments->query(i, w.start[static_cast<size_t>(i)], w.e);
      op.steps = static_cast<int>(std::ceil(stretch * D / kMaxStepDuration - 1e-9));
      op.dtMin = op.dtMax = D / op.steps;
      op.warmStates = t.states;
      op.t0 = w.t0;
      op.restAtEnd = !run.segments->isLast(w.e);
      op.beta = run.opts.effortWeight;
      op.deadline = run.deadline.sub(run.params.optimizeBudget);
      ++run.stats.optimizations;
      ++run.stats.resolves;
      OptimizeResult r = optimizeTrajectory(op);
      if (r.success) {
        t = std::move(r.traj);
        return true;
      }
      if (budgetReached(op.deadline, run.deadline))
        ++run.stats.optimizeBudgetsReached;
    }
  run.log("could not stretch robot " + std::to_string(i) + " to the window duration");
  return false;
}

/// Robot i's window end brought to rest by the model's braking law, then held for the rest
/// of `gap`: for an end the optimiser left just short of rest (IPOPT's acceptable level, a
/// few mm/s), which the model cannot hold bit for bit. False, and t unchanged, where the
/// model has no braking law, a brake step leaves the bounds, the workspace or touches an
/// obstacle, or braking takes longer than the gap.
bool brakeToHold(KarcRun &run, Window &w, int i, double gap) {
  Trajectory &t = w.traj[static_cast<size_t>(i)];
  const Model &model = *run.inst.robots[static_cast<size_t>(i)].model;
  const RobotQuery q = run.segments->query(i, w.start[static_cast<size_t>(i)], w.e);
  Trajectory tail;
  tail.states = {t.states.back()};
  double left = gap;
  while (!model.holdControl(tail.states.back())) {
    const double dt = std::min(kMaxStepDuration, left);
    const std::optional<Vec> u = dt > 1e-9 ? model.brakeControl(tail.states.back(), dt) : std::nullopt;
    if (!u)
      return false;
    kinorrt::pushBrakeStep(model, *u, dt, tail);
    const Vec &y = tail.states.back();
    const Vec &x = tail.states[tail.states.size() - 2];
    if (!model.withinBounds(y) || !run.inst.env.inside(model.position(y)) ||
        kinorrt::hitsObstacle(run.inst.env, q, x, y))
      return false;
    left -= dt;
  }
  if (left > 1e-9)
    appendHold(model, *model.holdControl(tail.states.back()), left, tail);
  t.append(tail);
  return true;
}

} // namespace

void appendHold(const Model &model, const Vec &hold, double gap, Trajectory &t) {
  const int k = static_cast<int>(std::ceil(gap / kMaxStepDuration - 1e-9));
  for (int s = 0; s < k; ++s)
    t.push(model, hold, gap / k);
}

std::set<int> padWindow(KarcRun &run, Window &w) {
  std::set<int> failed;
  if (run.segments->isLast(w.e))
    return failed; // finished robots stay at their goals
  const Stopwatch sw;
  const double D = w.duration();
  for (int i = 0; i < run.n; ++i) {
    Trajectory &t = w.traj[static_cast<size_t>(i)];
    const Model &model = *run.inst.robots[static_cast<size_t>(i)].model;
    const double gap = D - t.duration();
    if (gap <= 1e-9)
      continue;
    if (auto u = model.holdControl(t.states.back())) {
      appendHold(model, *u, gap, t);
      ++run.stats.holds;
      continue;
    }
    if (brakeToHold(run, w, i, gap)) {
      ++run.stats.brakes;
      continue;
    }
    if (!resolveFixed(run, w, i, D))
      failed.insert(i);
  }
  run.stats.phases["timing"] += sw.seconds();
  return failed;
}

} // namespace karc
