// K-ARC: Algorithm 1 (Sec. IV-A) of M. Qin, I. Solis, J. Motes, M. Morales and N. M. Amato,
// "K-ARC: Adaptive Robot Coordination for Multi-Robot Kinodynamic Planning": guide paths
// cut into segments (segments.hpp), then segment by segment every robot on its own
// (run.hpp, planSingle), the first conflict of the segment solved as a subproblem
// (Algorithm 2, subproblem.hpp) until the segment is conflict-free.
//
// Timing (left open by the paper): segments are solved in synchronous *windows*
// (window.hpp, timing.hpp). All robots start a window at the same instant t0 from the
// states they reached; the window ends when its slowest robot reaches its sub-goal region,
// and robots that arrive earlier hold still or are re-timed to the window. This keeps every
// window valid in continuous time on its own, so that conflict search and subproblems only
// ever look at one window [t0, t0 + D], and the concatenation of windows is valid as a
// whole. docs/karc.md describes the whole as built.
#include "karc/planner/karc/karc.hpp"

#include "karc/check/checker.hpp"
#include "karc/check/footprint_check.hpp"
#include "karc/engine/guide/coordinated.hpp"
#include "karc/engine/guide/guide.hpp"
#include "karc/engine/optimize/trajectory_nlp.hpp"
#include "karc/planner/improve/replan.hpp"
#include "karc/planner/improve/waits.hpp"
#include "karc/planner/karc/run.hpp"
#include "karc/planner/karc/subproblem.hpp"
#include "karc/planner/karc/timing.hpp"
#include "karc/util/parallel.hpp"

#include <algorithm>
#include <cmath>

