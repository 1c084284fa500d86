// K-ARC: Kinodynamic Adaptive Robot Coordination.
// Implements the K-ARC paper's Algorithm 1 (segment-by-segment construction) and
// Algorithm 2 (SolveSubProblem with a solver hierarchy and subproblem adaptation).
//
// Timing (left open by the paper): segments are solved in synchronous *windows*. All
// robots start a window at the same instant t0 from the states they reached; the window
// ends when its slowest robot reaches its sub-goal region. A robot that arrives earlier
// holds still for the rest of the window when its model can (Model::holdControl, e.g.
// any unicycle1 state, or a second-order state at rest); otherwise its window trajectory
// is re-optimised with the window's duration fixed (dt = D/T). This keeps every window
// valid in continuous time on its own, so that conflict search and subproblems only ever
// look at one window [t0, t0 + D], and the concatenation of windows is valid as a whole.
// Adapting a subproblem (Alg. 2 line 10) merges the window with the previous one (start
// at the previous segment's start) and with the next segment (goal at its sub-goal).
#include "karc/planner/karc/karc.hpp"

#include "karc/core/query.hpp"
#include "karc/engine/guide/corridor.hpp"
#include "karc/engine/guide/guide.hpp"
#include "karc/engine/kinorrt/kinorrt.hpp"
#include "karc/engine/optimize/optimizer.hpp"
#include "karc/engine/optimize/prioritized.hpp"
#include "karc/util/deadline.hpp"
#include "karc/util/log.hpp"
#include "karc/util/parallel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <optional>
#include <set>

namespace karc {

namespace {

/// Target length of one path segment when --segments is not given (see docs/karc.md).
constexpr double kSegmentLength = 3.5;
/// Upper bound of the sub-goal tolerance (m, state distance).
constexpr double kMaxLocalTolerance = 0.3;
/// Priority orders tried per batch; fixed so that the answer does not depend on --threads.
constexpr int kOrderBatch = 4;
constexpr int kMaxOrders = 8;
/// A subproblem takes in robots standing in its goal regions up to this size, in at most
/// this many rounds (each newcomer's own goal region may be blocked in turn).
constexpr size_t kMaxGroupWithBlockers = 8;
constexpr int kMaxBlockerRounds = 3;
/// Earlier resolutions merge into a new conflict's group when their conflicts are at most
/// this far apart in time (s): the same encounter, re-opened (docs/karc.md).
constexpr double kMergeSpan = 5.0;

Trajectory standing(const Vec &x) {
  Trajectory t;
  t.states.push_back(x);
  return t;
}

/// One synchronous window: segments s..e (0-based, inclusive), every robot from
/// start[i] at time t0.
struct Window {
  int s = 0, e = 0;
  double t0 = 0.0;
  std::vector<Vec> start;
  std::vector<Trajectory> traj;
  /// Robots whose conflict at `time` was resolved together.
  struct Resolution {
    std::set<int> robots;
    double time;
  };
  std::vector<Resolution> groups;
  double duration() const {
    double d = 0;
    for (const auto &t : traj)
      d = std::max(d, t.duration());
    return d;
  }
};

class Run {
public:
  Run(const Instance &inst, const PlanOptions &opts)
      : inst_(inst), opts_(opts), deadline_(std::max(0.05, opts.timeLimit - 0.25)),
        threads_(resolveThreads(opts.threads)), n_(static_cast<int>(inst.robots.size())) {
    // A sub-goal region loose enough for the optimiser, tight enough that robots holding
    // at the sub-goals of one segment stay apart (docs/karc.md).
    localTol_ = std::min(1.5 * inst.goalTolerance, kMaxLocalTolerance);
  }

