// Prioritised trajectory optimisation (K-ARC paper, Sec. IV-C, first solver of the
// hierarchy; also the `prioritized-opt` planner): robots in a priority order, each by
// the free-time optimiser (Eq. 2) with the trajectories of the robots before it as moving
// keep-outs. Among keep-outs the warm start is a timed corridor guide along the robot's
// guide (engine/guide/corridor) and dt is fixed to its clock; without any, the guide itself.
#pragma once

#include "karc/engine/optimize/optimizer.hpp"

#include <functional>
#include <future>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace karc {

/// Largest optimiser problem (steps per robot) a priority order attempts in one piece;
/// a longer timed warm start (PrioritizedProblem::horizonSteps) is optimised in pieces.
inline constexpr int kMaxPrioritizedSteps = 600;

/// Steps each piece of a timed warm start longer than kMaxPrioritizedSteps keeps
/// (followRoute, routes.hpp): the routes level's piece (KarcParams::routePieceSteps).
inline constexpr int kPrioritizedPieceSteps = 200;

/// Why a priority order failed (PrioritizedResult::failure).
enum class PrioritizedFailure {
  None,
  GoalTaken,    ///< a robot's timed warm start found its goal region taken for good
  NoWarmStart,  ///< no timed warm start in the corridor for some other reason
  TooManySteps, ///< a robot would need more than kMaxPrioritizedSteps in one piece
  Optimizer,    ///< the optimiser found no valid trajectory for a robot
  TimeLimit,    ///< the deadline passed
};

struct PrioritizedProblem {
  const Environment *env = nullptr;
  std::vector<RobotQuery> robots;
  std::vector<std::vector<Vec>> warm; ///< warm-start states per robot
  std::vector<int> steps;             ///< optimiser steps T per robot
  std::vector<double> warmDt;         ///< warm-start dt per robot (0: optimiser default)
  double t0 = 0.0;                    ///< absolute start time of every robot
  std::vector<Motion> keepOuts;       ///< fixed trajectories of robots outside the group
  /// Keep-outs only during their own time span (CBS constraints, spanKeepOuts): the timed
  /// warm start keeps clear of them then, the optimiser through their timed discs.
  std::vector<Motion> passing;
  std::vector<int> order; ///< priority order (indices into robots)
  double margin = kKeepOutMargin;
  double beta = kDefaultEffortWeight; ///< OptimizeProblem::beta of every robot
  bool restAtEnd = false;             ///< every robot ends at rest (OptimizeProblem::restAtEnd)
  /// Longest timed warm start in optimiser steps (the corridor search's horizon is half of
  /// it); >= kMaxPrioritizedSteps. Beyond kMaxPrioritizedSteps a robot's timed warm start
  /// is optimised in pieces of kPrioritizedPieceSteps (K-ARC sets it where the keep-outs
  /// move on for longer: docs/karc.md, "Algorithm", step 5).
  int horizonSteps = kMaxPrioritizedSteps;
  Deadline deadline = Deadline::never();
};

struct PrioritizedResult {
  bool success = false;
  std::vector<Trajectory> trajs; ///< per robot (in the problem's robot order)
  int failedRobot = -1;
  PrioritizedFailure failure = PrioritizedFailure::None;
  std::string status; ///< what failed, for people
  int optimizations = 0;
  int timedWarmStarts = 0; ///< warm starts replaced by a corridor search (engine/guide/corridor)
};

/// Optimiser steps T for a warm start of `warmStates` states at the guide's pace: 30% more
/// time plus slack to accelerate (more for models with velocity states), at least 8.
int stepsForWarmStart(const Model &model, size_t warmStates);

/// Robot results of priority-order prefixes, shared by several orders of one problem:
/// robot order[j]'s result depends only on order[0..j] (and the problem), so orders with
/// a common prefix compute it once; a second asker waits for the first. Thread-safe.
/// Results do not depend on which order asked first, so neither does any answer.
class OrderMemo {
public:
  struct Entry {
    std::optional<Trajectory> traj; ///< nullopt: the robot failed, see failure and status
    PrioritizedFailure failure = PrioritizedFailure::None;
    std::string status;
    int optimizations = 0, timedWarmStarts = 0;
    /// Computed by an order that was called off meanwhile (Deadline::stopped): maybe cut
    /// short, so another asker computes it again.
    bool stopped = false;
  };
  /// The entry of `prefix`, from `compute` the first time it is asked for, or again where
  /// the first computation was called off (`computed` says whether this call computed it).
  Entry get(const std::vector<int> &prefix, const std::function<Entry()> &compute, bool &computed);

private:
  std::mutex mutex_;
  std::map<std::vector<int>, std::shared_future<Entry>> entries_;
};

/// One priority order; with a memo, prefixes other orders already solved are reused
/// (PrioritizedResult::optimizations then counts only the work this call did).
PrioritizedResult prioritizedOptimize(const PrioritizedProblem &p, OrderMemo *memo = nullptr);

/// One robot among `keepOuts` from t0, warm-started from `warm` (its guide states, the first
/// its start), as robot 0 of a one-robot prioritizedOptimize with effort weight `beta`:
/// its whole result (why it failed, the optimiser runs).
PrioritizedResult optimizeOne(const Environment &env, const RobotQuery &q, std::vector<Vec> warm,
                              const std::vector<Motion> &keepOuts, double t0, double beta, bool restAtEnd,
                              const Deadline &deadline);

/// optimizeOne's trajectory; nullopt when it finds nothing.
std::optional<Trajectory> optimizeOneAmong(const Environment &env, const RobotQuery &q, std::vector<Vec> warm,
                                           const std::vector<Motion> &keepOuts, double t0, double beta, bool restAtEnd,
                                           const Deadline &deadline);

} // namespace karc