namespace karc {

namespace {

/// Alg. 1 lines 2-10: guide paths and their segmentation.
bool segmentGuides(KarcRun &run) {
  const Stopwatch sw;
  // One budget for the guide paths and, with --guides coordinated, their coordination.
  const Deadline guideDeadline = run.params.budget.guides(run.deadline, run.opts.timeLimit);
  auto paths = karc::planGuides(run.inst, run.opts.seed, guideDeadline, run.threads);
  std::vector<GuidePath> guides;
  double maxLen = 0;
  for (int i = 0; i < run.n; ++i) {
    if (!paths[static_cast<size_t>(i)]) {
      run.log("no guide path for robot " + std::to_string(i));
      run.stats.failure = "no guide path for robot " + std::to_string(i);
      return false;
    }
    guides.push_back(std::move(*paths[static_cast<size_t>(i)]));
  }
  if (run.opts.guides == "coordinated") {
    run.stats.guidesCoordinated = coordinateGuides(run.inst, guides, guideDeadline);
    run.log("guides coordinated: " + std::to_string(run.stats.guidesCoordinated) + " re-timed among the others");
  }
  run.stats.phases["guide"] += sw.seconds();
  for (const GuidePath &g : guides)
    maxLen = std::max(maxLen, g.length);
  int m = segmentCount(maxLen, run.opts.segments, run.params);
  if (const int fit = segmentsThatFit(run.inst, guides); fit > m) {
    run.log("segments raised from " + std::to_string(m) + " to " + std::to_string(fit) +
            " so that every window fits one optimisation");
    m = fit;
  }
  run.segments.emplace(run.inst, std::move(guides), m, run.params,
                       run.opts.segmentBy == "time" ? SegmentBy::Time : SegmentBy::Count);
  run.stats.segments = m;
  run.stats.subgoalsMoved = run.segments->subgoalsMoved();
  const std::string line = "guides: " + std::to_string(run.n) + " robots, m = " + std::to_string(m) + " segments";
  run.log(line);
  reportProgress(run.opts, run.clock.seconds(), "guides", 0.0, line);
  return true;
}

/// Alg. 1 lines 13-17: every robot on its own, in parallel.
bool planWindow(KarcRun &run, Window &w) {
  const Stopwatch sw;
  w.traj.assign(static_cast<size_t>(run.n), Trajectory{});
  std::vector<int> failed(static_cast<size_t>(run.n), 0);
  parallelFor(run.n, run.threads, [&](int i) {
    if (auto t = planSingle(run, i, w.t0, w.start[static_cast<size_t>(i)], w.s, w.e))
      w.traj[static_cast<size_t>(i)] = std::move(*t);
    else {
      w.traj[static_cast<size_t>(i)] = standing(w.start[static_cast<size_t>(i)]);
      failed[static_cast<size_t>(i)] = 1;
    }
  });
  run.stats.phases["optimize"] += sw.seconds();
  for (int i = 0; i < run.n; ++i)
    if (failed[static_cast<size_t>(i)]) {
      // No single-robot trajectory: solve it as a subproblem of its own.
      run.log("robot " + std::to_string(i) + " has no trajectory for segment " + std::to_string(w.e));
      if (!solveSubproblem(run, w, {i}, w.t0))
        return false;
    }
  return true;
}

/// The window's first conflict in [from, to] as the checker sees it: between discs the
/// closed form on the covering discs, otherwise the exact footprint test (boxes whose
/// covering discs overlap while the boxes stay apart are no conflict). Ties: lowest pair.
std::optional<Conflict> firstWindowConflict(const KarcRun &run, const Window &w, double from, double to) {
  const auto ms = w.motions(run.inst);
  std::vector<Footprint> shapes;
  bool discs = true;
  for (const auto &r : run.inst.robots) {
    shapes.push_back(r.shape());
    discs = discs && shapes.back().isDisc();
  }
  if (discs)
    return firstConflict(ms, from, to);
  std::vector<BodyMotion> bodies;
  for (size_t i = 0; i < w.traj.size(); ++i)
    bodies.push_back(bodyMotionOf(*run.inst.robots[i].model, shapes[i], w.traj[i], w.t0));
  std::optional<Conflict> first;
  for (size_t i = 0; i < bodies.size(); ++i)
    for (size_t j = i + 1; j < bodies.size(); ++j) {
      auto c = shapes[i].isDisc() && shapes[j].isDisc() ? firstConflict(ms[i], ms[j], from, to)
                                                        : firstContact(bodies[i], bodies[j], from, to);
      if (c && (!first || c->time < first->time)) {
        c->a = static_cast<int>(i);
        c->b = static_cast<int>(j);
        first = c;
      }
    }
  return first;
}

/// Alg. 1 lines 18-25 for one window: repeat until conflict-free.
bool resolveConflicts(KarcRun &run, Window &w) {
  if (const std::set<int> stuck = padWindow(run, w); !stuck.empty()) {
    run.log(std::to_string(stuck.size()) + " robots cannot be held to the window's end: solved as a subproblem");
    if (!solveSubproblem(run, w, stuck, w.t0))
      return false;
  }
  while (true) {
    if (run.deadline.expired()) {
      run.stats.failure = "time limit";
      return false;
    }
    const Stopwatch sw;
    const double to = run.segments->isLast(w.e) ? 1e300 : w.t0 + w.duration();
    const auto c = firstWindowConflict(run, w, w.t0, to);
    run.stats.phases["conflicts"] += sw.seconds();
    if (!c)
      return true;
    ++run.stats.conflicts;
    std::set<int> group = {c->a, c->b};
    // Merge robots whose earlier resolutions in this window involve these robots and
    // overlap this conflict in time (within mergeSpan of it).
    for (bool grew = true; grew;) {
      grew = false;
      for (const auto &g : w.groups)
        if (std::abs(g.time - c->time) <= run.params.mergeSpan &&
            std::any_of(g.robots.begin(), g.robots.end(), [&](int r) { return group.count(r); }))
          for (int r : g.robots)
            grew |= group.insert(r).second;
    }
    run.log("conflict robots " + std::to_string(c->a) + "," + std::to_string(c->b) +
            " at t=" + significant(c->time, 3) + ": subproblem of " + std::to_string(group.size()) + " robots");
    if (!solveSubproblem(run, w, group, c->time))
      return false;
  }
}

/// Alg. 1 lines 11-25: window after window until the last segment's.
bool construct(KarcRun &run) {
  Window w;
  for (const auto &r : run.inst.robots)
    w.start.push_back(r.start);
  while (true) {
    if (!planWindow(run, w) || !resolveConflicts(run, w))
      return false;
    const int nextS = w.e + 1;
    const double nextT = w.t0 + w.duration();
    std::vector<Vec> nextStart;
    for (const auto &t : w.traj)
      nextStart.push_back(t.states.back());
    const bool last = run.segments->isLast(w.e);
    // Appended piece by piece: GCC 12's -Wrestrict misreads `"-" + std::to_string(...)` (its bug 105329).
    std::string line = "segment " + std::to_string(w.s);
    if (w.e > w.s)
      line += "-" + std::to_string(w.e);
    line += ": t0 " + significant(w.t0, 3) + " s, duration " + significant(w.duration(), 3) + " s, " +
            std::to_string(w.groups.size()) + " subproblems";
    run.log(line);
    reportProgress(run.opts, run.clock.seconds(), "segment", double(w.e + 1) / run.segments->count(), line);
    run.done.push_back(std::move(w));
    if (last)
      return true;
    w = Window{};
    w.s = w.e = nextS;
    w.t0 = nextT;
    w.start = std::move(nextStart);
  }
}

/// The plan as construction left it (Alg. 1 done, waits cut), before step 8 improves it.
struct FirstSolution {
  double time;
  Solution solution;
};

/// The paper's metric is time to first solution: K-ARC has one at the end of construction,
/// when it is valid (checked here, after the run's clock stopped, unless step 8 kept nothing
/// and it is the final answer the checker has just accepted). Stats: `first_solution_time`,
/// `first_solution` and `cost_over_time` ([{t, cost}], docs/karc.md "Statistics").
void recordFirstSolution(const Instance &inst, const FirstSolution &first, const ReplanStats &replans,
                         PlanResult &res) {
  if (replans.accepted > 0 && !checkSolution(inst, first.solution).valid()) {
    logLine(LogLevel::Warn, "[karc] the plan before step 8 is not valid: its first solution is the final one");
    return;
  }
  res.stats["first_solution_time"] = first.time;
  res.stats["first_solution"] = {
      {"runtime", first.time}, {"cost", first.solution.cost}, {"makespan", first.solution.makespan}};
  res.stats["cost_over_time"] = nlohmann::json::array({{{"t", first.time}, {"cost", first.solution.cost}}});
  for (const auto &[t, c] : replans.costOverTime)
    res.stats["cost_over_time"].push_back({{"t", t}, {"cost", c}});
}

class KarcPlanner final : public Planner {
public:
  explicit KarcPlanner(const KarcParams &params) : params_(params) {}
  std::string name() const override { return "karc"; }