  PlanResult go() {
    PlanResult res;
    res.solution.result.resize(static_cast<size_t>(n_));
    bool ok = planGuides() && construct();
    if (ok)
      for (int i = 0; i < n_; ++i)
        for (const auto &w : done_)
          res.solution.result[static_cast<size_t>(i)].append(w.traj[static_cast<size_t>(i)]);
    res.solution.solved = ok;
    res.stats = stats();
    finalizeResult(inst_, "karc", clock_.seconds(), res);
    if (!res.solution.solved)
      res.solution.result.clear();
    return res;
  }

private:
  // --- Alg. 1 lines 2-10: guide paths and their segmentation --------------------------
  bool planGuides() {
    const Stopwatch sw;
    auto paths = karc::planGuides(inst_, opts_.seed, deadline_.sub(std::max(2.0, 0.2 * opts_.timeLimit)), threads_);
    phase_["guide"] += sw.seconds();
    guides_.clear();
    for (int i = 0; i < n_; ++i) {
      if (!paths[static_cast<size_t>(i)]) {
        log("no guide path for robot " + std::to_string(i));
        failure_ = "no guide path for robot " + std::to_string(i);
        return false;
      }
      guides_.push_back(std::move(*paths[static_cast<size_t>(i)]));
    }
    double maxLen = 0;
    for (const auto &g : guides_)
      maxLen = std::max(maxLen, g.length);
    m_ =
        opts_.segments > 0 ? opts_.segments : std::clamp(static_cast<int>(std::lround(maxLen / kSegmentLength)), 1, 32);
    // Sub-goal j of robot i is the guide state at arc length j L_i / m.
    sub_.assign(static_cast<size_t>(n_), std::vector<size_t>(static_cast<size_t>(m_) + 1, 0));
    for (int i = 0; i < n_; ++i) {
      const auto pos = guides_[static_cast<size_t>(i)].positions();
      std::vector<double> arc(pos.size(), 0.0);
      for (size_t k = 1; k < pos.size(); ++k)
        arc[k] = arc[k - 1] + (pos[k] - pos[k - 1]).norm();
      auto &idx = sub_[static_cast<size_t>(i)];
      for (int j = 1; j < m_; ++j) {
        const double target = arc.back() * j / m_;
        idx[static_cast<size_t>(j)] =
            static_cast<size_t>(std::lower_bound(arc.begin(), arc.end(), target) - arc.begin());
        idx[static_cast<size_t>(j)] = std::max(idx[static_cast<size_t>(j)], idx[static_cast<size_t>(j) - 1]);
      }
      idx[static_cast<size_t>(m_)] = pos.size() - 1;
    }
    separateSubgoals();
    log("guides: " + std::to_string(n_) + " robots, m = " + std::to_string(m_) + " segments");
    return true;
  }

  /// Robots hold their sub-goal states at the end of a window, so the sub-goals of one
  /// segment must be apart like starts and goals are, and a robot holding at its sub-goal
  /// must not stand on the path another robot has to take in the same segment (in a
  /// crossing that would lock the robots in for the rest of the window). Equal-length cuts
  /// often do both (two robots swapping on a lane meet in the middle; lanes of a crossing
  /// pass next to each other's cuts): slide a clashing sub-goal along its guide, nearest
  /// free state first, within the neighbouring sub-goals.
  void separateSubgoals() {
    const auto cuts = sub_; // equal-length cuts: the segment pieces others must travel
    std::vector<std::vector<Eigen::Vector3d>> pos;
    for (const auto &g : guides_)
      pos.push_back(g.positions());
    int moved = 0;
    for (int j = 1; j < m_; ++j) {
      std::vector<Eigen::Vector3d> placed;
      std::vector<double> radii;
      for (int i = 0; i < n_; ++i) {
        auto &idx = sub_[static_cast<size_t>(i)];
        const double r = inst_.robots[static_cast<size_t>(i)].radius;
        const auto &pi = pos[static_cast<size_t>(i)];
        // strict: also off the others' pieces of guide; else apart from the sub-goals only.
        const auto free = [&](size_t k, bool strict) {
          const Eigen::Vector3d &p = pi[k];
          for (size_t a = 0; a < placed.size(); ++a)
            if ((p - placed[a]).norm() < r + radii[a] + 0.1)
              return false;
          for (int o = 0; o < n_ && strict; ++o) {
            if (o == i)
              continue;
            const double need = r + inst_.robots[static_cast<size_t>(o)].radius + localTol_ + 0.05;
            const auto &po = pos[static_cast<size_t>(o)];
            const auto &co = cuts[static_cast<size_t>(o)];
            for (size_t q = co[static_cast<size_t>(j) - 1]; q <= co[static_cast<size_t>(j)]; ++q)
              if ((p - po[q]).squaredNorm() < need * need)
                return false;
          }
          return true;
        };
        const size_t lo = idx[static_cast<size_t>(j) - 1], hi = idx[static_cast<size_t>(j) + 1];
        const size_t cut = idx[static_cast<size_t>(j)];
        size_t best = cut;
        for (const bool strict : {true, false}) {
          if (free(cut, strict))
            break;
          bool found = false;
          for (size_t d = 1; d <= hi - lo && !found; ++d) {
            if (cut + d < hi && free(cut + d, strict)) {
              best = cut + d;
              found = true;
            } else if (cut >= lo + d + 1 && free(cut - d, strict)) {
              best = cut - d;
              found = true;
            }
          }
          if (found)
            break;
        }
        moved += best != idx[static_cast<size_t>(j)];
        idx[static_cast<size_t>(j)] = best;
        placed.push_back(pi[best]);
        radii.push_back(r);
      }
    }
    subgoalsMoved_ = moved;
  }

