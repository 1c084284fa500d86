#include "karc/planner/improve/improve.hpp"

#include "karc/check/checker.hpp"
#include "karc/engine/guide/guide.hpp"
#include "karc/engine/optimize/optimizer.hpp"
#include "karc/engine/optimize/prioritized.hpp"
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
    OptimizeResult res = optimizeTrajectory(op);
    if (!res.success || res.traj.duration() > D - kMinGain)
      break;
    best = std::move(res.traj);
  }
  return best;
}

} // namespace

ImproveStats improveSolution(const Instance &inst, Solution &sol, const ImproveOptions &opts) {
  const Stopwatch clock;
  const int n = static_cast<int>(inst.robots.size());
  ImproveStats st;
  sol.updateCost();
  st.costOverTime.push_back({opts.clockOffset, sol.cost});
  const int threads = resolveThreads(opts.threads);
  // Guide paths, for robots planned again (replan): the planner's, or planned here with each
  // robot's own seed (as planGuides), so that they do not depend on the thread count.
  std::vector<std::optional<GuidePath>> guides(static_cast<size_t>(n));
  std::vector<char> guided(static_cast<size_t>(n), 0);
  if (opts.guides.size() == static_cast<size_t>(n))
    for (size_t i = 0; i < opts.guides.size(); ++i) {
      guides[i] = opts.guides[i];
      guided[i] = 1;
    }
  while (st.rounds < opts.maxRounds && !opts.deadline.expired()) {
    ++st.rounds;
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
      const std::vector<Motion> others = othersOf(inst, sol, i);
      cand[u] = reoptimize(inst, sol, i, others, opts);
      const RobotSpec &r = inst.robots[u];
      if (!guided[u]) {
        GuideOptions go;
        go.seed = opts.seed * 7919u + static_cast<unsigned>(i);
        go.deadline = opts.deadline.sub(kGuideBudget);
        guides[u] = planGuide(inst.env, queryOf(inst, i), go);
        guided[u] = 1;
      }
      const double D = (cand[u] ? *cand[u] : sol.result[u]).duration();
      if (!guides[u] || opts.deadline.expired() || D <= kReplanRatio * guides[u]->length / r.model->maxSpeed())
        return;
      if (auto t = replanRobot(inst, i, *guides[u], others, opts.effortWeight, opts.deadline);
          t && t->duration() < D - kMinGain) {
        cand[u] = std::move(t);
        replanned[u] = 1;
      }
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
    if ((accepted == 0 && ws.cut == 0) ||
        st.costOverTime[st.costOverTime.size() - 2].second - sol.cost < kMinRoundGain * sol.cost)
      break;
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
                          {"waits_cut", st.waitsCut}, {"runtime", clock.seconds() - first}};
  finalizeResult(inst, planner.name(), clock.seconds(), res);
  return res;
}

} // namespace karc
