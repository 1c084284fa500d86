#include "karc/planner/improve/improve.hpp"

#include "karc/check/checker.hpp"
#include "karc/engine/guide/guide.hpp"
#include "karc/engine/optimize/optimizer.hpp"
#include "karc/engine/optimize/prioritized.hpp"
#include "karc/planner/improve/raise.hpp"
#include "karc/planner/improve/replan.hpp"
#include "karc/planner/improve/waits.hpp"
#include "karc/util/deadline.hpp"
#include "karc/util/log.hpp"
#include "karc/util/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace karc {

namespace {

/// Largest re-optimisation (steps of at most kMaxStepDuration): the optimiser's own limit,
/// longer trajectories are left as they are.
constexpr int kMaxImproveSteps = kMaxOptimizeSteps;
/// A re-optimisation may shorten the step to this share of the warm start's, the time window
/// over which the optimiser selects its keep-out rows (optimizer.cpp, kTimeWindow = 0.3);
/// larger gains come over several rounds.
constexpr double kMinStepShare = 0.7;
/// Re-optimisations of one robot in a row within a round, each from the previous result.
constexpr int kPasses = 3;
/// A change must save at least this much time (s) to be kept.
constexpr double kMinGain = 1e-3;
/// Rounds stop when one lowers the cost by less than this share.
constexpr double kMinRoundGain = 1e-3;
/// A robot is planned again from its guide when its duration exceeds this multiple of
/// its guide's length at top speed (a detour or a long wait the local re-optimisation keeps).
constexpr double kReplanRatio = 1.25;
/// Time for a robot's guide path (s).
constexpr double kGuideBudget = 1.0;

/// The trajectory's states at times k D / T, k = 0..T (D its duration), linear between its
/// states, angles the short way.
std::vector<Vec> sampleAtEqualTimes(const Model &model, const Trajectory &traj, int T) {
  const double D = traj.duration();
  std::vector<Vec> out;
  out.reserve(static_cast<size_t>(T) + 1);
  size_t j = 0;
  double tj = 0.0; // time of traj.states[j]
  for (int k = 0; k <= T; ++k) {
    const double t = D * k / T;
    while (j + 1 < traj.states.size() && tj + traj.durations[j] < t) {
      tj += traj.durations[j];
      ++j;
    }
    if (j + 1 >= traj.states.size() || k == T) {
      out.push_back(traj.states.back());
      continue;
    }
    const double s = traj.durations[j] > 0.0 ? std::clamp((t - tj) / traj.durations[j], 0.0, 1.0) : 1.0;
    out.push_back(traj.states[j] + model.difference(traj.states[j + 1], traj.states[j]) * s);
  }
  return out;
}

/// Robot i's trajectory re-optimised among the others' trajectories in `sol` (kPasses times
/// in a row while it gets shorter), or nullopt when the optimiser finds no valid shorter one.
std::optional<Trajectory> reoptimize(const Instance &inst, const Solution &sol, int i,
                                     const std::vector<Motion> &others, const ImproveOptions &opts) {
  const RobotSpec &r = inst.robots[static_cast<size_t>(i)];
  std::optional<Trajectory> best;
  for (int pass = 0; pass < kPasses && !opts.deadline.expired(); ++pass) {
    const Trajectory &cur = best ? *best : sol.result[static_cast<size_t>(i)];
    const double D = cur.duration();
    const int T = std::max(8, static_cast<int>(std::ceil(D / kMaxStepDuration - 1e-9)));
    if (D <= kMinGain || T > kMaxImproveSteps)
      break;
    OptimizeProblem op;
    op.env = &inst.env;
    op.query = queryOf(inst, i);
    op.steps = T;
    op.warmStates = sampleAtEqualTimes(*r.model, cur, T);
    op.warmDt = op.dtMax = std::min(D / T, kMaxStepDuration);
    op.dtMin = kMinStepShare * op.warmDt;
    op.beta = opts.effortWeight;
    op.deadline = opts.deadline;
    op.keepOuts = others;
    op.accuracyFallback = false; // such solves ran for seconds to a minute here, and none succeeded
    OptimizeResult res = optimizeTrajectory(op);
    if (logEnabled(LogLevel::Debug))
      logLine(LogLevel::Debug, "[improve]   robot " + std::to_string(i) + " pass " + std::to_string(pass) + ": " +
                                   std::to_string(T) + " steps, " + std::to_string(res.iterations) + " iterations, " +
                                   std::to_string(res.seconds) + " s, " + res.status);
    if (!res.success || res.traj.duration() > D - kMinGain)
      break;
    best = std::move(res.traj);
  }
  return best;
}

/// Priority raises tried after the rounds, each from the plan the last one left, kept or not.
constexpr int kRaiseAttempts = 6;

/// Every robot's guide path, for robots planned again: the planner's, or planned here on
/// first use with each robot's own seed (as planGuides), so that they do not depend on the
/// thread count.
class Guides {
public:
  Guides(const Instance &inst, const ImproveOptions &opts)
      : inst_(inst), opts_(opts), paths_(inst.robots.size()), planned_(inst.robots.size(), 0) {
    if (opts.guides.size() == inst.robots.size())
      for (size_t i = 0; i < paths_.size(); ++i) {
        paths_[i] = opts.guides[i];
        planned_[i] = 1;
      }
  }
  /// Robot i's guide path, planned now if it was not (safe in parallel for distinct i).
  const std::optional<GuidePath> &of(int i) {
    const auto u = static_cast<size_t>(i);
    if (!planned_[u]) {
      GuideOptions go;
      go.seed = opts_.seed * 7919u + static_cast<unsigned>(i);
      go.deadline = opts_.deadline.sub(kGuideBudget);
      paths_[u] = planGuide(inst_.env, queryOf(inst_, i), go);
      planned_[u] = 1;
    }
    return paths_[u];
  }
  const std::vector<std::optional<GuidePath>> &all(int threads) {
    parallelFor(static_cast<int>(paths_.size()), threads, [&](int i) { of(i); });
    return paths_;
  }

private:
  const Instance &inst_;
  const ImproveOptions &opts_;
  std::vector<std::optional<GuidePath>> paths_;
  std::vector<char> planned_;
};

/// The rounds (improve.hpp) on `sol` until they converge, opts.maxRounds or the deadline.
void runRounds(const Instance &inst, Solution &sol, const ImproveOptions &opts, Guides &guides, ImproveStats &st,
               const Stopwatch &clock) {
  const int n = static_cast<int>(inst.robots.size());
  const int threads = resolveThreads(opts.threads);
  for (int round = 0; round < opts.maxRounds && !opts.deadline.expired(); ++round) {
    ++st.rounds;
    const double before = sol.cost;
    // Waits first: exact and cheap, and what they leave is what the optimiser starts from.
    const WaitStats ws = cutWaits(inst, sol, 4, opts.deadline);
    st.waitsCut += ws.cut;
    // Every robot against the same plan, so that the candidates do not depend on scheduling.
    std::vector<std::optional<Trajectory>> cand(static_cast<size_t>(n));
    std::vector<char> replanned(static_cast<size_t>(n), 0);
    parallelFor(n, threads, [&](int i) {
      if (opts.deadline.expired())
        return; // no new work once the time is up
      const auto u = static_cast<size_t>(i);
      const Stopwatch watch;
      const std::vector<Motion> others = othersOf(inst, sol, i);
      cand[u] = reoptimize(inst, sol, i, others, opts);
      const double reoptimized = watch.seconds();
      const RobotSpec &r = inst.robots[u];
      const std::optional<GuidePath> &guide = guides.of(i);
      const double D = (cand[u] ? *cand[u] : sol.result[u]).duration();
      if (guide && !opts.deadline.expired() && D > kReplanRatio * guide->length / r.model->maxSpeed())
        if (auto t = replanRobot(inst, i, *guide, others, opts.effortWeight, opts.deadline);
            t && t->duration() < D - kMinGain) {
          cand[u] = std::move(t);
          replanned[u] = 1;
        }
      if (logEnabled(LogLevel::Debug))
        logLine(LogLevel::Debug, "[improve]   robot " + std::to_string(i) + ": re-optimised in " +
                                     std::to_string(reoptimized) + " s, planned again in " +
                                     std::to_string(watch.seconds() - reoptimized) + " s, " +
                                     (cand[u] ? std::to_string(cand[u]->duration()) : "no candidate") + " against " +
                                     std::to_string(sol.result[u].duration()));
    });
    st.attempts += n;
    int accepted = 0;
    // Each acceptance checks robot i against the n - 1 others (O(n) pair checks, n of them):
    // once the deadline has passed the remaining candidates are dropped, not checked.
    for (int i = 0; i < n && !opts.deadline.expired(); ++i) {
      if (!cand[static_cast<size_t>(i)])
        continue;
      Solution trial = sol;
      trial.result[static_cast<size_t>(i)] = std::move(*cand[static_cast<size_t>(i)]);
      trial.updateCost();
      // Candidates were planned around the others' previous trajectories: the checker decides
      // (on what involves robot i; the rest of the plan is unchanged and valid).
      if (trial.cost < sol.cost && checkRobotInSolution(inst, trial, i).valid()) {
        sol = std::move(trial);
        ++accepted;
        st.replanned += replanned[static_cast<size_t>(i)];
      }
    }
    st.accepted += accepted;
    if (logEnabled(LogLevel::Info))
      logLine(LogLevel::Info, "[improve] round " + std::to_string(st.rounds) + ": " + std::to_string(ws.cut) +
                                  " waits cut, " + std::to_string(accepted) + " of " + std::to_string(n) +
                                  " robots shorter, cost " + std::to_string(sol.cost));
    st.costOverTime.push_back({opts.clockOffset + clock.seconds(), sol.cost});
    if ((accepted == 0 && ws.cut == 0) || before - sol.cost < kMinRoundGain * sol.cost)
      break;
  }
}

} // namespace