  /// Segment e is the last one: its window ends in the instance's goal regions, where
  /// finished robots stay; every earlier window ends at rest at sub-goals and is held.
  bool isLast(int e) const { return e == m_ - 1; }

  /// Goal and tolerance of robot i at the end of segment e. Sub-goals are at rest: every
  /// robot must be able to hold its window end until the window is over.
  RobotQuery query(int i, const Vec &start, int e) const {
    RobotQuery q = queryOf(inst_, i);
    q.start = start;
    if (!isLast(e)) {
      const Vec &g = guides_[static_cast<size_t>(i)].states[sub_[static_cast<size_t>(i)][static_cast<size_t>(e) + 1]];
      q.goal = q.model->restState(q.model->position(g), q.model->heading(g));
      q.goalTolerance = localTol_;
    }
    return q;
  }

  /// Guide states of robot i over segments s..e, starting from `start`.
  std::vector<Vec> warm(int i, const Vec &start, int s, int e) const {
    const auto &g = guides_[static_cast<size_t>(i)].states;
    const auto &idx = sub_[static_cast<size_t>(i)];
    std::vector<Vec> w(g.begin() + static_cast<long>(idx[static_cast<size_t>(s)]),
                       g.begin() + static_cast<long>(idx[static_cast<size_t>(e) + 1]) + 1);
    if (w.size() < 2)
      w.push_back(w.back());
    w.front() = start;
    return w;
  }

  int stepsFor(int i, size_t warmSize) const {
    return stepsForWarmStart(*inst_.robots[static_cast<size_t>(i)].model, warmSize);
  }

  /// Alg. 1 lines 14-15: one robot's trajectory over the window by the optimiser
  /// (warm-started from the kinematic segment), kinodynamic RRT as a fallback.
  std::optional<Trajectory> planSingle(int i, double t0, const Vec &start, int s, int e) {
    const RobotQuery q = query(i, start, e);
    OptimizeProblem op;
    op.env = &inst_.env;
    op.query = q;
    op.warmStates = warm(i, start, s, e);
    op.steps = stepsFor(i, op.warmStates.size());
    op.t0 = t0;
    op.restAtEnd = !isLast(e);
    op.deadline = deadline_.sub(5.0);
    OptimizeResult r = optimizeTrajectory(op);
    ++optimizations_;
    if (r.success)
      return std::move(r.traj);
    op.steps *= 2;
    r = optimizeTrajectory(op);
    ++optimizations_;
    if (r.success)
      return std::move(r.traj);
    KinoRrtProblem kp;
    kp.env = &inst_.env;
    kp.robots = {q};
    kp.t0 = t0;
    kp.goalMustStayFree = false;
    kp.restAtEnd = !isLast(e);
    kp.seed = opts_.seed * 31u + static_cast<unsigned>(i) * 7u + static_cast<unsigned>(e);
    kp.deadline = deadline_.sub(3.0);
    KinoRrtResult k = planKinoRrt(kp);
    if (k.success)
      return std::move(k.trajs.front());
    return std::nullopt;
  }

