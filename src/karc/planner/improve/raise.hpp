// Priority raise of the robot that sets the makespan (docs/improve.md, "The makespan robot
// raised"): in a plan that improvement can no longer shorten, the last robot to arrive is
// often held by robots that the planner ordered before it, and planning it again among
// all of them (replan.hpp) cannot free it. Here it is planned first, as the priority
// raise of prioritised planning (Bennewitz, Burgard and Thrun, "Finding and optimizing
// solvable priority schemes for decoupled path planning techniques for teams of mobile
// robots", 2002): among every robot except those in the way of its plan alone, which are
// then planned again after it, in index order, among the plan as it stands. One of those
// that finds no plan after it keeps its trajectory, and the raise starts again without it.
#pragma once

#include "karc/core/guide_path.hpp"
#include "karc/core/instance.hpp"
#include "karc/core/trajectory.hpp"
#include "karc/util/deadline.hpp"

#include <optional>
#include <vector>

namespace karc {

struct RaisedPlan {
  Solution solution;               ///< valid for the instance (the checker accepted it)
  std::vector<int> replannedAfter; ///< the robots in the way, planned again after it
};

/// The robot that sets `sol`'s makespan (the longest duration; ties: the lowest index).
int makespanRobot(const Solution &sol);

/// `sol` (valid for `inst`) with robot `robot` planned first, from its guide path: its plan
/// alone, when shorter than its trajectory in `sol`, tells which robots are in its way; it
/// is planned among the others, those left out, and they are planned again after it among
/// the plan as it stands, each from its own guide (guides[i]; one a robot), in its corridor
/// or else along a timed route through the whole workspace. One that finds neither keeps
/// its trajectory and joins the others `robot` is planned among, and the raise starts
/// again over the rest. Nullopt when its plan alone is not shorter, when nobody is in its
/// way, when a guide is missing, when `robot` finds no shorter plan, when no robot in its
/// way is left, or when the checker refuses the plan (why: on -vv). Serial: the answer
/// depends on the plan alone.
std::optional<RaisedPlan> raisePriority(const Instance &inst, const Solution &sol, int robot,
                                        const std::vector<std::optional<GuidePath>> &guides, double beta,
                                        const Deadline &deadline);

} // namespace karc
