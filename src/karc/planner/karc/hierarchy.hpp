// K-ARC's solver hierarchy (the K-ARC paper, Alg. 2 lines 3-8): solvers for one
// subproblem, tried cheapest first until one solves it. Each level is a
// SubproblemSolver; the baselines' solvers and new levels plug in here.
#pragma once

#include "karc/check/motion.hpp"
#include "karc/core/plan.hpp"
#include "karc/core/query.hpp"
#include "karc/planner/karc/params.hpp"
#include "karc/util/deadline.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace karc {

/// Some robots over one window among the others' fixed motions.
struct Subproblem {
  const Environment *env = nullptr;
  std::vector<RobotQuery> robots;               ///< each member from its window start to its (sub-)goal region
  std::vector<std::vector<Vec>> guides;         ///< each member's guide states over the window, from its start
  double t0 = 0.0;                              ///< absolute start time of every member
  std::vector<Motion> keepOuts;                 ///< the robots outside the subproblem
  bool restAtEnd = false;                       ///< members end at rest (below the last segment)
  double effortWeight = kDefaultEffortWeight;   ///< the optimiser's beta (PlanOptions::effortWeight)
  unsigned seed = 0;                            ///< the subproblem's seed
  double scale = 1.0;                           ///< budget multiplier (KarcParams::scaleGrowth)
  int threads = 1;                              ///< worker threads a level may use
  Deadline deadline = Deadline::never();        ///< the run's deadline; levels take budgets within it
  std::function<void(const std::string &)> log; ///< detail lines (may be empty)
};

struct LevelResult {
  enum class Outcome {
    Solved,
    Failed,   ///< try the next level
    Hopeless, ///< no level can solve it (e.g. a goal region taken for good): adapt at once
  };
  Outcome outcome = Outcome::Failed;
  std::vector<Trajectory> trajs; ///< per member when solved
  int optimizations = 0;         ///< optimiser runs (KarcStats)
  int timedWarmStarts = 0;
  /// The level's wall-clock budget (or one within it) passed before it ended on its own.
  bool budgetReached = false;
  /// The members cannot reach their window's goal regions through the whole workspace from
  /// where they start (the routes level): adapt to the whole problem rather than by one
  /// segment.
  bool blocked = false;
};

class SubproblemSolver {
public:
  virtual ~SubproblemSolver() = default;
  /// Name in the stats' solved_by.
  virtual std::string name() const = 0;
  /// Its answers wander (a sampling level): shortened before splicing (shortenMembers).
  virtual bool wanders() const { return false; }
  virtual LevelResult solve(const Subproblem &sp) = 0;
};

using Hierarchy = std::vector<std::unique_ptr<SubproblemSolver>>;

/// K-ARC's five levels: prioritized-opt, give-way (give_way.hpp), decoupled-rrt,
/// composite-rrt, routes (hierarchy.cpp).
Hierarchy defaultHierarchy(const KarcParams &params);

struct HierarchyResult {
  int level = -1; ///< the level that solved it, or -1
  bool hopeless = false;
  bool blocked = false;            ///< some level found it blocked (LevelResult::blocked)
  std::vector<int> budgetsReached; ///< per level tried: 1 when LevelResult::budgetReached
  std::vector<Trajectory> trajs;
  int optimizations = 0, timedWarmStarts = 0;
};

/// Levels in order until one solves the subproblem or finds it hopeless.
HierarchyResult solveWithHierarchy(const Hierarchy &levels, const Subproblem &sp);

/// An RRT level's answer wanders (loops around the workspace for a short trip): each member
/// in turn is optimised again among everything else (the keep-outs and the other members'
/// current trajectories), warm-started from its guide by a timed corridor search, and the
/// result replaces its trajectory where it is shorter. Each optimisation gets `budget`
/// seconds within sp.deadline. Returns the number of members shortened; `saved` adds the
/// seconds of trajectory duration saved, `reached` the members whose budget passed.
int shortenMembers(const Subproblem &sp, std::vector<Trajectory> &trajs, double budget, double &saved, int &reached);

/// Priority orders of the prioritised level for k robots: all permutations up to
/// maxPermutedGroup robots, else rotations of the index order and of its reverse
/// (maxOrders in all); listed so that the orders of a batch start with different robots
/// (the first robot's result, shared through the OrderMemo, is the common failure).
std::vector<std::vector<int>> priorityOrders(size_t k, const KarcParams &params);

} // namespace karc