  // --- Timing: make every robot's window trajectory last exactly the window -----------
  bool pad(Window &w) {
    if (isLast(w.e))
      return true; // finished robots stay at their goals
    const Stopwatch sw;
    const double D = w.duration();
    bool ok = true;
    for (int i = 0; i < n_ && ok; ++i) {
      Trajectory &t = w.traj[static_cast<size_t>(i)];
      const Model &model = *inst_.robots[static_cast<size_t>(i)].model;
      const double gap = D - t.duration();
      if (gap <= 1e-9)
        continue;
      if (auto u = model.holdControl(t.states.back())) {
        const int k = static_cast<int>(std::ceil(gap / kMaxStepDuration - 1e-9));
        for (int s = 0; s < k; ++s)
          t.push(model, *u, gap / k);
        ++holds_;
        continue;
      }
      ok = resolveFixed(w, i, D);
    }
    phase_["timing"] += sw.seconds();
    return ok;
  }

  /// Re-optimise robot i over the window with its duration fixed to D.
  /// The others' current window motions are keep-outs, so that stretching does not
  /// undo a resolved conflict; failing that, it is stretched alone and the conflict
  /// search takes over.
  bool resolveFixed(Window &w, int i, double D) {
    Trajectory &t = w.traj[static_cast<size_t>(i)];
    std::vector<Motion> others = motions(w);
    others.erase(others.begin() + i);
    for (const bool avoid : {true, false})
      for (double stretch : {1.0, 1.5}) {
        OptimizeProblem op;
        if (avoid)
          op.keepOuts = others;
        op.env = &inst_.env;
        op.query = query(i, w.start[static_cast<size_t>(i)], w.e);
        op.steps = static_cast<int>(std::ceil(stretch * D / kMaxStepDuration - 1e-9));
        op.dtMin = op.dtMax = D / op.steps;
        op.warmStates = t.states;
        op.t0 = w.t0;
        op.restAtEnd = !isLast(w.e);
        op.deadline = deadline_.sub(5.0);
        ++optimizations_;
        ++resolves_;
        OptimizeResult r = optimizeTrajectory(op);
        if (r.success) {
          t = std::move(r.traj);
          return true;
        }
      }
    log("could not stretch robot " + std::to_string(i) + " to the window duration");
    return false;
  }

  std::vector<Motion> motions(const Window &w) const {
    std::vector<Motion> ms;
    for (int i = 0; i < n_; ++i)
      ms.push_back(motionOf(*inst_.robots[static_cast<size_t>(i)].model, w.traj[static_cast<size_t>(i)],
                            inst_.robots[static_cast<size_t>(i)].radius, w.t0));
    return ms;
  }

  // --- Alg. 1 lines 11-25 ----------------------------------------------------------------
  bool construct() {
    Window w;
    w.s = w.e = 0;
    w.t0 = 0.0;
    for (const auto &r : inst_.robots)
      w.start.push_back(r.start);
    while (true) {
      if (!planWindow(w) || !resolveConflicts(w))
        return false;
      const int nextS = w.e + 1;
      const double nextT = w.t0 + w.duration();
      std::vector<Vec> nextStart;
      for (const auto &t : w.traj)
        nextStart.push_back(t.states.back());
      const bool last = isLast(w.e);
      log("segment " + std::to_string(w.s) + (w.e > w.s ? "-" + std::to_string(w.e) : "") + ": t0 " + fmt(w.t0) +
          " s, duration " + fmt(w.duration()) + " s, " + std::to_string(w.groups.size()) + " subproblems");
      done_.push_back(std::move(w));
      if (last)
        return true;
      w = Window{};
      w.s = w.e = nextS;
      w.t0 = nextT;
      w.start = std::move(nextStart);
    }
  }

  /// Alg. 1 lines 13-17: every robot on its own, in parallel.
  bool planWindow(Window &w) {
    const Stopwatch sw;
    w.traj.assign(static_cast<size_t>(n_), Trajectory{});
    std::vector<int> failed(static_cast<size_t>(n_), 0);
    parallelFor(n_, threads_, [&](int i) {
      if (auto t = planSingle(i, w.t0, w.start[static_cast<size_t>(i)], w.s, w.e))
        w.traj[static_cast<size_t>(i)] = std::move(*t);
      else {
        w.traj[static_cast<size_t>(i)] = standing(w.start[static_cast<size_t>(i)]);
        failed[static_cast<size_t>(i)] = 1;
      }
    });
    phase_["optimize"] += sw.seconds();
    for (int i = 0; i < n_; ++i)
      if (failed[static_cast<size_t>(i)]) {
        // No single-robot trajectory: solve it as a subproblem of its own.
        log("robot " + std::to_string(i) + " has no trajectory for segment " + std::to_string(w.e));
        if (!resolve(w, {i}, w.t0))
          return false;
      }
    return true;
  }