  PlanResult solve(const Instance &inst, const PlanOptions &opts) override {
    const detail::FactorisationCounts factorisedBefore = detail::factorisationCounts();
    KarcRun run(inst, opts, params_);
    if (logEnabled(LogLevel::Info)) {
      std::string line = "parameters:";
      for (const auto &[key, value] : params_.list())
        line += " " + key + "=" + value;
      run.log(line);
    }
    PlanResult res;
    res.solution.result.resize(static_cast<size_t>(run.n));
    const bool ok = segmentGuides(run) && construct(run);
    WaitStats waits;
    ReplanStats replans;
    std::optional<FirstSolution> first;
    if (ok) {
      for (int i = 0; i < run.n; ++i)
        for (const auto &w : run.done)
          res.solution.result[static_cast<size_t>(i)].append(w.traj[static_cast<size_t>(i)]);
      // The windows' waits at sub-goals, cut where the others allow (docs/karc.md, "Waits cut").
      const Stopwatch sw;
      waits = cutWaits(inst, res.solution, 4, run.deadline);
      run.stats.phases["timing"] += sw.seconds();
      res.solution.updateCost();
      first = FirstSolution{run.clock.seconds(), res.solution};
      if (opts.replanSlowest) {
        // What sets the makespan, planned again against the whole plan (docs/karc.md, step 8).
        const Stopwatch rw;
        ReplanOptions ro;
        ro.effortWeight = opts.effortWeight;
        ro.ratio = params_.replanRatio;
        ro.passes = params_.replanPasses;
        ro.batch = params_.replanBatch;
        ro.activeDistance = params_.replanActiveDistance;
        ro.threads = run.threads;
        ro.deadline = run.deadline;
        ro.clockOffset = run.clock.seconds();
        replans = replanSlowest(inst, res.solution, run.segments->guides(), ro);
        run.stats.phases["replan"] += rw.seconds();
        run.log("slowest robots planned again: " + std::to_string(replans.accepted) + " of " +
                std::to_string(replans.attempts) + " kept, " + significant(replans.saved, 3) + " s saved");
      }
    }
    res.solution.solved = ok;
    if (run.segments)
      res.guides = run.segments->guides(); // the improvement's too (planAndImprove)
    res.stats = run.stats.toJson();
    res.stats["waits_cut"] = waits.cut;
    res.stats["wait_saved"] = waits.saved;
    const detail::FactorisationCounts factorised = detail::factorisationCounts();
    res.stats["factorisations"] = {
        {"kkt", factorised.kkt - factorisedBefore.kkt},
        {"mumps", factorised.mumps - factorisedBefore.mumps},
        {"refusals", factorised.refusals - factorisedBefore.refusals},
        {"accuracy_requests", factorised.accuracyRequests - factorisedBefore.accuracyRequests}};
    res.stats["slowest_replanned"] = {{"attempts", replans.attempts},
                                      {"accepted", replans.accepted},
                                      {"skipped", replans.skipped},
                                      {"saved", replans.saved}};
    finalizeResult(inst, name(), run.clock.seconds(), res);
    if (res.solution.solved && first)
      recordFirstSolution(inst, *first, replans, res);
    if (!res.solution.solved)
      res.solution.result.clear();
    return res;
  }

private:
  const KarcParams params_;
};

} // namespace

std::unique_ptr<Planner> makeKarcPlanner(const KarcParams &params) { return std::make_unique<KarcPlanner>(params); }

} // namespace karc
