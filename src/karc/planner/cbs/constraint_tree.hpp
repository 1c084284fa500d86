// The high level shared by the K-ARC paper's baselines K-CBS and CB-MPC (K-ARC paper,
// Sec. V-A "Experiment Setup"): Conflict-Based Search (Sharon, Stern, Felner, Sturtevant,
// "Conflict-based search for optimal multi-agent pathfinding", AIJ 2015, Sec. 4) over
// continuous time. A constraint-tree node holds one trajectory per robot; it is expanded
// best-first on the sum of trajectory durations; its conflict is the first inter-robot
// conflict of its trajectories (the checker's exact continuous-time firstConflict); its two
// children each constrain one of the two robots to keep clear of the other's motion over the
// conflict's time interval, and replan that robot with the low level. With a merge bound,
// a pair that has conflicted that many times is merged into one composite robot (MA-CBS,
// Sharon et al. 2012, as K-CBS uses it: Kottinger, Almagor, Lahijanian, IROS 2022, Sec. IV).
#pragma once

#include "karc/check/motion.hpp"
#include "karc/core/instance.hpp"
#include "karc/core/keep_out.hpp"
#include "karc/util/deadline.hpp"

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace karc {

/// Robot `robot` must keep its footprint clear of `keepOut` (robot `other`'s motion over a
/// conflict's time interval, with that robot's radius) during [keepOut.start(), keepOut.end()],
/// and only then.
struct Constraint {
  int robot = -1;
  int other = -1;
  Motion keepOut;
};

/// Seconds a constraint reaches beyond the conflict: from `kConstraintPad` before the first
/// overlap to `kConstraintPad` after the footprints separate again. Shorter constraints let
/// the replanned robot slip just past the interval into the same encounter again.
inline constexpr double kConstraintPad = 1.5;

/// The constraint robot `robot` gets from conflict `c` with robot `other`, whose motion
/// (as the checker sees it) is `otherMotion`; `robotMotion` is its own.
Constraint constraintFor(int robot, const Motion &robotMotion, int other, const Motion &otherMotion, const Conflict &c);

/// The constraint as discs over time intervals (spanKeepOuts of its keep-out).
std::vector<KeepOut> constraintDiscs(const Constraint &c);

/// The low level of the search: plans a group of robots (one, or several merged) clear of
/// their constraints.
class LowLevel {
public:
  virtual ~LowLevel() = default;
  /// Trajectories for `robots` (in that order), robot r clear of the constraints with
  /// robot == r among `constraints`, and with several robots collision-free among
  /// themselves; `current` holds their trajectories in the node being expanded (empty at
  /// the root) and `others` the motions of the node's other robots (empty at the root),
  /// which a low level may try to keep clear of too (CBS's conflict avoidance). nullopt when
  /// none is found before the deadline. Called concurrently only for disjoint groups; what
  /// a call returns may depend on earlier calls for the same robots (a kept tree), never on
  /// calls for others.
  virtual std::optional<std::vector<Trajectory>> plan(const std::vector<int> &robots,
                                                      const std::vector<const Constraint *> &constraints,
                                                      const std::vector<const Trajectory *> &current,
                                                      const std::vector<const Motion *> &others,
                                                      const Deadline &deadline) = 0;
  /// The low level's own counters for the planner's stats.
  virtual nlohmann::json stats() const { return nlohmann::json::object(); }
};

struct CbsOptions {
  Deadline deadline = Deadline::never();
  int threads = 1;    ///< the two children of a node are replanned in parallel (and the root's robots)
  int mergeBound = 0; ///< merge a pair after this many conflicts between them; 0: never
  /// >= 1. The next node expanded is, among the open nodes whose cost is at most `focal`
  /// times the least, the one with the fewest pairs of robots in conflict (the focal list of
  /// ECBS, Barer, Sharon, Stern, Felner 2014); 1: plain best-first CBS.
  double focal = 1.0;
  /// Bypass (Boyarski, Felner, Sharon, Stern, "Don't split, try to work around it",
  /// IJCAI 2015): when a child costs no more than its parent and has fewer pairs of robots
  /// in conflict, the parent takes the child's trajectories (they keep all of the parent's
  /// constraints) and goes back into the open list, instead of splitting.
  bool bypass = false;
  std::string name = "cbs"; ///< prefix of the progress lines (logged at Info)
  /// When set, called with a progress line after each node with a conflict is expanded,
  /// on the thread that called searchConstraintTree.
  std::function<void(const std::string &line)> onExpand;
};

struct CbsStats {
  int expanded = 0;           ///< constraint-tree nodes expanded (the solution node included)
  int generated = 0;          ///< nodes created (the root included)
  int conflictsFound = 0;     ///< expanded nodes with a conflict
  int conflictsResolved = 0;  ///< children whose constrained robot was replanned
  int lowLevelCalls = 0;      ///< low-level plans (one per robot at the root, one per child)
  int lowLevelFailures = 0;   ///< of which found nothing
  int merges = 0;             ///< merged children created
  int bypasses = 0;           ///< expansions that took a child's trajectories instead of splitting
  double lowLevelSeconds = 0; ///< in the low level, summed over threads
  double conflictSeconds = 0; ///< in the first-conflict search
  int maxConstraints = 0;     ///< most constraints on one robot in a generated node
  nlohmann::json toJson() const;
};

struct CbsResult {
  bool success = false;
  std::vector<Trajectory> trajs;
  CbsStats stats;
  std::string status; ///< "solved", "time limit", "root: robot R has no trajectory", "tree exhausted"
};

/// Conflict-based search with `low` as the low level. Deterministic: nodes are chosen by
/// (cost, conflicts, creation index), children are created in a fixed order, and the result
/// depends on the thread count only where the deadline cuts a low-level call short.
CbsResult searchConstraintTree(const Instance &inst, LowLevel &low, const CbsOptions &opt);

} // namespace karc