  /// Alg. 1 lines 18-25 for one window: repeat until conflict-free.
  bool resolveConflicts(Window &w) {
    if (!pad(w))
      return false;
    for (int iter = 0;; ++iter) {
      if (deadline_.expired()) {
        failure_ = "time limit";
        return false;
      }
      const Stopwatch sw;
      const auto ms = motions(w);
      const double to = isLast(w.e) ? 1e300 : w.t0 + w.duration();
      const auto c = firstConflict(ms, w.t0, to);
      phase_["conflicts"] += sw.seconds();
      if (!c)
        return true;
      ++conflicts_;
      std::set<int> group = {c->a, c->b};
      // Merge robots whose earlier resolutions in this window involve these robots and
      // overlap this conflict in time (within kMergeSpan of it).
      for (bool grew = true; grew;) {
        grew = false;
        for (const auto &g : w.groups)
          if (std::abs(g.time - c->time) <= kMergeSpan &&
              std::any_of(g.robots.begin(), g.robots.end(), [&](int r) { return group.count(r); }))
            for (int r : g.robots)
              grew |= group.insert(r).second;
      }
      log("conflict robots " + std::to_string(c->a) + "," + std::to_string(c->b) + " at t=" + fmt(c->time) +
          ": subproblem of " + std::to_string(group.size()) + " robots");
      if (!resolve(w, group, c->time))
        return false;
    }
  }

  // --- Alg. 2: SolveSubProblem --------------------------------------------------------------
  bool resolve(Window &w, std::set<int> group, double time) {
    const Stopwatch sw;
    double scale = 1.0;
    int adaptations = 0;
    while (!deadline_.expired()) {
      // Robots outside the group that stand in a member's goal region at the window end
      // join the group: re-planned with it, they can stop elsewhere in their own region.
      std::set<int> blockers;
      for (int grown = 0; grown < kMaxBlockerRounds; ++grown) {
        blockers = goalBlockers(w, group, kCorridorMargin);
        if (blockers.empty() || group.size() + blockers.size() > kMaxGroupWithBlockers)
          break;
        log("  robots standing in the group's goal regions join it: " + std::to_string(blockers.size()));
        group.insert(blockers.begin(), blockers.end());
      }
      std::vector<int> members(group.begin(), group.end());
      const bool hopeless = goalsClash(w, group);
      if (hopeless)
        log("  sub-goals of the subproblem overlap: adapting at once");
      if (const int level = hopeless ? -1 : solveSubproblem(w, members, scale); level >= 0) {
        w.groups.push_back({group, time});
        ++solvedBy_[static_cast<size_t>(level)];
        ++adaptHist_[std::min(adaptations, 9)];
        phase_["subproblems"] += sw.seconds();
        log("  solved by " + std::string(kLevelNames[level]) + " after " + std::to_string(adaptations) +
            " adaptations (" + fmt(sw.seconds()) + " s)");
        return pad(w);
      }
      // Alg. 2 line 10: widen the subproblem; when it spans the whole problem, retry
      // with larger budgets until the time limit.
      if (!adapt(w, group))
        scale *= 2.0;
      ++adaptations;
      ++adaptations_;
      log("  adapted to segments " + std::to_string(w.s) + "-" + std::to_string(w.e) + ", " +
          std::to_string(group.size()) + " robots, budget x" + fmt(scale));
    }
    phase_["subproblems"] += sw.seconds();
    failure_ = "time limit";
    return false;
  }

