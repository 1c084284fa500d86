#include "karc/planner/karc/run.hpp"

#include "karc/engine/kinorrt/kinorrt.hpp"
#include "karc/engine/optimize/optimizer.hpp"
#include "karc/engine/optimize/prioritized.hpp"
#include "karc/util/parallel.hpp"

namespace karc {

namespace {

std::vector<std::string> levelNames(const Hierarchy &levels) {
  std::vector<std::string> names;
  for (const auto &l : levels)
    names.push_back(l->name());
  return names;
}

} // namespace

KarcRun::KarcRun(const Instance &inst_, const PlanOptions &opts_, const KarcParams &params_)
    : inst(inst_), opts(opts_), params(params_), deadline(params_.budget.run(opts_.timeLimit, opts_.cancel)),
      threads(resolveThreads(opts_.threads)), n(static_cast<int>(inst_.robots.size())),
      levels(defaultHierarchy(params_)), stats(levelNames(levels)) {
  stats.threads = threads;
}

void KarcRun::log(const std::string &message, LogLevel level) const {
  if (logEnabled(level))
    logLine(level, "[karc " + significant(clock.seconds(), 3) + " s] " + message);
}

std::optional<Trajectory> planSingle(KarcRun &run, int i, double t0, const Vec &start, int s, int e) {
  const KarcParams &P = run.params;
  const RobotQuery q = run.segments->query(i, start, e);
  OptimizeProblem op;
  op.env = &run.inst.env;
  op.query = q;
  op.warmStates = run.segments->warm(i, start, s, e);
  op.steps = stepsForWarmStart(*q.model, op.warmStates.size());
  op.t0 = t0;
  op.restAtEnd = !run.segments->isLast(e);
  op.beta = run.opts.effortWeight;
  op.deadline = run.deadline.sub(P.optimizeBudget);
  OptimizeResult r = optimizeTrajectory(op);
  ++run.stats.optimizations;
  if (r.success)
    return std::move(r.traj);
  op.steps *= P.retryStepFactor;
  r = optimizeTrajectory(op);
  ++run.stats.optimizations;
  if (r.success)
    return std::move(r.traj);
  if (budgetReached(op.deadline, run.deadline))
    ++run.stats.optimizeBudgetsReached;
  KinoRrtProblem kp;
  kp.env = &run.inst.env;
  kp.robots = {q};
  kp.t0 = t0;
  kp.goalMustStayFree = false;
  kp.restAtEnd = !run.segments->isLast(e);
  kp.seed = run.opts.seed * P.rrtSeedSalt + static_cast<unsigned>(i) * P.robotSeedSalt + static_cast<unsigned>(e);
  kp.deadline = run.deadline.sub(P.rrtBudget);
  KinoRrtResult k = planKinoRrt(kp);
  if (k.success)
    return std::move(k.trajs.front());
  if (budgetReached(kp.deadline, run.deadline))
    ++run.stats.rrtBudgetsReached;
  return std::nullopt;
}

} // namespace karc
