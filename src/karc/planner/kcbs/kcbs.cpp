// `kcbs`: K-CBS, the sampling-based baseline of the K-ARC paper (Sec. V-A "Experiment
// Setup"): the CBS high level of planner/cbs with, by default, the paper's low level. Each
// robot's kinodynamic RRT tree (engine/kinorrt, KinoRrtTree) is grown from its start once,
// kept between queries and grown further when a query fails; a query is Safe-Interval Path
// Planning (engine/sipp, Phillips & Likhachev 2011) over the tree under the robot's
// constraints as timed keep-outs, so that a constrained replan is a graph search, not a new
// tree. `--kcbs-low-level rrt` is the original K-CBS (Kottinger, Almagor, Lahijanian,
// "Conflict-Based Search for Multi-Robot Motion Planning with Kinodynamic Constraints",
// IROS 2022, Alg. 1-2): every replan is a new kinodynamic RRT among the constraints. With
// `--merge-bound B` a pair that has conflicted B times is merged and planned as one
// composite robot (Kottinger et al., Sec. IV-C) by the composite kinodynamic RRT.
#include "karc/planner/kcbs/kcbs.hpp"

#include "karc/engine/kinorrt/kinorrt.hpp"
#include "karc/engine/sipp/sipp.hpp"
#include "karc/planner/cbs/constraint_tree.hpp"
#include "karc/util/deadline.hpp"
#include "karc/util/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <limits>
#include <stdexcept>

namespace karc {

namespace {

/// Extensions per growth step while a tree has not reached its goal region yet.
constexpr int kGrowChunk = 2000;
/// After a failed query the tree grows by half its extensions so far, within these bounds.
constexpr int kGrowMin = 2000;
constexpr int kGrowMax = 10000;
/// Growth steps after failed queries before a replan asks the RRT for a new branch.
constexpr int kGrowRounds = 1;
/// Steps per roadmap edge of such a branch (where a first-order robot may wait).
constexpr size_t kBranchSteps = 5;
/// Extensions of one RRT replan (the rrt low level, merged groups): a deterministic budget.
constexpr int kRrtExtensions = 100000;

/// Counters shared by the threads of one search.
struct Counters {
  std::atomic<long> extensions{0}, sippQueries{0}, sippFailures{0}, growths{0}, rrtRuns{0}, branches{0}, avoided{0};
  nlohmann::json toJson() const {
    return {{"rrt_extensions", extensions.load()},
            {"sipp_queries", sippQueries.load()},
            {"sipp_failures", sippFailures.load()},
            {"tree_growths", growths.load()},
            {"rrt_runs", rrtRuns.load()},
            {"rrt_branches", branches.load()},
            {"replans_clear_of_all", avoided.load()}};
  }
};

/// The constraints of `robots` as the kinodynamic RRT's bounded keep-outs.
std::vector<BoundedKeepOut> boundedKeepOuts(const std::vector<int> &robots,
                                            const std::vector<const Constraint *> &constraints) {
  std::vector<BoundedKeepOut> out;
  for (const Constraint *c : constraints) {
    const auto it = std::find(robots.begin(), robots.end(), c->robot);
    out.push_back({c->keepOut, static_cast<int>(it - robots.begin())});
  }
  return out;
}

/// A new kinodynamic RRT for `robots` (composite when several) among the constraints.
/// Replans of the same group use consecutive seeds.
std::optional<std::vector<Trajectory>> planRrt(const Instance &inst, const std::vector<int> &robots,
                                               const std::vector<const Constraint *> &constraints, unsigned seed,
                                               const Deadline &deadline, Counters &counters) {
  KinoRrtProblem p;
  p.env = &inst.env;
  for (int r : robots)
    p.robots.push_back(queryOf(inst, r));
  p.boundedKeepOuts = boundedKeepOuts(robots, constraints);
  p.goalMustStayFree = true;
  p.seed = seed;
  p.maxIterations = kRrtExtensions;
  p.deadline = deadline;
  const KinoRrtResult r = planKinoRrt(p);
  counters.extensions += r.iterations;
  ++counters.rrtRuns;
  if (!r.success)
    return std::nullopt;
  return r.trajs;
}

/// The K-ARC paper's low level: one kept tree per robot, queried with SIPP.
class TreeSippLowLevel final : public LowLevel {
public:
  TreeSippLowLevel(const Instance &inst, unsigned seed)
      : inst_(inst), seed_(seed), robots_(inst.robots.size()), calls_(inst.robots.size(), 0) {}

