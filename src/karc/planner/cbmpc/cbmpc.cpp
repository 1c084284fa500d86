// `cbmpc`: CB-MPC, the optimisation-based baseline of the K-ARC paper (Sec. V-A "Experiment
// Setup"; Tajbakhsh, Biegler, Johnson, "Conflict-Based Model Predictive Control for Scalable
// Multi-Robot Motion Planning", ICRA 2024): the CBS high level of planner/cbs; the low level
// plans a robot with the free-time trajectory optimiser (engine/optimize, the K-ARC paper's
// Eq. 2), warm-started from its kinematic RRT guide path (engine/guide) at the root; a
// replan keeps the current trajectory until shortly before its constraints (the receding
// horizon) and optimises the rest, warm-started from the current trajectory, or where
// that fails from a corridor guide timed around the constraints. The node's
// constraints enter as signed-distance keep-outs: for a constraint (c, [t, t + h]) the
// footprint keeps r_i + r_c from c during [t, t + h] (the K-ARC paper's wording).
#include "karc/planner/cbmpc/cbmpc.hpp"

#include "karc/engine/guide/guide.hpp"
#include "karc/engine/optimize/optimizer.hpp"
#include "karc/engine/optimize/prioritized.hpp"
#include "karc/planner/cbs/constraint_tree.hpp"
#include "karc/util/log.hpp"
#include "karc/util/parallel.hpp"

#include <algorithm>
#include <atomic>

namespace karc {

namespace {

/// IPOPT iterations per optimisation. Replans that converge take 60-270 iterations at
/// 3-5 ms each; one that does not can fall back to MUMPS on a nearly singular KKT system at
/// 0.1-0.2 s an iteration (a 358-step replan on the 4-robot open cross ran 278 iterations,
/// 48 s, machine loaded): a search is better off trying other nodes.
constexpr int kIterations = 150;
/// Seconds before a replan's earliest constraint from which it is optimised again.
constexpr double kHold = 1.0;

class OptimizerLowLevel final : public LowLevel {
public:
  OptimizerLowLevel(const Instance &inst, const std::vector<std::optional<GuidePath>> &guides, double effortWeight)
      : inst_(inst), guides_(guides), effortWeight_(effortWeight) {}

  std::optional<std::vector<Trajectory>> plan(const std::vector<int> &robots,
                                              const std::vector<const Constraint *> &constraints,
                                              const std::vector<const Trajectory *> &current,
                                              const std::vector<const Motion *> &others,
                                              const Deadline &deadline) override {
    const int i = robots.front(); // no merging: groups of one
    const Model &model = *inst_.robots[static_cast<size_t>(i)].model;
    OptimizeProblem op;
    op.env = &inst_.env;
    op.query = queryOf(inst_, i);
    op.deadline = deadline;
    op.maxIterations = kIterations;
    op.beta = effortWeight_;
    for (const Constraint *c : constraints) {
      const std::vector<KeepOut> discs = constraintDiscs(*c);
      op.timedKeepOuts.insert(op.timedKeepOuts.end(), discs.begin(), discs.end());
    }
    // A replan keeps the current trajectory up to kHold before its earliest constraint
    // (no constraint reaches back there, so that part satisfies them all) and optimises
    // only what follows, from the state there (the receding horizon of Tajbakhsh et al.:
    // the past of a replan is not planned again).
    Trajectory prefix;
    size_t hold = 0; // steps kept
    if (current.empty()) {
      op.warmStates = guides_[static_cast<size_t>(i)]->states;
    } else {
      const Trajectory &cur = *current.front();
      double earliest = cur.duration();
      for (const Constraint *c : constraints)
        earliest = std::min(earliest, c->keepOut.start());
      for (double t = 0.0; hold < cur.steps() && t + cur.durations[hold] <= earliest - kHold; ++hold)
        t += cur.durations[hold];
      const auto h = static_cast<long>(hold);
      prefix = cur.slice(0, hold);
      op.query.start = cur.states[hold];
      op.t0 = prefix.duration();
      op.warmStates.assign(cur.states.begin() + h, cur.states.end());
      op.warmDt = hold < cur.steps() ? cur.durations[hold] : 0.0;
    }
    std::vector<Motion> avoid;
    for (const Motion *m : others)
      avoid.push_back(*m);
    const int steps = stepsForWarmStart(model, op.warmStates.size());
    const double warmDt = op.warmDt;
    // First clear of the other robots' current trajectories as well (conflict avoidance),
    // then of the constraints only; each at the warm start's pace, then with twice the
    // steps (room to wait or detour at up to dtMax). A replan makes only the first of
    // these attempts: where it fails, the timed warm starts below succeed more often and
    // sooner (docs/planners.md).
    const bool replan = !current.empty();
    int attempts = 0;
    for (const bool clear : {true, false}) {
      if (clear && avoid.empty())
        continue;
      op.keepOuts = clear ? avoid : std::vector<Motion>{};
      for (int k : {1, 2}) {
        op.steps = std::min(k * steps, kMaxPrioritizedSteps);
        op.warmDt = k == 1 ? warmDt : 0.0;
        if ((k == 2 && op.steps == steps) || (replan && attempts == 1))
          break;
        ++attempts;
        ++optimizations_;
        OptimizeResult r = optimizeTrajectory(op);
        if (logEnabled(LogLevel::Debug)) {
          logLine(LogLevel::Debug,
                  "cbmpc: robot " + std::to_string(i) + ": " + std::to_string(op.steps) + " steps from step " +
                      std::to_string(hold) + ", " + std::to_string(op.keepOuts.size()) + " moving and " +
                      std::to_string(op.timedKeepOuts.size()) + " timed keep-outs: " + r.status + " after " +
                      std::to_string(r.iterations) + " iterations, " + std::to_string(r.seconds) + " s");
        }
        if (r.success) {
          avoided_ += clear ? 1 : 0;
          held_ += hold > 0 ? 1 : 0;
          prefix.append(r.traj);
          return std::vector<Trajectory>{std::move(prefix)};
        }
        ++failures_;
        if (deadline.expired())
          return std::nullopt;
      }
    }
    // Where the warm start runs into a constraint among obstacles (the cluttered cross),
    // the keep-outs push the optimiser into the walls. A warm start timed around them
    // (engine/guide/corridor) waits or steps aside instead, as K-ARC's prioritised level
    // does: first clear of the other robots as well, then of the constraints only.
    std::vector<Motion> passing;
    for (const Constraint *c : constraints)
      passing.push_back(c->keepOut);
    for (const bool clear : {true, false}) {
      if ((clear && avoid.empty()) || (!clear && passing.empty()))
        continue;
      PrioritizedProblem pp;
      pp.env = &inst_.env;
      pp.robots = {op.query};
      pp.warm = {op.warmStates};
      pp.steps = {steps};
      pp.t0 = op.t0;
      pp.keepOuts = clear ? avoid : std::vector<Motion>{};
      pp.passing = passing;
      pp.order = {0};
      pp.beta = effortWeight_;
      pp.deadline = deadline;
      PrioritizedResult r = prioritizedOptimize(pp);
      optimizations_ += r.optimizations;
      failures_ += r.optimizations - (r.success ? 1 : 0); // only the last one can succeed
      if (logEnabled(LogLevel::Debug))
        logLine(LogLevel::Debug, "cbmpc: robot " + std::to_string(i) + ": timed warm start" +
                                     (clear ? " clear of all: " : ": ") + (r.success ? "solved" : r.status));
      if (r.success) {
        ++timed_;
        avoided_ += clear ? 1 : 0;
        held_ += hold > 0 ? 1 : 0;
        prefix.append(r.trajs.front());
        return std::vector<Trajectory>{std::move(prefix)};
      }
      if (deadline.expired())
        return std::nullopt;
    }
    return std::nullopt;
  }

