// The constraint tree's node storage (constraint_tree.cpp's search holds one Node per
// generated node): trajectories packed in flat arrays, each robot's planned path with the
// motion the conflict search reads, and a node's first conflict of every pair of robots.
#pragma once

#include "karc/check/motion.hpp"
#include "karc/core/instance.hpp"
#include "karc/core/trajectory.hpp"
#include "karc/planner/cbs/constraint_tree.hpp"

#include <memory>
#include <optional>
#include <vector>

namespace karc::cbs {

/// A trajectory in three flat arrays. A search holds one per generated node, and a Trajectory
/// is two heap blocks per step: freeing tens of thousands of them after the search's deadline
/// ended long K-CBS runs seconds past their time limit.
class PackedTrajectory {
public:
  explicit PackedTrajectory(const Trajectory &t);
  double duration() const { return duration_; }
  Trajectory unpack() const;

private:
  Eigen::Index stateDim_, actionDim_;
  std::vector<double> states_, actions_, durations_;
  double duration_;
};

/// One robot's trajectory in a node, shared by the nodes that did not replan it.
struct Planned {
  PackedTrajectory traj;
  Motion motion; ///< with the cover discs of a footprint that is not one disc
  const Model *model = nullptr;
  Footprint footprint; ///< what the checker tests
};
using PlannedPtr = std::shared_ptr<const Planned>;

/// Robot `robot` of `inst` planned along `t`.
PlannedPtr plannedOf(const Instance &inst, int robot, const Trajectory &t);

struct Node {
  int parent = -1;
  double cost = 0.0;
  std::vector<PlannedPtr> paths;
  std::vector<int> group;                  ///< per robot: the smallest robot of its group
  std::shared_ptr<const Constraint> added; ///< the constraint this node adds (none: root, merge)
  std::vector<Conflict> conflicts;         ///< the first conflict of every pair in conflict, by pair
  std::optional<Conflict> conflict;        ///< the earliest of them (ties: the lowest pair)
  int constraints = 0;                     ///< on the replanned robots, for the stats
};

/// The first conflict of every pair of robots, sorted by pair; pairs of robots not marked in
/// `changed` are taken from `inherited` (their trajectories are the parent's).
std::vector<Conflict> pairConflicts(const std::vector<PlannedPtr> &paths, const std::vector<char> &changed,
                                    const std::vector<Conflict> &inherited);

/// The earliest of `conflicts` (sorted by pair: of equal times, the lowest pair).
std::optional<Conflict> earliest(const std::vector<Conflict> &conflicts);

/// The sum of the trajectories' durations.
double costOf(const std::vector<PlannedPtr> &paths);

} // namespace karc::cbs