  std::optional<std::vector<Trajectory>> plan(const std::vector<int> &robots,
                                              const std::vector<const Constraint *> &constraints,
                                              const std::vector<const Trajectory *> &,
                                              const std::vector<const Motion *> &others,
                                              const Deadline &deadline) override {
    const unsigned seed = seed_ + 104729u * static_cast<unsigned>(robots[0]) + 7919u * ++calls_[robots[0]];
    if (robots.size() > 1) // a merged group: the composite RRT
      return planRrt(inst_, robots, constraints, seed, deadline, counters_);
    const int i = robots.front();
    Robot &rb = robot(i);
    SippProblem q;
    q.env = &inst_.env;
    q.roadmap = rb.roadmap.get();
    q.query = queryOf(inst_, i);
    for (const Constraint *c : constraints)
      for (const KeepOut &k : constraintDiscs(*c))
        q.keepOuts.push_back(k);
    q.maxChain = std::numeric_limits<size_t>::max(); // trees and their branches have no cycles
    q.deadline = deadline;
    q.timeToGoal = &rb.toGoal;
    auto query = [&]() -> std::optional<std::vector<Trajectory>> {
      ++counters_.sippQueries;
      SippResult r = planSipp(q);
      if (r.success)
        return std::vector<Trajectory>{std::move(r.traj)};
      ++counters_.sippFailures;
      return std::nullopt;
    };
    while (rb.tree->goalNodes() == 0 && !deadline.expired())
      grow(rb, kGrowChunk, deadline);
    if (!others.empty()) {
      // Conflict avoidance (Sharon et al. 2015's conflict avoidance table, as a first
      // query): the tree's earliest path clear of the other robots' current motions too,
      // standing at their goals for good, when it has one; the child then starts with
      // fewer conflicts than a path held to its constraints alone.
      const std::vector<KeepOut> own = q.keepOuts;
      for (const Motion *m : others) {
        const std::vector<KeepOut> discs = spanKeepOuts(*m);
        q.keepOuts.insert(q.keepOuts.end(), discs.begin(), discs.end());
        for (const Motion &d : discMotions(*m))
          q.keepOuts.push_back({d.pos.back(), d.radius, d.end(), std::numeric_limits<double>::infinity()});
      }
      if (auto t = query()) {
        ++counters_.avoided;
        return t;
      }
      q.keepOuts = own;
    }
    for (int round = 0; round <= kGrowRounds && !deadline.expired(); ++round) {
      if (round > 0)
        grow(rb, std::clamp(rb.tree->extensions() / 2, kGrowMin, kGrowMax), deadline);
      if (auto t = query())
        return t;
    }
    if (deadline.expired())
      return std::nullopt;
    // The tree has no branch around the constraints: a kinodynamic RRT among them finds
    // one, which joins the roadmap (a new branch from the start) for this and later queries.
    auto t = planRrt(inst_, robots, constraints, seed, deadline, counters_);
    if (!t)
      return std::nullopt;
    addBranch(rb, t->front());
    ++counters_.branches;
    if (auto better = query())
      return better;
    return t;
  }

  nlohmann::json stats() const override {
    size_t nodes = 0;
    for (const auto &r : robots_)
      nodes += r.tree ? r.tree->size() : 0;
    nlohmann::json j = counters_.toJson();
    j["tree_nodes"] = nodes;
    return j;
  }

private:
  struct Robot {
    std::unique_ptr<KinoRrtTree> tree;
    std::unique_ptr<Roadmap> roadmap;
    std::vector<int> vertexOf{0}; ///< roadmap vertex of each tree node
    /// timeToGoal of the roadmap as it is: SIPP's heuristic, which keeps it off the branches
    /// that do not reach the goal region (most of a tree)
    std::vector<double> toGoal;
    RobotQuery query;
  };

  /// Robot i's tree and roadmap, created on its first query (only its own calls touch it).
  Robot &robot(int i) {
    Robot &rb = robots_[static_cast<size_t>(i)];
    if (!rb.tree) {
      KinoRrtProblem p;
      p.env = &inst_.env;
      p.robots = {queryOf(inst_, i)};
      p.goalMustStayFree = false;
      p.seed = seed_ + 104729u * static_cast<unsigned>(i);
      rb.tree = std::make_unique<KinoRrtTree>(p);
      rb.roadmap = std::make_unique<Roadmap>(*inst_.robots[static_cast<size_t>(i)].model);
      rb.roadmap->addVertex(p.robots.front().start);
      rb.query = p.robots.front();
      rb.toGoal = timeToGoal(*rb.roadmap, rb.query);
    }
    return rb;
  }