  /// Robots outside the group whose window end is too close to a member's goal region for
  /// the member to stop there: nearer than r_a + r_c + extra minus half the member's
  /// tolerance (with extra = 0.05, the timed corridor's margin: its test).
  std::set<int> goalBlockers(const Window &w, const std::set<int> &group, double extra) const {
    std::set<int> out;
    for (int a : group) {
      const RobotQuery q = query(a, w.start[static_cast<size_t>(a)], w.e);
      const Eigen::Vector3d g = q.model->position(q.goal);
      for (int c = 0; c < n_; ++c) {
        if (group.count(c))
          continue;
        const Eigen::Vector3d pc =
            inst_.robots[static_cast<size_t>(c)].model->position(w.traj[static_cast<size_t>(c)].states.back());
        if ((g - pc).norm() < q.radius + inst_.robots[static_cast<size_t>(c)].radius + extra - 0.5 * q.goalTolerance)
          out.insert(c);
      }
    }
    return out;
  }

  /// True when the group's goal regions cannot all be reached without overlapping each
  /// other or a robot outside the group that stands at its window end (every robot holds
  /// its end state until the window is over, so such a subproblem has no solution).
  bool goalsClash(const Window &w, const std::set<int> &group) const {
    std::vector<Eigen::Vector3d> goal;
    std::vector<double> reach;
    for (int i : group) {
      const RobotQuery q = query(i, w.start[static_cast<size_t>(i)], w.e);
      goal.push_back(q.model->position(q.goal));
      reach.push_back(q.radius - 0.5 * q.goalTolerance);
    }
    for (size_t a = 0; a < goal.size(); ++a)
      for (size_t b = a + 1; b < goal.size(); ++b)
        if ((goal[a] - goal[b]).norm() < reach[a] + reach[b])
          return true;
    return !goalBlockers(w, group, 0.0).empty();
  }

  static constexpr const char *kLevelNames[3] = {"prioritized-opt", "decoupled-rrt", "composite-rrt"};

