// What a planner is asked (PlanOptions) and what it answers (PlanResult); the Planner
// interface itself is planner/planner.hpp.
#pragma once

#include "karc/core/guide_path.hpp"
#include "karc/core/trajectory.hpp"

#include <atomic>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace karc {

/// A planner's report of where its run stands (PlanOptions::progress; docs/library.md lists
/// each planner's phases).
struct PlanProgress {
  std::string phase;      ///< what just finished: "guides", "segment", "robot", "order", "node"
  double elapsed = 0.0;   ///< seconds since solve() began
  double fraction = -1.0; ///< share of the run's work done, in [0, 1]; -1 when the planner cannot tell
  std::string message;    ///< one line, as `karc plan --verbose` prints it
};

/// Default weight of the control effort against time in the trajectory optimiser's
/// objective (OptimizeProblem::beta; docs/optimizer.md, "Objective").
inline constexpr double kDefaultEffortWeight = 1.0;

/// Default rounds of anytime improvement after the first solution (PlanOptions::improveRounds;
/// docs/improve.md): on the 32-robot open cross they take K-ARC's cost from 1.20x and 1.35x
/// free flow (unicycle1, unicycle2) to 1.12x and 1.14x (docs/results.md, "Anytime
/// improvement by default").
inline constexpr int kDefaultImproveRounds = 8;

struct PlanOptions {
  double timeLimit = 600.0; ///< wall-clock seconds
  unsigned seed = 0;
  int threads = 0;  ///< 0: all cores
  int segments = 0; ///< K-ARC's m; 0: the planner's default
  /// K-ARC's guide paths (docs/karc.md, "Coordinated guides"): "independent", each robot
  /// planned alone (the K-ARC paper's Alg. 1), or "coordinated", then made kinematically
  /// conflict-free by prioritised timing (the paper's design choice 1).
  std::string guides = "independent";
  /// K-ARC's segments: "count", m pieces of equal length on every guide (Alg. 1), or
  /// "time", m pieces of equal duration on the guides' common clock (design choice 2).
  std::string segmentBy = "count";
  /// K-CBS's low level: "sipp" (kept RRT trees queried with SIPP, the K-ARC paper's) or
  /// "rrt" (a new kinodynamic RRT among the constraints per replan, the original K-CBS).
  std::string kcbsLowLevel = "sipp";
  int mergeBound = 0; ///< K-CBS: merge a pair after this many conflicts between them (>= 0; 0: never)
  /// K-CBS, CB-MPC (>= 1): expand, among the constraint-tree nodes of cost at most this
  /// times the least, the one with the fewest conflicting pairs; 1: plain best-first CBS.
  double focal = 1.0;
  /// When set, the run stops as at its time limit once `*cancel` is true (set from any
  /// thread); the result is then the planner's answer so far (usually unsolved).
  const std::atomic<bool> *cancel = nullptr;
  /// When set, called at the planner's milestones, always on the thread that called
  /// solve() and one call at a time (never from its worker threads); the run waits for it,
  /// so it should return quickly. It may set `*cancel`.
  std::function<void(const PlanProgress &)> progress;
  /// Trajectory optimiser's effort weight beta in [0, 100] (OptimizeProblem::beta):
  /// 0 plans for time alone, larger values trade time for smoother, slower motions.
  double effortWeight = kDefaultEffortWeight;
  /// Rounds of anytime improvement after the first solution (planAndImprove,
  /// planner/improve/improve.hpp), 0 to 100; 0: the first solution as it is.
  int improveRounds = kDefaultImproveRounds;
  /// K-ARC: re-optimise the members of every subproblem an RRT level solved, among the
  /// others, before splicing (docs/karc.md, step 5): 9-28% lower cost on the large teams,
  /// the same teams solved (docs/results.md, "Timed corridor by safe intervals").
  bool shortenRrt = true;
  /// K-ARC: once the plan is assembled, plan its slowest robots again among the others,
  /// largest excess over their guide at top speed first (replanSlowest,
  /// planner/improve/replan.hpp; docs/karc.md, step 8).
  bool replanSlowest = true;
};

/// What planners call at a milestone: opts.progress, when set, with these values.
inline void reportProgress(const PlanOptions &opts, double elapsed, const char *phase, double fraction,
                           const std::string &message) {
  if (opts.progress)
    opts.progress(PlanProgress{phase, elapsed, fraction, message});
}

struct PlanResult {
  /// solved is true only when the checker accepted the trajectories.
  Solution solution;
  /// Planner statistics: at least runtime, solved, cost, makespan, phases (seconds per phase).
  nlohmann::json stats;
  /// Robot i's single-robot guide path as planGuides (engine/guide/guide.hpp) plans it with
  /// the run's seed, one a robot, when the planner planned them (K-ARC; with
  /// PlanOptions::guides "coordinated", as coordinated); else empty.
  /// planAndImprove hands them to improveSolution (ImproveOptions::guides).
  std::vector<GuidePath> guides;
};

} // namespace karc