  void grow(Robot &rb, int extensions, const Deadline &deadline) {
    const int before = rb.tree->extensions();
    rb.tree->grow(extensions, deadline);
    counters_.extensions += rb.tree->extensions() - before;
    ++counters_.growths;
    for (auto &e : rb.tree->takeNewEdges()) {
      rb.vertexOf.push_back(rb.roadmap->addVertex(e.motion.states.back()));
      rb.roadmap->addEdge(rb.vertexOf[static_cast<size_t>(e.parent)], rb.vertexOf.back(), std::move(e.motion));
    }
    rb.toGoal = timeToGoal(*rb.roadmap, rb.query);
  }

  /// A trajectory from the start as a chain of roadmap edges of up to kBranchSteps steps.
  static void addBranch(Robot &rb, const Trajectory &t) {
    int from = 0;
    for (size_t k = 0; k < t.steps(); k += kBranchSteps) {
      const size_t end = std::min(t.steps(), k + kBranchSteps);
      Trajectory piece = t.slice(k, end);
      const int to = rb.roadmap->addVertex(piece.states.back());
      rb.roadmap->addEdge(from, to, std::move(piece));
      from = to;
    }
    rb.toGoal = timeToGoal(*rb.roadmap, rb.query);
  }

  const Instance &inst_;
  unsigned seed_;
  Counters counters_;
  std::vector<Robot> robots_;
  std::vector<unsigned> calls_; ///< per group (its first robot): seeds of its RRT runs
};

/// The original K-CBS low level: a new kinodynamic RRT among the constraints at every call.
class RrtLowLevel final : public LowLevel {
public:
  RrtLowLevel(const Instance &inst, unsigned seed) : inst_(inst), seed_(seed), calls_(inst.robots.size(), 0) {}

  std::optional<std::vector<Trajectory>> plan(const std::vector<int> &robots,
                                              const std::vector<const Constraint *> &constraints,
                                              const std::vector<const Trajectory *> &current,
                                              const std::vector<const Motion *> &, const Deadline &deadline) override {
    // calls_[robots[0]] is only touched by calls for its group: no two run at once.
    unsigned &calls = calls_[static_cast<size_t>(robots.front())];
    // At the root a robot must get a trajectory: new seeds until the deadline.
    do {
      const unsigned seed = seed_ + 104729u * static_cast<unsigned>(robots.front()) + 7919u * calls++;
      if (auto t = planRrt(inst_, robots, constraints, seed, deadline, counters_))
        return t;
    } while (current.empty() && !deadline.expired());
    return std::nullopt;
  }

  nlohmann::json stats() const override { return counters_.toJson(); }

private:
  const Instance &inst_;
  unsigned seed_;
  Counters counters_;
  std::vector<unsigned> calls_;
};

class KcbsPlanner final : public Planner {
public:
  std::string name() const override { return "kcbs"; }

  PlanResult solve(const Instance &inst, const PlanOptions &opts) override {
    const Stopwatch clock;
    CbsOptions o;
    o.deadline = Deadline(std::max(0.05, opts.timeLimit - 0.2), opts.cancel);
    o.threads = resolveThreads(opts.threads);
    o.mergeBound = opts.mergeBound;
    o.focal = opts.focal;
    o.bypass = true;
    o.name = name();
    o.onExpand = [&](const std::string &line) { reportProgress(opts, clock.seconds(), "node", -1.0, line); };
    const auto low = makeKcbsLowLevel(inst, opts.kcbsLowLevel, opts.seed);
    CbsResult r = searchConstraintTree(inst, *low, o);
    PlanResult res;
    res.solution.solved = r.success;
    res.solution.result = std::move(r.trajs);
    res.stats = r.stats.toJson();
    res.stats.update(low->stats());
    res.stats["low_level"] = opts.kcbsLowLevel;
    res.stats["merge_bound"] = opts.mergeBound;
    res.stats["status"] = r.status;
    res.stats["phases"] = {{"low_level", r.stats.lowLevelSeconds}, {"conflicts", r.stats.conflictSeconds}};
    finalizeResult(inst, name(), clock.seconds(), res);
    return res;
  }
};

} // namespace

std::unique_ptr<Planner> makeKcbsPlanner() { return std::make_unique<KcbsPlanner>(); }

std::unique_ptr<LowLevel> makeKcbsLowLevel(const Instance &inst, const std::string &kind, unsigned seed) {
  if (kind == "rrt")
    return std::make_unique<RrtLowLevel>(inst, seed);
  if (kind == "sipp")
    return std::make_unique<TreeSippLowLevel>(inst, seed);
  throw std::invalid_argument("unknown K-CBS low level '" + kind + "'");
}

} // namespace karc
