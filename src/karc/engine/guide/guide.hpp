// Kinematic guide paths (K-ARC Alg. 1 lines 2-5): collision-free footprint paths from
// start to goal that ignore dynamics and (for the single-robot version) other robots,
// planned with OMPL's geometric planners, simplified, and time-parameterised at the
// model's cruise speed into a state sequence with a fixed step (headings and
// velocities filled in where the model has them), usable as optimiser warm starts.
#pragma once

#include "karc/core/guide_path.hpp"
#include "karc/core/query.hpp"
#include "karc/geometry/environment.hpp"
#include "karc/util/deadline.hpp"

#include <optional>
#include <vector>

namespace karc {

struct GuideOptions {
  unsigned seed = 0;
  double dt = kMaxStepDuration; ///< time step of the parameterisation
  double clearance = 0.05;      ///< extra obstacle clearance beyond the footprint radius
  Deadline deadline = Deadline(1.0);
  /// RRT-Connect iterations at most (0: until the deadline).
  int maxIterations = 0;
};

/// One robot, ignoring the others. nullopt when no path was found in time.
std::optional<GuidePath> planGuide(const Environment &env, const RobotQuery &q, const GuideOptions &opt);

/// One guide per robot of the instance (planGuide), in parallel on `threads` threads (0: all
/// cores); robot i uses seed `seed * 7919 + i`, so the paths do not depend on the thread count.
std::vector<std::optional<GuidePath>> planGuides(const Instance &inst, unsigned seed, const Deadline &deadline,
                                                 int threads);

/// Several robots together (a group planner: geometric planning in the product of their
/// position spaces with robot-robot clearance), each path time-parameterised on a
/// common clock so that they do not collide kinematically. RRT-Connect ends at
/// opt.deadline or after opt.maxIterations iterations, whichever comes first.
std::optional<std::vector<GuidePath>> planGroupGuide(const Environment &env, const std::vector<RobotQuery> &qs,
                                                     const GuideOptions &opt);

} // namespace karc
