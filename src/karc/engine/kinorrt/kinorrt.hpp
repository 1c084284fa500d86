// Kinodynamic RRT with OMPL's control module (LaValle & Kuffner 2001): the robot model
// as StatePropagator applying explicit Euler steps of exactly dt = 0.1 s, a goal region
// with the problem's tolerance, a validity checker for workspace and obstacles, and
// time-indexed moving obstacles (other robots' fixed trajectories). With several robots
// it plans in the product of their state spaces with inter-robot clearance checked
// between steps too (the "composite" / naive coupled adaptation).
#pragma once

#include "karc/check/motion.hpp"
#include "karc/core/query.hpp"
#include "karc/geometry/environment.hpp"
#include "karc/util/deadline.hpp"

#include <memory>
#include <vector>

namespace karc {

/// A moving obstacle that exists only during [motion.start(), motion.end()] (a CBS constraint:
/// another robot's motion over a conflict's time interval), for one robot or all of them.
struct BoundedKeepOut {
  Motion motion;
  int robot = -1; ///< index into KinoRrtProblem::robots; -1: every robot
};

struct KinoRrtProblem {
  const Environment *env = nullptr;
  std::vector<RobotQuery> robots; ///< one: single robot; several: composite
  double t0 = 0.0;                ///< absolute time of the starts
  std::vector<Motion> keepOuts;   ///< moving obstacles in absolute time
  std::vector<BoundedKeepOut> boundedKeepOuts;
  /// When set, a robot may only end at its goal if no keep-out passes within clearance of that spot
  /// at any later time (a finished robot stays where it is).
  bool goalMustStayFree = true;
  /// When set (and every robot's model has Model::brakeControl), robots end at rest, so that
  /// they can hold their last state: a state in the goal region counts only if braking from
  /// it in straight lines stays valid and ends in the goal region; the braking steps are
  /// appended to the trajectories.
  bool restAtEnd = false;
  unsigned seed = 0;
  /// Stop after this many extensions (0: no limit): a run that stops here rather than at its
  /// deadline gives the same answer on any machine.
  int maxIterations = 0;
  Deadline deadline = Deadline(10.0);
};

struct KinoRrtResult {
  bool success = false;
  std::vector<Trajectory> trajs; ///< one per robot, each passing checkTrajectory
  int iterations = 0;
  double seconds = 0.0;
};

KinoRrtResult planKinoRrt(const KinoRrtProblem &problem);

/// One robot's kinodynamic RRT tree kept between queries (the K-CBS low level of the K-ARC
/// paper, Sec. V-A: the tree is grown once and queried under constraints, and grown further
/// when a query fails). The same sampling, steering and exact step validity as planKinoRrt,
/// against the environment only (the problem's keep-outs must be empty, so time plays no
/// part). Growth counts extensions, not seconds: the same calls give the same tree.
class KinoRrtTree {
public:
  /// An edge of the tree: `node`'s control (a feedback edge's evaluated at every step)
  /// replayed from its parent's state with Model::step, so motion.states.front() is the
  /// parent's state and motion.states.back() `node`'s, bit for bit.
  struct Edge {
    int parent = -1, node = -1; ///< node indices; node 0 is the start
    Trajectory motion;
  };

  /// problem.robots must hold exactly one robot and the keep-outs must be empty.
  explicit KinoRrtTree(const KinoRrtProblem &problem);
  ~KinoRrtTree();
  KinoRrtTree(const KinoRrtTree &) = delete;
  KinoRrtTree &operator=(const KinoRrtTree &) = delete;

  /// Grow by up to `extensions` extensions (fewer when the deadline passes); returns how many
  /// new nodes are in the goal region.
  int grow(int extensions, const Deadline &deadline);
  size_t size() const;    ///< nodes, the start included
  int goalNodes() const;  ///< nodes in the goal region so far
  int extensions() const; ///< extensions so far
  const Vec &state(int node) const;
  /// The edges to the nodes added since the last call, in the order the nodes were added (so
  /// every parent comes before its children).
  std::vector<Edge> takeNewEdges();

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace karc