  nlohmann::json stats() const override {
    return {{"optimizations", optimizations_.load()},
            {"optimizer_failures", failures_.load()},
            {"replans_clear_of_all", avoided_.load()},
            {"replans_timed", timed_.load()},
            {"replans_from_prefix", held_.load()}};
  }

private:
  const Instance &inst_;
  const std::vector<std::optional<GuidePath>> &guides_;
  const double effortWeight_;
  std::atomic<long> optimizations_{0}, failures_{0}, avoided_{0}, held_{0}, timed_{0};
};

class CbmpcPlanner final : public Planner {
public:
  std::string name() const override { return "cbmpc"; }

  PlanResult solve(const Instance &inst, const PlanOptions &opts) override {
    const Stopwatch clock;
    const Deadline deadline(std::max(0.05, opts.timeLimit - 0.25), opts.cancel);
    PlanResult res;
    const auto guides = planGuides(inst, opts.seed, deadline.sub(std::max(2.0, 0.2 * opts.timeLimit)), opts.threads);
    const double guideSeconds = clock.seconds();
    reportProgress(opts, guideSeconds, "guides", -1.0, "guides planned");
    CbsResult r;
    nlohmann::json lowStats = nlohmann::json::object();
    if (std::all_of(guides.begin(), guides.end(), [](const auto &g) { return g.has_value(); })) {
      const auto low = makeCbmpcLowLevel(inst, guides, opts.effortWeight);
      CbsOptions o;
      o.deadline = deadline;
      o.threads = resolveThreads(opts.threads);
      o.focal = opts.focal;
      o.name = name();
      o.onExpand = [&](const std::string &line) { reportProgress(opts, clock.seconds(), "node", -1.0, line); };
      r = searchConstraintTree(inst, *low, o);
      lowStats = low->stats();
    } else {
      r.status = "no guide path";
    }
    res.solution.solved = r.success;
    res.solution.result = std::move(r.trajs);
    res.stats = r.stats.toJson();
    res.stats.update(lowStats);
    res.stats["status"] = r.status;
    res.stats["phases"] = {
        {"guide", guideSeconds}, {"low_level", r.stats.lowLevelSeconds}, {"conflicts", r.stats.conflictSeconds}};
    finalizeResult(inst, name(), clock.seconds(), res);
    return res;
  }
};

} // namespace

std::unique_ptr<Planner> makeCbmpcPlanner() { return std::make_unique<CbmpcPlanner>(); }

std::unique_ptr<LowLevel> makeCbmpcLowLevel(const Instance &inst, const std::vector<std::optional<GuidePath>> &guides,
                                            double effortWeight) {
  return std::make_unique<OptimizerLowLevel>(inst, guides, effortWeight);
}

} // namespace karc