ImproveStats improveSolution(const Instance &inst, Solution &sol, const ImproveOptions &opts) {
  const Stopwatch clock;
  ImproveStats st;
  sol.updateCost();
  st.costOverTime.push_back({opts.clockOffset, sol.cost});
  Guides guides(inst, opts);
  runRounds(inst, sol, opts, guides, st, clock);
  // The robot that sets the makespan, held by others the rounds cannot move, planned first
  // (raise.hpp), then the rounds again on that plan; kept when the makespan falls and the
  // cost does not rise. A raise not kept still goes on: the next one starts from it, so
  // that a robot it made the slowest is raised in turn (measured on the cluttered cross 16:
  // the raise that lowered the makespan was the second or the sixth).
  Solution cur = sol;
  for (int a = 0; a < kRaiseAttempts && opts.maxRounds > 0 && !opts.deadline.expired(); ++a) {
    ++st.raiseAttempts;
    const int s = makespanRobot(cur);
    std::optional<RaisedPlan> raised =
        raisePriority(inst, cur, s, guides.all(opts.threads), opts.effortWeight, opts.deadline);
    if (!raised)
      break;
    Solution trial = std::move(raised->solution);
    ImproveStats sub;
    runRounds(inst, trial, opts, guides, sub, clock);
    const bool kept = trial.makespan < sol.makespan - kMinGain && trial.cost <= sol.cost;
    if (logEnabled(LogLevel::Info))
      logLine(LogLevel::Info,
              "[improve] robot " + std::to_string(s) + " raised over " + std::to_string(raised->replannedAfter.size()) +
                  ": makespan " + std::to_string(cur.makespan) + " -> " + std::to_string(trial.makespan) + ", cost " +
                  std::to_string(cur.cost) + " -> " + std::to_string(trial.cost) + (kept ? ", kept" : ", not kept"));
    st.rounds += sub.rounds; // work done, kept or not
    st.attempts += sub.attempts;
    cur = trial;
    if (!kept)
      continue;
    sol = std::move(trial);
    ++st.raised;
    st.accepted += sub.accepted;
    st.replanned += sub.replanned;
    st.waitsCut += sub.waitsCut;
    st.costOverTime.push_back({opts.clockOffset + clock.seconds(), sol.cost});
  }
  return st;
}