  /// Try the solver hierarchy on `members`; returns the level that solved it, or -1.
  int solveSubproblem(Window &w, const std::vector<int> &members, double scale) {
    ++subproblems_;
    const size_t k = members.size();
    std::vector<Motion> keepOuts;
    const auto ms = motions(w);
    for (int i = 0; i < n_; ++i)
      if (std::find(members.begin(), members.end(), i) == members.end())
        keepOuts.push_back(ms[static_cast<size_t>(i)]);
    std::vector<RobotQuery> qs;
    for (int i : members)
      qs.push_back(query(i, w.start[static_cast<size_t>(i)], w.e));
    const unsigned seed = opts_.seed * 1000003u + static_cast<unsigned>(subproblems_);

    // Level 1: prioritised trajectory optimisation over several priority orders,
    // warm-started from a group guide (robots kinematically apart on a common clock).
    {
      PrioritizedProblem pp;
      pp.env = &inst_.env;
      pp.robots = qs;
      pp.t0 = w.t0;
      pp.keepOuts = keepOuts;
      pp.restAtEnd = !isLast(w.e);
      GuideOptions go;
      go.seed = seed;
      go.deadline = deadline_.sub(0.5 * scale);
      std::optional<std::vector<GuidePath>> gg;
      if (k > 1)
        gg = planGroupGuide(inst_.env, qs, go);
      for (size_t a = 0; a < k; ++a) {
        const int i = members[a];
        pp.warm.push_back(gg ? (*gg)[a].states : warm(i, w.start[static_cast<size_t>(i)], w.s, w.e));
        pp.warm.back().front() = w.start[static_cast<size_t>(i)];
        pp.steps.push_back(stepsFor(i, pp.warm.back().size()));
      }
      const auto orders = priorityOrders(k);
      // The optimiser's iteration limit, not this budget, is what normally ends a failing
      // order, so that the answer does not depend on timing (or on --threads).
      const Deadline levelDeadline = deadline_.sub(15.0 * (1.0 + 0.5 * static_cast<double>(k)) * scale);
      bool goalTaken = true; // every order found a goal region taken for good
      OrderMemo memo;        // orders that share a prefix solve it once
      for (size_t b = 0; b < orders.size() && !levelDeadline.expired(); b += kOrderBatch) {
        const size_t nb = std::min<size_t>(kOrderBatch, orders.size() - b);
        std::vector<PrioritizedResult> rs(nb);
        parallelFor(static_cast<int>(nb), threads_, [&](int o) {
          PrioritizedProblem p = pp;
          p.order = orders[b + static_cast<size_t>(o)];
          p.deadline = levelDeadline;
          rs[static_cast<size_t>(o)] = prioritizedOptimize(p, &memo);
        });
        for (auto &r : rs) {
          optimizations_ += r.optimizations;
          timedWarmStarts_ += r.timedWarmStarts;
          if (!r.success)
            log("    prioritized order failed: " + r.status, LogLevel::Debug);
          goalTaken = goalTaken && !r.success && r.failure == PrioritizedFailure::GoalTaken;
          if (r.success) {
            for (size_t a = 0; a < k; ++a)
              w.traj[static_cast<size_t>(members[a])] = std::move(r.trajs[a]);
            return 0;
          }
        }
      }
      if (goalTaken) {
        // A robot outside the group stands in a goal region until the window ends: no
        // solver can do better, adapt at once.
        log("    a goal region stays occupied: adapting at once");
        return -1;
      }
    }
    // Level 2: decoupled kinodynamic RRT, robots in priority order with the earlier
    // ones as moving obstacles.
    {
      const Deadline levelDeadline = deadline_.sub(1.0 * scale * static_cast<double>(k));
      for (const auto &order : {identity(k), reversed(k)}) {
        std::vector<Motion> ko = keepOuts;
        std::vector<Trajectory> out(k);
        bool ok = true;
        for (size_t a : order) {
          KinoRrtProblem kp;
          kp.env = &inst_.env;
          kp.robots = {qs[a]};
          kp.t0 = w.t0;
          kp.keepOuts = ko;
          kp.restAtEnd = !isLast(w.e);
          kp.seed = seed + static_cast<unsigned>(a);
          kp.deadline = levelDeadline;
          KinoRrtResult r = planKinoRrt(kp);
          if (!r.success) {
            ok = false;
            break;
          }
          ko.push_back(motionOf(*qs[a].model, r.trajs.front(), qs[a].radius, w.t0));
          out[a] = std::move(r.trajs.front());
        }
        if (ok) {
          for (size_t a = 0; a < k; ++a)
            w.traj[static_cast<size_t>(members[a])] = std::move(out[a]);
          return 1;
        }
        if (levelDeadline.expired())
          break;
      }
    }
    // Level 3: composite kinodynamic RRT in the product space of the group.
    if (k > 1) {
      KinoRrtProblem kp;
      kp.env = &inst_.env;
      kp.robots = qs;
      kp.t0 = w.t0;
      kp.keepOuts = keepOuts;
      kp.restAtEnd = !isLast(w.e);
      kp.seed = seed;
      kp.deadline = deadline_.sub(2.0 * scale * static_cast<double>(k));
      KinoRrtResult r = planKinoRrt(kp);
      if (r.success) {
        for (size_t a = 0; a < k; ++a)
          w.traj[static_cast<size_t>(members[a])] = std::move(r.trajs[a]);
        return 2;
      }
    }
    return -1;
  }

  /// Alg. 2 line 10: start at the previous segment's start, goal at the next segment's
  /// sub-goal. Returns false when the window already spans the whole problem.
  bool adapt(Window &w, std::set<int> &group) {
    bool changed = false;
    if (!done_.empty()) {
      Window prev = std::move(done_.back());
      done_.pop_back();
      for (int i = 0; i < n_; ++i)
        prev.traj[static_cast<size_t>(i)].append(w.traj[static_cast<size_t>(i)]);
      prev.e = w.e;
      prev.groups.insert(prev.groups.end(), w.groups.begin(), w.groups.end());
      w = std::move(prev);
      changed = true;
    }
    if (!isLast(w.e)) {
      ++w.e;
      // Robots outside the group continue to their new sub-goal from where they are.
      std::vector<int> failed(static_cast<size_t>(n_), 0);
      parallelFor(n_, threads_, [&](int i) {
        if (group.count(i))
          return;
        Trajectory &t = w.traj[static_cast<size_t>(i)];
        if (auto more = planSingle(i, w.t0 + t.duration(), t.states.back(), w.e, w.e))
          t.append(*more);
        else
          failed[static_cast<size_t>(i)] = 1;
      });
      for (int i = 0; i < n_; ++i)
        if (failed[static_cast<size_t>(i)])
          group.insert(i);
      changed = true;
    }
    return changed;
  }

