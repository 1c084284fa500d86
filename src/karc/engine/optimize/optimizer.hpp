// Free-time trajectory optimisation for one robot, the K-ARC paper's Eq. 2:
//   min  sum_k dt (1 + beta |v_k|^2), v_k = u_k / S the bound-normalised controls
//   s.t. x_0 = start, |x_T - goal| <= tol (angles wrapped), x_{k+1} = x_k + f(x_k, u_k) dt,
//        control and state bounds, dt in [dtMin, dtMax], obstacle clearance,
//        clearance from other robots' fixed trajectories (keep-outs) at t0 + k dt,
//        clearance from (configuration, time interval) keep-outs.
// Solved with IPOPT through its TNLP interface with sparse exact derivatives.
#pragma once

#include "karc/check/motion.hpp"
#include "karc/core/keep_out.hpp"
#include "karc/core/plan.hpp"
#include "karc/core/query.hpp"
#include "karc/geometry/environment.hpp"
#include "karc/util/deadline.hpp"

#include <string>
#include <vector>

namespace karc {

/// Problems larger than this are refused before IPOPT starts (status "too large: ..."):
/// the analysis of the KKT matrix, which no deadline interrupts, and its memory grow with
/// the problem; at these sizes it takes well under a second (docs/optimizer.md).
inline constexpr int kMaxOptimizeSteps = 2000;
inline constexpr size_t kMaxClearanceRows = 20000;

struct OptimizeProblem {
  const Environment *env = nullptr;
  RobotQuery query;    ///< model, radius, start, goal, goal tolerance
  int steps = 50;      ///< T: number of controls
  double t0 = 0.0;     ///< absolute time of x_0 (keep-outs are in absolute time)
  double dtMin = 0.01; ///< dtMin == dtMax fixes the duration
  double dtMax = kMaxStepDuration;
  double beta = kDefaultEffortWeight; ///< effort weight, >= 0
  /// Warm start: states (T+1 of them, or any number: resampled to T+1) and optional
  /// controls (T) and dt. Typically the time-parameterised guide path.
  std::vector<Vec> warmStates;
  std::vector<Vec> warmControls;
  double warmDt = 0.0; ///< 0: from the warm states' own timing or dtMax
  /// Other robots' fixed trajectories to keep clear of (Motion::radius is theirs).
  std::vector<Motion> keepOuts;
  /// Discs/spheres to keep clear of during their time intervals (t1 finite).
  std::vector<KeepOut> timedKeepOuts;
  /// Extra clearance the optimiser asks for beyond r_i + r_j and obstacle contact, so
  /// that the checker's exact continuous-time tests pass.
  double margin = kKeepOutMargin;
  int maxIterations = 300;
  /// Where IPOPT asks for more pivot accuracy than KktSolver's static order gives, go on
  /// with MUMPS (true) or end the solve, failed (false: a work bound for callers that can do
  /// without the answer, such as the anytime improvement, where such solves ran for seconds
  /// to a minute and none succeeded; docs/optimizer.md). Without KktSolver: no effect.
  bool accuracyFallback = true;
  /// End exactly at rest (Model::restIndices of x_T zero), so that the model can hold the
  /// last state (Model::holdControl). The replay's rounding residue in those components
  /// (below 1e-7) is set to zero: the last step is then Euler to within 1e-7, not bit for bit.
  bool restAtEnd = false;
  /// For a footprint that is not one disc: shrink the keep-outs' discs where they overlap
  /// its own discs at its start or goal (keepOutDiscs, check/motion.hpp; docs/optimizer.md)
  /// and, when any was shrunk (OptimizeResult::shrunkAtRest), judge the keep-outs by their
  /// exact footprints where the cover discs meet (firstFootprintConflict). Off, or a disc
  /// robot: the cover discs throughout.
  bool shrinkAtRest = false;
  /// The trajectory is a piece that another one continues (routes.hpp): clearance from the
  /// keep-outs is judged over its own span only, not with the robot standing at its end.
  bool continued = false;
  Deadline deadline = Deadline::never();
};

struct OptimizeResult {
  /// True only when the trajectory passes checkTrajectory and checkKeepOuts.
  bool success = false;
  Trajectory traj; ///< T+1 states, T controls, T equal durations
  double dt = 0.0;
  double objective = 0.0;
  int iterations = 0;
  std::string status; ///< IPOPT's status or the checker's first complaint
  double seconds = 0.0;
  bool shrunkAtRest = false; ///< some keep-out disc was shrunk (OptimizeProblem::shrinkAtRest)
};

OptimizeResult optimizeTrajectory(const OptimizeProblem &problem);

} // namespace karc