PlanResult planAndImprove(Planner &planner, const Instance &inst, const PlanOptions &opts) {
  const Stopwatch clock;
  PlanResult res = planner.solve(inst, opts);
  if (!res.solution.solved || opts.improveRounds <= 0)
    return res;
  const double first = clock.seconds();
  // A planner that improves on its own (K-ARC's step 8) has recorded its first solution.
  if (!res.stats.contains("first_solution_time")) {
    res.stats["first_solution_time"] = res.stats["runtime"]; // the benchmark harness's key (docs/bench.md)
    res.stats["first_solution"] = {
        {"runtime", res.stats["runtime"]}, {"cost", res.solution.cost}, {"makespan", res.solution.makespan}};
  }
  ImproveOptions io;
  io.effortWeight = opts.effortWeight;
  io.maxRounds = opts.improveRounds;
  io.seed = opts.seed;
  io.threads = opts.threads;
  io.deadline = Deadline(opts.timeLimit - 0.25 - first, opts.cancel);
  io.clockOffset = first;
  io.guides = res.guides;
  const ImproveStats st = improveSolution(inst, res.solution, io);
  if (!res.stats.contains("cost_over_time"))
    res.stats["cost_over_time"] = nlohmann::json::array();
  auto &curve = res.stats["cost_over_time"];
  for (const auto &[t, c] : st.costOverTime)
    if (curve.empty() || c < curve.back()["cost"].get<double>()) // a point where the cost fell
      curve.push_back({{"t", t}, {"cost", c}});
  res.stats["improve"] = {{"rounds", st.rounds},      {"attempts", st.attempts},
                          {"accepted", st.accepted},  {"replanned", st.replanned},
                          {"waits_cut", st.waitsCut}, {"raise_attempts", st.raiseAttempts},
                          {"raised", st.raised},      {"runtime", clock.seconds() - first}};
  finalizeResult(inst, planner.name(), clock.seconds(), res);
  return res;
}

} // namespace karc
