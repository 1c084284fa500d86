// Waits cut out of a valid plan (docs/improve.md, "Waits"): a robot that stands still
// (a run of steps whose state does not change, as K-ARC's synchronous windows leave at
// sub-goals) goes on as soon as the others allow. Each wait is cut wholly or in part
// where the robot's earlier motion stays clear of every other robot, tested exactly in
// continuous time by the checker's own conflict routine on the robots' covering discs
// (which contain every footprint, as the planners assume); the states and controls that
// remain are unchanged, so dynamics, bounds and obstacles stay as the checker accepted them.
#pragma once

#include "karc/core/instance.hpp"
#include "karc/core/trajectory.hpp"
#include "karc/util/deadline.hpp"

namespace karc {

struct WaitStats {
  int cut = 0;        ///< waits shortened or removed
  double saved = 0.0; ///< seconds taken out of the plan's cost
};

/// Cuts waits out of `sol` (valid for `inst`) in place: robot after robot in index order,
/// every wait from the first to the last, the longest cut of (all, 3/4, 1/2, 1/4) of its
/// steps that keeps the robot clear of all others; rounds repeat while one cuts anything
/// (at most `maxRounds`) and until `deadline`. Serial, so the answer depends on nothing but
/// the plan; `sol` stays valid and its cost never rises.
WaitStats cutWaits(const Instance &inst, Solution &sol, int maxRounds = 4,
                   const Deadline &deadline = Deadline::never());

} // namespace karc
