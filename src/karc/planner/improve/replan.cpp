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
                                      const std::vector<Motion> &others, double beta, const Deadline &deadline,
                                      std::string *why) {
  PrioritizedResult r = optimizeOne(inst.env, queryOf(inst, i), guide.states, others, 0.0, beta, false, deadline);
  if (!r.success) {
    if (why != nullptr)
      *why = std::move(r.status);
    return std::nullopt;
  }
  return std::move(r.trajs.front());
}

std::vector<Motion> othersOf(const Instance &inst, const Solution &sol, int i) {
  std::vector<Motion> others;
  for (size_t j = 0; j < inst.robots.size(); ++j)
    if (static_cast<int>(j) != i)
      others.push_back(motionOf(inst.robots[j], sol.result[j]));
  return others;
}

namespace {

/// How a robot's last planning went, for deciding whether another can find more.
struct LastPlanned {
  size_t changes = 0;           ///< plan changes (acceptances) there had been before it
  std::optional<Motion> result; ///< what it planned (kept or not); none when it found nothing
};

/// An accepted change: robot `robot`'s trajectory before it was replaced.
struct Change {
  size_t robot = 0;
  Motion before;
};

/// Whether planning robot i again can find something its last planning could not: the plan
/// has changed since, and a robot that changed passed within `near` of what i planned then
/// (one of its active keep-outs; a planning that found nothing counts every change).
bool worthAnother(const std::optional<LastPlanned> &last, const std::vector<Change> &changes, size_t i, double near) {
  if (!last)
    return true;
  for (size_t c = last->changes; c < changes.size(); ++c)
    if (changes[c].robot != i &&
        (!last->result || firstConflict(*last->result, changes[c].before, -1e300, 1e300, -near)))
      return true;
  return false;
}

} // namespace

ReplanStats replanSlowest(const Instance &inst, Solution &sol, const std::vector<GuidePath> &guides,
                          const ReplanOptions &opts) {
  ReplanStats st;
  const Stopwatch clock;
  const size_t n = inst.robots.size();
  const int threads = resolveThreads(opts.threads);
  const auto batch = static_cast<size_t>(std::max(1, opts.batch));
  sol.updateCost();
  std::vector<std::optional<LastPlanned>> last(n);
  std::vector<Change> changes;
  const auto planned = [&](size_t i, size_t before, const std::optional<Trajectory> &t) {
    last[i] = LastPlanned{before, t ? std::optional<Motion>(motionOf(inst.robots[i], *t)) : std::nullopt};
  };
  for (int pass = 0; pass < opts.passes && !opts.deadline.expired(); ++pass) {
    std::vector<size_t> slow;
    for (size_t i = 0; i < n; ++i)
      if (sol.result[i].duration() > opts.ratio * guides[i].length / inst.robots[i].model->maxSpeed()) {
        if (worthAnother(last[i], changes, i, opts.activeDistance))
          slow.push_back(i);
        else
          ++st.skipped;
      }
    // Largest excess first; ties by index, so that the order depends on the plan alone.
    std::vector<double> ex(n);
    for (size_t i : slow)
      ex[i] = excess(inst, sol, guides, i);
    std::stable_sort(slow.begin(), slow.end(), [&](size_t a, size_t b) { return ex[a] > ex[b]; });
    int accepted = 0;
    for (size_t b = 0; b < slow.size() && !opts.deadline.expired(); b += batch) {
      const size_t nb = std::min(batch, slow.size() - b);
      const size_t batchStart = changes.size();
      const int acceptedBefore = accepted;
      std::vector<std::optional<Trajectory>> cand(nb);
      parallelFor(static_cast<int>(nb), threads, [&](int k) {
        const int i = static_cast<int>(slow[b + static_cast<size_t>(k)]);
        cand[static_cast<size_t>(k)] = replanRobot(inst, i, guides[static_cast<size_t>(i)], othersOf(inst, sol, i),
                                                   opts.effortWeight, opts.deadline);
      });
      st.attempts += static_cast<int>(nb);
      // Kept when shorter and the checker accepts the plan with it.
      enum class Verdict { Kept, NotShorter, Refused };
      const auto keep = [&](size_t i, const Trajectory &t) {
        if (t.duration() > sol.result[i].duration() - kMinGain)
          return Verdict::NotShorter;
        Solution trial = sol;
        trial.result[i] = t;
        trial.updateCost();
        if (!checkRobotInSolution(inst, trial, static_cast<int>(i)).valid())
          return Verdict::Refused;
        st.saved += sol.cost - trial.cost;
        changes.push_back({i, motionOf(inst.robots[i], sol.result[i])});
        sol = std::move(trial);
        return Verdict::Kept;
      };
      for (size_t k = 0; k < nb; ++k) {
        const size_t i = slow[b + k];
        planned(i, batchStart, cand[k]);
        Verdict v = cand[k] ? keep(i, *cand[k]) : Verdict::NotShorter;
        // Planned around trajectories that have changed since: planned again against the
        // plan it must fit when the checker refused it or a change touched what it planned
        // (robots of one crossing would otherwise reject each other pass after pass).
        if (v != Verdict::Kept && changes.size() > batchStart && !opts.deadline.expired() &&
            (v == Verdict::Refused || worthAnother(last[i], changes, i, opts.activeDistance))) {
          ++st.attempts;
          const size_t before = changes.size();
          std::optional<Trajectory> t =
              replanRobot(inst, static_cast<int>(i), guides[i], othersOf(inst, sol, static_cast<int>(i)),
                          opts.effortWeight, opts.deadline);
          planned(i, before, t);
          if (t)
            v = keep(i, *t);
        }
        accepted += v == Verdict::Kept;
      }
      if (accepted > acceptedBefore)
        st.costOverTime.emplace_back(opts.clockOffset + clock.seconds(), sol.cost);
    }
    st.accepted += accepted;
    if (accepted == 0)
      break;
  }
  return st;
}

} // namespace karc
