#include "karc/planner/karc/timing.hpp"

#include "karc/engine/optimize/optimizer.hpp"

#include <cmath>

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

} // namespace

void appendHold(const Model &model, const Vec &hold, double gap, Trajectory &t) {
  const int k = static_cast<int>(std::ceil(gap / kMaxStepDuration - 1e-9));
  for (int s = 0; s < k; ++s)
    t.push(model, hold, gap / k);
}

bool padWindow(KarcRun &run, Window &w) {
  if (run.segments->isLast(w.e))
    return true; // finished robots stay at their goals
  const Stopwatch sw;
  const double D = w.duration();
  bool ok = true;
  for (int i = 0; i < run.n && ok; ++i) {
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
    ok = resolveFixed(run, w, i, D);
  }
  run.stats.phases["timing"] += sw.seconds();
  return ok;
}

} // namespace karc
