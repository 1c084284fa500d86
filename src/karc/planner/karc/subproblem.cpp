#include "karc/planner/karc/subproblem.hpp"

#include "karc/engine/guide/corridor.hpp"
#include "karc/planner/karc/timing.hpp"
#include "karc/util/parallel.hpp"

#include <algorithm>

namespace karc {

namespace {

/// The subproblem of `members` in window `w`: their queries and guides over the window,
/// the others' window motions as keep-outs.
Subproblem makeSubproblem(KarcRun &run, const Window &w, const std::vector<int> &members, double scale) {
  Subproblem sp;
  sp.env = &run.inst.env;
  sp.t0 = w.t0;
  sp.restAtEnd = !run.segments->isLast(w.e);
  sp.effortWeight = run.opts.effortWeight;
  const auto ms = w.motions(run.inst);
  for (int i = 0; i < run.n; ++i)
    if (std::find(members.begin(), members.end(), i) == members.end())
      sp.keepOuts.push_back(ms[static_cast<size_t>(i)]);
  for (int i : members) {
    const Vec &start = w.start[static_cast<size_t>(i)];
    sp.robots.push_back(run.segments->query(i, start, w.e));
    sp.guides.push_back(run.segments->warm(i, start, w.s, w.e));
  }
  sp.seed = run.opts.seed * run.params.subproblemSeedSalt + static_cast<unsigned>(run.stats.subproblems.load());
  sp.scale = scale;
  sp.threads = run.threads;
  sp.deadline = run.deadline;
  sp.log = [&run](const std::string &s) { run.log(s, LogLevel::Debug); };
  return sp;
}

/// Alg. 2 line 10: start at the previous segment's start, goal at the next segment's
/// sub-goal; with `whole`, at the first segment's start and the last one's goal at once.
/// Robots outside the group continue to the new sub-goals from where they are (those that
/// cannot join the group). Returns false when the window already spans the whole problem.
bool adapt(KarcRun &run, Window &w, std::set<int> &group, bool whole) {
  bool changed = false;
  while (!run.done.empty()) {
    Window prev = std::move(run.done.back());
    run.done.pop_back();
    for (int i = 0; i < run.n; ++i)
      prev.traj[static_cast<size_t>(i)].append(w.traj[static_cast<size_t>(i)]);
    prev.e = w.e;
    prev.groups.insert(prev.groups.end(), w.groups.begin(), w.groups.end());
    w = std::move(prev);
    changed = true;
    if (!whole)
      break;
  }
  while (!run.segments->isLast(w.e)) {
    ++w.e;
    std::vector<int> failed(static_cast<size_t>(run.n), 0);
    parallelFor(run.n, run.threads, [&](int i) {
      if (group.count(i))
        return;
      Trajectory &t = w.traj[static_cast<size_t>(i)];
      if (auto more = planSingle(run, i, w.t0 + t.duration(), t.states.back(), w.e, w.e))
        t.append(*more);
      else
        failed[static_cast<size_t>(i)] = 1;
    });
    for (int i = 0; i < run.n; ++i)
      if (failed[static_cast<size_t>(i)])
        group.insert(i);
    changed = true;
    if (!whole)
      break;
  }
  return changed;
}

/// ARC's growth of a subproblem by robots (ARC adjusts "the number of robots involved", the
/// K-ARC paper, Sec. I; karc's own in K-ARC, whose Alg. 2 only widens): once the window
/// spans the whole problem, the robots outside the group that a member's trajectory runs
/// into join it, earliest conflict first, up to maxGrownGroup robots. Returns how many joined.
int grow(KarcRun &run, const Window &w, std::set<int> &group) {
  const auto ms = w.motions(run.inst);
  const double to = run.segments->isLast(w.e) ? 1e300 : w.t0 + w.duration();
  std::vector<std::pair<double, int>> hits;
  for (int c = 0; c < run.n; ++c) {
    if (group.count(c))
      continue;
    double first = 1e300;
    for (int a : group)
      if (const auto k = firstConflict(ms[static_cast<size_t>(a)], ms[static_cast<size_t>(c)], w.t0, to))
        first = std::min(first, k->time);
    if (first < 1e300)
      hits.emplace_back(first, c);
  }
  std::sort(hits.begin(), hits.end());
  int joined = 0;
  for (const auto &[t, c] : hits) {
    if (group.size() >= static_cast<size_t>(run.params.maxGrownGroup))
      break;
    group.insert(c);
    ++joined;
  }
  return joined;
}

} // namespace

std::set<int> goalBlockers(const KarcRun &run, const Window &w, const std::set<int> &group, double extra) {
  std::set<int> out;
  for (int a : group) {
    const RobotQuery q = run.segments->query(a, w.start[static_cast<size_t>(a)], w.e);
    const Eigen::Vector3d g = q.model->position(q.goal);
    for (int c = 0; c < run.n; ++c) {
      if (group.count(c))
        continue;
      const RobotSpec &rc = run.inst.robots[static_cast<size_t>(c)];
      const Eigen::Vector3d pc = rc.model->position(w.traj[static_cast<size_t>(c)].states.back());
      if ((g - pc).norm() <
          passRadius(q.footprint, q.radius) + passRadius(rc.footprint, rc.radius) + extra - 0.5 * q.goalTolerance)
        out.insert(c);
    }
  }
  return out;
}

bool goalsClash(const KarcRun &run, const Window &w, const std::set<int> &group) {
  std::vector<Eigen::Vector3d> goal;
  std::vector<double> reach;
  for (int i : group) {
    const RobotQuery q = run.segments->query(i, w.start[static_cast<size_t>(i)], w.e);
    goal.push_back(q.model->position(q.goal));
    reach.push_back(passRadius(q.footprint, q.radius) - 0.5 * q.goalTolerance);
  }
  for (size_t a = 0; a < goal.size(); ++a)
    for (size_t b = a + 1; b < goal.size(); ++b)
      if ((goal[a] - goal[b]).norm() < reach[a] + reach[b])
        return true;
  return !goalBlockers(run, w, group, 0.0).empty();
}

bool solveSubproblem(KarcRun &run, Window &w, std::set<int> group, double time) {
  const Stopwatch sw;
  double scale = 1.0;
  int adaptations = 0;
  while (!run.deadline.expired()) {
    // Robots outside the group that stand in a member's goal region at the window end
    // join the group: re-planned with it, they can stop elsewhere in their own region
    // (the timed corridor's margin: its test).
    std::set<int> blockers;
    for (int grown = 0; grown < run.params.maxBlockerRounds; ++grown) {
      blockers = goalBlockers(run, w, group, kCorridorMargin);
      if (blockers.empty() || group.size() + blockers.size() > static_cast<size_t>(run.params.maxGroupWithBlockers))
        break;
      run.log("  robots standing in the group's goal regions join it: " + std::to_string(blockers.size()));
      group.insert(blockers.begin(), blockers.end());
    }
    const std::vector<int> members(group.begin(), group.end());
    const bool hopeless = goalsClash(run, w, group);
    bool blocked = false; // HierarchyResult::blocked
    if (hopeless) {
      run.log("  sub-goals of the subproblem overlap: adapting at once");
    } else {
      ++run.stats.subproblems;
      const Subproblem sp = makeSubproblem(run, w, members, scale);
      HierarchyResult r = solveWithHierarchy(run.levels, sp);
      blocked = r.blocked;
      run.stats.optimizations += r.optimizations;
      run.stats.timedWarmStarts += r.timedWarmStarts;
      for (size_t l = 0; l < r.budgetsReached.size(); ++l)
        run.stats.levelBudgetsReached[l] += r.budgetsReached[l];
      if (r.level >= 0 && run.levels[static_cast<size_t>(r.level)]->wanders() && run.opts.shortenRrt) {
        double saved = 0.0;
        int reached = 0;
        const int n = shortenMembers(sp, r.trajs, run.params.optimizeBudget, saved, reached);
        run.stats.optimizeBudgetsReached += reached;
        run.stats.shortened += n;
        if (n > 0)
          run.log("    " + std::to_string(n) + " of the RRT's trajectories shortened by " + significant(saved, 3) +
                  " s");
      }
      if (r.level >= 0) {
        for (size_t a = 0; a < members.size(); ++a)
          w.traj[static_cast<size_t>(members[a])] = std::move(r.trajs[a]);
        const std::set<int> stuck = padWindow(run, w);
        if (stuck.empty()) {
          w.groups.push_back({group, time});
          run.stats.solved(r.level, adaptations);
          run.stats.phases["subproblems"] += sw.seconds();
          run.log("  solved by " + run.levels[static_cast<size_t>(r.level)]->name() + " after " +
                  std::to_string(adaptations) + " adaptations (" + significant(sw.seconds(), 3) + " s)");
          return true;
        }
        // A robot the window's end cannot hold (its re-timing failed) is re-planned with
        // the group over a wider window rather than ending the run.
        group.insert(stuck.begin(), stuck.end());
        run.log("    solved by " + run.levels[static_cast<size_t>(r.level)]->name() + ", but " +
                std::to_string(stuck.size()) + " robots cannot be held to the window's end: adapting with them");
      } else if (r.blocked)
        run.log("    blocked through the whole workspace: adapting to the whole problem");
      else if (r.hopeless)
        run.log("    a goal region stays occupied: adapting at once");
    }
    // Alg. 2 line 10: widen the subproblem (to the whole problem at once where the
    // members are blocked through the whole workspace: in a maze of 1 m corridors their
    // sub-goals lie where others must pass); when it spans the whole problem, grow it by
    // the robots its members run into, else retry with larger budgets until the time limit.
    if (!adapt(run, w, group, blocked)) {
      if (const int joined = grow(run, w, group); joined > 0)
        run.log("  robots the group runs into join it: " + std::to_string(joined));
      else
        scale *= run.params.scaleGrowth;
    }
    ++adaptations;
    ++run.stats.adaptations;
    run.log("  adapted to segments " + std::to_string(w.s) + "-" + std::to_string(w.e) + ", " +
            std::to_string(group.size()) + " robots, budget x" + significant(scale, 3));
  }
  run.stats.phases["subproblems"] += sw.seconds();
  run.stats.failure = "time limit";
  return false;
}

} // namespace karc
