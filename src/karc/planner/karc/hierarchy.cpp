// The levels of K-ARC's solver hierarchy (the K-ARC paper, Sec. IV-C and Alg. 2): prioritised
// trajectory optimisation, decoupled kinodynamic RRT, composite kinodynamic RRT.
#include "karc/planner/karc/hierarchy.hpp"

#include "karc/engine/guide/guide.hpp"
#include "karc/engine/kinorrt/kinorrt.hpp"
#include "karc/engine/optimize/prioritized.hpp"
#include "karc/engine/optimize/routes.hpp"
#include "karc/planner/karc/give_way.hpp"
#include "karc/planner/karc/stats.hpp"
#include "karc/util/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

namespace karc {

namespace {

std::vector<size_t> identity(size_t k) {
  std::vector<size_t> v(k);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

std::vector<size_t> reversed(size_t k) {
  auto v = identity(k);
  std::reverse(v.begin(), v.end());
  return v;
}

/// A kinodynamic RRT problem for `robots` of the subproblem, among its keep-outs.
KinoRrtProblem rrtProblem(const Subproblem &sp, std::vector<RobotQuery> robots, const Deadline &deadline) {
  KinoRrtProblem kp;
  kp.env = sp.env;
  kp.robots = std::move(robots);
  kp.t0 = sp.t0;
  kp.keepOuts = sp.keepOuts;
  kp.restAtEnd = sp.restAtEnd;
  kp.seed = sp.seed;
  kp.deadline = deadline;
  return kp;
}

/// An iteration limit (KinoRrtProblem::maxIterations, GuideOptions::maxIterations) for what
/// is left of a work budget: at least 1 (0 would mean no limit), at most what an int holds
/// (the budget grows with the scale).
int iterationsLeft(double budget, double used) {
  return static_cast<int>(std::clamp(budget - used, 1.0, static_cast<double>(std::numeric_limits<int>::max())));
}

LevelResult solvedWith(std::vector<Trajectory> trajs) {
  LevelResult r;
  r.outcome = LevelResult::Outcome::Solved;
  r.trajs = std::move(trajs);
  return r;
}

/// The prioritised level's horizon: long enough to wait until the last keep-out has moved
/// on and then make the longest member's trip (in a window spanning the whole problem the
/// others move on for minutes), at least kMaxPrioritizedSteps, at most routeMaxSteps.
int horizonSteps(const Subproblem &sp, const std::vector<int> &steps, int maxSteps) {
  double last = sp.t0;
  for (const Motion &m : sp.keepOuts)
    last = std::max(last, m.end());
  const int wait = static_cast<int>(std::ceil((last - sp.t0) / kMaxStepDuration - 1e-9));
  const int trip = steps.empty() ? 0 : *std::max_element(steps.begin(), steps.end());
  return std::clamp(wait + trip, kMaxPrioritizedSteps, std::max(kMaxPrioritizedSteps, maxSteps));
}

/// Level 1: prioritised trajectory optimisation over several priority orders,
/// warm-started from a group guide (robots kinematically apart on a common clock).
class PrioritizedLevel final : public SubproblemSolver {
public:
  explicit PrioritizedLevel(const KarcParams &params) : params_(params) {}
  std::string name() const override { return "prioritized-opt"; }

  LevelResult solve(const Subproblem &sp) override {
    LevelResult out;
    const size_t k = sp.robots.size();
    PrioritizedProblem pp;
    pp.env = sp.env;
    pp.robots = sp.robots;
    pp.t0 = sp.t0;
    pp.keepOuts = sp.keepOuts;
    pp.restAtEnd = sp.restAtEnd;
    pp.beta = sp.effortWeight;
    GuideOptions go;
    go.seed = sp.seed;
    go.deadline = sp.deadline.sub(params_.groupGuideBudget * sp.scale);
    go.maxIterations = iterationsLeft(params_.groupGuideIterations * sp.scale, 0.0);
    std::optional<std::vector<GuidePath>> gg;
    if (k > 1)
      gg = planGroupGuide(*sp.env, sp.robots, go);
    if (k > 1 && !gg && sp.log)
      sp.log("    no group guide: the robots' own guides as warm starts");
    out.budgetReached = k > 1 && !gg && budgetReached(go.deadline, sp.deadline);
    for (size_t a = 0; a < k; ++a) {
      pp.warm.push_back(gg ? (*gg)[a].states : sp.guides[a]);
      pp.warm.back().front() = sp.robots[a].start;
      pp.steps.push_back(stepsForWarmStart(*sp.robots[a].model, pp.warm.back().size()));
    }
    pp.horizonSteps = horizonSteps(sp, pp.steps, params_.routeMaxSteps);
    const auto orders = priorityOrders(k, params_);
    // The optimiser's iteration limit, not this budget, is what normally ends a failing
    // order, so that the answer does not depend on timing (or on --threads).
    const Deadline levelDeadline = sp.deadline.sub(params_.prioritizedSeconds(k, sp.scale));
    bool goalTaken = true; // every order found a goal region taken for good
    OrderMemo memo;        // orders that share a prefix solve it once
    const auto batch = static_cast<size_t>(params_.orderBatch);
    for (size_t b = 0; b < orders.size() && !levelDeadline.expired(); b += batch) {
      const size_t nb = std::min(batch, orders.size() - b);
      std::vector<PrioritizedResult> rs(nb);
      // Orders after one that succeeded are called off: the first success by index is
      // the answer.
      parallelFirst(static_cast<int>(nb), sp.threads, [&](int o, const std::atomic<bool> *stop) {
        PrioritizedProblem p = pp;
        p.order = orders[b + static_cast<size_t>(o)];
        p.deadline = levelDeadline.stoppable(stop);
        rs[static_cast<size_t>(o)] = prioritizedOptimize(p, &memo);
        return rs[static_cast<size_t>(o)].success;
      });
      for (auto &r : rs) {
        out.optimizations += r.optimizations;
        out.timedWarmStarts += r.timedWarmStarts;
        if (!r.success && sp.log)
          sp.log("    prioritized order failed: " + r.status);
        goalTaken = goalTaken && !r.success && r.failure == PrioritizedFailure::GoalTaken;
        if (r.success) {
          LevelResult s = solvedWith(std::move(r.trajs));
          s.optimizations = out.optimizations;
          s.timedWarmStarts = out.timedWarmStarts;
          s.budgetReached = out.budgetReached;
          return s;
        }
      }
    }
    out.budgetReached = out.budgetReached || budgetReached(levelDeadline, sp.deadline);
    // A robot outside the group stands in a goal region until the window ends: no
    // solver can do better.
    if (goalTaken)
      out.outcome = LevelResult::Outcome::Hopeless;
    return out;
  }

private:
  const KarcParams params_;
};

/// Level 3: decoupled kinodynamic RRT, robots in index order, then reversed, the earlier
/// ones as moving obstacles.
class DecoupledRrtLevel final : public SubproblemSolver {
public:
  explicit DecoupledRrtLevel(const KarcParams &params) : params_(params) {}
  std::string name() const override { return "decoupled-rrt"; }
  bool wanders() const override { return true; }

  LevelResult solve(const Subproblem &sp) override {
    const size_t k = sp.robots.size();
    const Deadline levelDeadline = sp.deadline.sub(params_.decoupledPerRobot * sp.scale * static_cast<double>(k));
    const double budget = params_.decoupledExtensions * sp.scale * static_cast<double>(k);
    double used = 0;
    for (const auto &order : {identity(k), reversed(k)}) {
      std::vector<Motion> ko = sp.keepOuts;
      std::vector<Trajectory> out(k);
      bool ok = true;
      for (size_t a : order) {
        KinoRrtProblem kp = rrtProblem(sp, {sp.robots[a]}, levelDeadline);
        kp.keepOuts = ko;
        kp.seed = sp.seed + static_cast<unsigned>(a);
        kp.maxIterations = iterationsLeft(budget, used);
        KinoRrtResult r = planKinoRrt(kp);
        used += r.iterations;
        if (!r.success) {
          ok = false;
          break;
        }
        ko.push_back(
            motionOf(*sp.robots[a].model, sp.robots[a].footprint, r.trajs.front(), sp.robots[a].radius, sp.t0));
        out[a] = std::move(r.trajs.front());
      }
      if (ok)
        return solvedWith(std::move(out));
      if (used >= budget || levelDeadline.expired())
        break;
    }
    LevelResult failed;
    failed.budgetReached = budgetReached(levelDeadline, sp.deadline);
    return failed;
  }

private:
  const KarcParams params_;
};

/// Level 4: composite kinodynamic RRT in the product space of the group (groups of two
/// or more; a single robot is level 3's problem).
class CompositeRrtLevel final : public SubproblemSolver {
public:
  explicit CompositeRrtLevel(const KarcParams &params) : params_(params) {}
  std::string name() const override { return "composite-rrt"; }
  bool wanders() const override { return true; }

  LevelResult solve(const Subproblem &sp) override {
    const size_t k = sp.robots.size();
    if (k < 2)
      return {};
    const Deadline levelDeadline = sp.deadline.sub(params_.compositePerRobot * sp.scale * static_cast<double>(k));
    KinoRrtProblem kp = rrtProblem(sp, sp.robots, levelDeadline);
    kp.maxIterations = iterationsLeft(params_.compositeExtensions * sp.scale * static_cast<double>(k), 0);
    const KinoRrtResult r = planKinoRrt(kp);
    if (!r.success) {
      LevelResult failed;
      failed.budgetReached = budgetReached(levelDeadline, sp.deadline);
      return failed;
    }
    return solvedWith(r.trajs);
  }

private:
  const KarcParams params_;
};

/// Level 5 (karc's own, last): timed routes over the whole workspace (routes.hpp), for
/// robots that must back into a side corridor or a pocket and wait there while others
/// pass, which the prioritised level's corridors around the guides do not allow and the
/// RRT levels do not find within their budgets.
class RoutesLevel final : public SubproblemSolver {
public:
  explicit RoutesLevel(const KarcParams &params) : params_(params) {}
  std::string name() const override { return "routes"; }

  LevelResult solve(const Subproblem &sp) override {
    const size_t k = sp.robots.size();
    RouteProblem rp;
    rp.env = sp.env;
    rp.robots = sp.robots;
    rp.warm = sp.guides;
    for (size_t a = 0; a < k; ++a)
      rp.warm[a].front() = sp.robots[a].start;
    rp.t0 = sp.t0;
    rp.keepOuts = sp.keepOuts;
    rp.beta = sp.effortWeight;
    rp.restAtEnd = sp.restAtEnd;
    rp.pieceSteps = params_.routePieceSteps;
    rp.maxSteps = params_.routeMaxSteps;
    rp.maxOrders = params_.routeOrders;
    rp.deadline = sp.deadline.sub(params_.routesPerRobot * sp.scale * static_cast<double>(k));
    RouteResult r = planRoutes(rp);
    LevelResult out;
    if (r.success)
      out = solvedWith(std::move(r.trajs));
    else if (sp.log)
      sp.log("    routes failed: " + r.status);
    out.optimizations = r.optimizations;
    out.timedWarmStarts = r.searches;
    out.budgetReached = !r.success && budgetReached(rp.deadline, sp.deadline);
    out.blocked = r.blocked;
    // No timed route through the whole workspace (a goal region taken for good, no path):
    // the RRT levels, which search the same space, would only spend their budgets finding
    // that out. Exact for discs only, as the prioritised level's discs shrink at rest for
    // boxes and these do not.
    if (r.blocked && std::all_of(sp.robots.begin(), sp.robots.end(),
                                 [](const RobotQuery &q) { return q.footprint.isDiscOfRadius(); }))
      out.outcome = LevelResult::Outcome::Hopeless;
    return out;
  }

private:
  const KarcParams params_;
};

} // namespace

Hierarchy defaultHierarchy(const KarcParams &params) {
  Hierarchy h;
  h.push_back(std::make_unique<PrioritizedLevel>(params));
  h.push_back(makeGiveWayLevel(params));
  h.push_back(std::make_unique<DecoupledRrtLevel>(params));
  h.push_back(std::make_unique<CompositeRrtLevel>(params));
  h.push_back(std::make_unique<RoutesLevel>(params));
  return h;
}

HierarchyResult solveWithHierarchy(const Hierarchy &levels, const Subproblem &sp) {
  HierarchyResult out;
  for (size_t l = 0; l < levels.size(); ++l) {
    LevelResult r = levels[l]->solve(sp);
    out.optimizations += r.optimizations;
    out.timedWarmStarts += r.timedWarmStarts;
    out.budgetsReached.push_back(r.budgetReached ? 1 : 0);
    out.blocked = out.blocked || r.blocked;
    if (r.outcome == LevelResult::Outcome::Solved) {
      out.level = static_cast<int>(l);
      out.trajs = std::move(r.trajs);
      return out;
    }
    if (r.outcome == LevelResult::Outcome::Hopeless) {
      out.hopeless = true;
      return out;
    }
  }
  return out;
}

int shortenMembers(const Subproblem &sp, std::vector<Trajectory> &trajs, double budget, double &saved, int &reached) {
  int shortened = 0;
  for (size_t a = 0; a < sp.robots.size() && !sp.deadline.expired(); ++a) {
    std::vector<Motion> keepOuts = sp.keepOuts;
    for (size_t b = 0; b < sp.robots.size(); ++b)
      if (b != a)
        keepOuts.push_back(motionOf(*sp.robots[b].model, sp.robots[b].footprint, trajs[b], sp.robots[b].radius, sp.t0));
    std::vector<Vec> warm = sp.guides[a];
    warm.front() = sp.robots[a].start;
    const Deadline own = sp.deadline.sub(budget);
    auto t =
        optimizeOneAmong(*sp.env, sp.robots[a], std::move(warm), keepOuts, sp.t0, sp.effortWeight, sp.restAtEnd, own);
    if (!t && budgetReached(own, sp.deadline))
      ++reached;
    const double gain = t ? trajs[a].duration() - t->duration() : 0.0;
    if (gain > 1e-9) {
      trajs[a] = std::move(*t);
      saved += gain;
      ++shortened;
    }
  }
  return shortened;
}

std::vector<std::vector<int>> priorityOrders(size_t k, const KarcParams &params) {
  std::vector<std::vector<int>> out;
  std::vector<int> v(k);
  std::iota(v.begin(), v.end(), 0);
  if (k <= static_cast<size_t>(params.maxPermutedGroup)) {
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
  const size_t rotations = std::min(k, static_cast<size_t>(params.maxOrders) / 2);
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

} // namespace karc
