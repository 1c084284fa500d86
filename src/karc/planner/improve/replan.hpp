// The slowest robots of a valid plan planned again (docs/improve.md, "The slowest first"):
// a robot that takes much longer than its guide path at top speed (a detour of an RRT-level
// answer, a long creep in front of a crossing) is planned from its start to its goal among
// the others' current trajectories as K-ARC's prioritised level plans one robot: its guide
// timed around them by the corridor search, then optimised. The longest excess goes first,
// so that what sets the makespan is planned against the plan it must fit.
#pragma once

#include "karc/check/motion.hpp"
#include "karc/core/instance.hpp"
#include "karc/core/trajectory.hpp"
#include "karc/engine/guide/guide.hpp"
#include "karc/util/deadline.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace karc {

/// Robot i planned again from `guide` among `others` (timed corridor warm start, then the
/// free-time optimiser with effort weight `beta`); nullopt when that finds nothing (and
/// why in `why`, when given).
std::optional<Trajectory> replanRobot(const Instance &inst, int i, const GuidePath &guide,
                                      const std::vector<Motion> &others, double beta, const Deadline &deadline,
                                      std::string *why = nullptr);

/// The trajectories of `sol` other than robot i's, as its keep-outs.
std::vector<Motion> othersOf(const Instance &inst, const Solution &sol, int i);

struct ReplanOptions {
  double effortWeight = 1.0; ///< the optimiser's beta
  /// A robot is planned again when its duration exceeds `ratio` times its guide's length at
  /// top speed; >= 1.
  double ratio = 1.1;
  /// Passes over the slow robots; a pass that shortens nobody ends them; >= 0. A robot
  /// already planned is planned again only when a robot that passed within `activeDistance`
  /// (m) of what it planned then has changed since (one of its active keep-outs); >= 0.
  int passes = 2;
  double activeDistance = 1.0;
  /// Robots planned at a time against the same plan (in parallel on `threads`), then
  /// accepted in order; fixed, so that the answer does not depend on the thread count; >= 1.
  int batch = 4;
  int threads = 0; ///< 0: all cores
  Deadline deadline = Deadline::never();
  double clockOffset = 0.0; ///< added to the times of costOverTime (time already spent planning)
};

struct ReplanStats {
  int attempts = 0;   ///< robots planned again
  int accepted = 0;   ///< of those, kept (shorter, and the checker accepts the plan with it)
  int skipped = 0;    ///< slow robots not planned again: nothing near what they planned changed
  double saved = 0.0; ///< seconds taken out of the plan's cost
  /// (seconds since the start, cost) after each batch that kept a change.
  std::vector<std::pair<double, double>> costOverTime;
};

/// Plans the slow robots of `sol` (valid for `inst`) again, largest excess over
/// guides[i].length / v_max first, and keeps a new trajectory when it is shorter and the
/// checker accepts the plan with it; `sol` stays valid and its cost never rises.
ReplanStats replanSlowest(const Instance &inst, Solution &sol, const std::vector<GuidePath> &guides,
                          const ReplanOptions &opts);

} // namespace karc