  static std::vector<size_t> identity(size_t k) {
    std::vector<size_t> v(k);
    std::iota(v.begin(), v.end(), 0);
    return v;
  }
  static std::vector<size_t> reversed(size_t k) {
    auto v = identity(k);
    std::reverse(v.begin(), v.end());
    return v;
  }
  /// All permutations for small groups, else rotations of the identity and of its
  /// reverse; listed so that the orders of a batch start with different robots (the
  /// first robot's result, shared through the OrderMemo, is the common failure).
  static std::vector<std::vector<int>> priorityOrders(size_t k) {
    std::vector<std::vector<int>> out;
    std::vector<int> v(k);
    std::iota(v.begin(), v.end(), 0);
    if (k <= 3) {
      std::vector<std::vector<int>> all;
      do
        all.push_back(v);
      while (std::next_permutation(v.begin(), v.end()));
      // Lexicographic order groups permutations by first robot: deal them out round-robin.
      const size_t per = all.size() / k;
      for (size_t r = 0; r < per; ++r)
        for (size_t f = 0; f < k; ++f)
          out.push_back(all[f * per + r]);
      return out;
    }
    const size_t rotations = std::min(k, static_cast<size_t>(kMaxOrders) / 2);
    for (const bool rev : {false, true})
      for (size_t r = 0; r < rotations; ++r) {
        std::vector<int> o(k);
        for (size_t a = 0; a < k; ++a)
          o[a] = v[(a + r) % k];
        if (rev)
          std::reverse(o.begin(), o.end());
        out.push_back(o);
      }
    return out;
  }

  nlohmann::json stats() const {
    nlohmann::json s;
    s["segments"] = m_;
    s["subgoals_moved"] = subgoalsMoved_;
    s["threads"] = threads_;
    s["conflicts_found"] = conflicts_;
    s["subproblems_attempted"] = subproblems_;
    s["solved_by"] = {
        {"prioritized-opt", solvedBy_[0]}, {"decoupled-rrt", solvedBy_[1]}, {"composite-rrt", solvedBy_[2]}};
    s["conflicts_resolved"] = solvedBy_[0] + solvedBy_[1] + solvedBy_[2];
    s["adaptations"] = adaptations_;
    s["solved_after_adaptations"] = adaptHist_;
    s["optimizations"] = optimizations_;
    s["timed_warm_starts"] = timedWarmStarts_;
    s["holds"] = holds_;
    s["fixed_duration_resolves"] = resolves_;
    s["phases"] = phase_;
    if (!failure_.empty())
      s["failure"] = failure_;
    return s;
  }

  static std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
  }
  void log(const std::string &s, LogLevel level = LogLevel::Info) const {
    if (logEnabled(level))
      logLine(level, "[karc " + fmt(clock_.seconds()) + " s] " + s);
  }

  const Instance &inst_;
  const PlanOptions opts_;
  const Stopwatch clock_;
  const Deadline deadline_;
  const int threads_;
  const int n_;
  double localTol_ = 0.3;
  int m_ = 1;
  std::vector<GuidePath> guides_;
  std::vector<std::vector<size_t>> sub_;
  std::vector<Window> done_;
  std::string failure_;
  int subgoalsMoved_ = 0;
  int conflicts_ = 0, subproblems_ = 0, adaptations_ = 0, optimizations_ = 0, holds_ = 0, resolves_ = 0;
  int timedWarmStarts_ = 0;
  std::array<int, 3> solvedBy_{};
  std::vector<int> adaptHist_ = std::vector<int>(10, 0);
  std::map<std::string, double> phase_;
};

class KarcPlanner final : public Planner {
public:
  std::string name() const override { return "karc"; }
  PlanResult solve(const Instance &inst, const PlanOptions &opts) override { return Run(inst, opts).go(); }
};

} // namespace

std::unique_ptr<Planner> makeKarcPlanner() { return std::make_unique<KarcPlanner>(); }

} // namespace karc
