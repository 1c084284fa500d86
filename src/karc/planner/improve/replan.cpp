#include "karc/planner/improve/replan.hpp"

#include "karc/check/checker.hpp"
#include "karc/core/query.hpp"
#include "karc/engine/optimize/prioritized.hpp"
#include "karc/util/parallel.hpp"

#include <algorithm>

namespace karc {

namespace {

/// A new trajectory must save at least this much time (s) to be kept.
constexpr double kMinGain = 1e-3;

/// Robot i's duration beyond its guide at top speed (s).
double excess(const Instance &inst, const Solution &sol, const std::vector<GuidePath> &guides, size_t i) {
  return sol.result[i].duration() - guides[i].length / inst.robots[i].model->maxSpeed();
}

} // namespace

std::optional<Trajectory> replanRobot(const Instance &inst, int i, const GuidePath &guide,
                                      const std::vector<Motion> &others, double beta, const Deadline &deadline) {
  return optimizeOneAmong(inst.env, queryOf(inst, i), guide.states, others, 0.0, beta, false, deadline);
}

std::vector<Motion> othersOf(const Instance &inst, const Solution &sol, int i) {
  std::vector<Motion> others;
  for (size_t j = 0; j < inst.robots.size(); ++j)
    if (static_cast<int>(j) != i)
      others.push_back(motionOf(*inst.robots[j].model, inst.robots[j].footprint, sol.result[j], inst.robots[j].radius));
  return others;
}

ReplanStats replanSlowest(const Instance &inst, Solution &sol, const std::vector<GuidePath> &guides,
                          const ReplanOptions &opts) {
  ReplanStats st;
  const size_t n = inst.robots.size();
  const int threads = resolveThreads(opts.threads);
  const auto batch = static_cast<size_t>(std::max(1, opts.batch));
  sol.updateCost();
  for (int pass = 0; pass < opts.passes && !opts.deadline.expired(); ++pass) {
    std::vector<size_t> slow;
    for (size_t i = 0; i < n; ++i)
      if (sol.result[i].duration() > opts.ratio * guides[i].length / inst.robots[i].model->maxSpeed())
        slow.push_back(i);
    // Largest excess first; ties by index, so that the order depends on the plan alone.
    std::vector<double> ex(n);
    for (size_t i : slow)
      ex[i] = excess(inst, sol, guides, i);
    std::stable_sort(slow.begin(), slow.end(), [&](size_t a, size_t b) { return ex[a] > ex[b]; });
    int accepted = 0;
    for (size_t b = 0; b < slow.size() && !opts.deadline.expired(); b += batch) {
      const size_t nb = std::min(batch, slow.size() - b);
      std::vector<std::optional<Trajectory>> cand(nb);
      parallelFor(static_cast<int>(nb), threads, [&](int k) {
        const int i = static_cast<int>(slow[b + static_cast<size_t>(k)]);
        cand[static_cast<size_t>(k)] = replanRobot(inst, i, guides[static_cast<size_t>(i)], othersOf(inst, sol, i),
                                                   opts.effortWeight, opts.deadline);
      });
      st.attempts += static_cast<int>(nb);
      // Kept when shorter and the checker accepts the plan with it.
      const auto keep = [&](size_t i, Trajectory &t) {
        if (t.duration() > sol.result[i].duration() - kMinGain)
          return false;
        Solution trial = sol;
        trial.result[i] = std::move(t);
        trial.updateCost();
        if (!checkRobotInSolution(inst, trial, static_cast<int>(i)).valid())
          return false;
        st.saved += sol.cost - trial.cost;
        sol = std::move(trial);
        return true;
      };
      bool changed = false; // since the batch was planned
      for (size_t k = 0; k < nb; ++k) {
        const size_t i = slow[b + k];
        bool kept = cand[k] && keep(i, *cand[k]);
        if (!kept && changed && !opts.deadline.expired()) {
          // Planned around trajectories that have changed since: planned again against the
          // plan it must fit (robots of one crossing would otherwise reject each other pass
          // after pass).
          ++st.attempts;
          if (auto t = replanRobot(inst, static_cast<int>(i), guides[i], othersOf(inst, sol, static_cast<int>(i)),
                                   opts.effortWeight, opts.deadline))
            kept = keep(i, *t);
        }
        accepted += kept;
        changed = changed || kept;
      }
    }
    st.accepted += accepted;
    if (accepted == 0)
      break;
  }
  return st;
}

} // namespace karc
