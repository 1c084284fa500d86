// The per-robot segment context of K-ARC (the K-ARC paper, Alg. 1 lines 6-10): each
// robot's guide path cut into m segments of equal arc length, the sub-goals at the cuts
// (slid apart where robots holding there would block each other), and what a robot's
// query and warm start are for a run of segments.
#pragma once

#include "karc/core/query.hpp"
#include "karc/engine/guide/guide.hpp"
#include "karc/planner/karc/params.hpp"

#include <vector>

namespace karc {

/// Number of segments: `requested` if positive, else round(maxLength / segmentLength)
/// clamped to [1, maxSegments].
int segmentCount(double maxLength, int requested, const KarcParams &params);

/// The fewest segments for which a window of three of them (what adaptation merges) fits
/// one optimisation (kMaxOptimizeSteps) for every robot's guide: K-ARC raises m to it, so
/// that a long guide is split instead of making an optimisation too large to finish.
int segmentsThatFit(const Instance &inst, const std::vector<GuidePath> &guides);

/// Guide state indices of the cuts of a path (footprint positions) into m pieces of equal
/// arc length: cut[0] = 0, cut[m] = last, non-decreasing.
std::vector<size_t> equalArcCuts(const std::vector<Eigen::Vector3d> &positions, int m);

/// Guide state indices of the cuts of a path timed by `times` into m pieces of equal
/// duration on a common clock: cut j at time j * horizon / m (the first state at or after
/// it), the last state where the path ends before. Robots whose guides end early have
/// their later sub-goals at their goals (the paper's "fixed number of timesteps").
std::vector<size_t> equalTimeCuts(const std::vector<double> &times, int m, double horizon);

/// How guides are cut into segments (PlanOptions::segmentBy).
enum class SegmentBy {
  Count, ///< m pieces of equal length for every robot (Alg. 1 lines 9-10)
  Time,  ///< m pieces of equal duration of the longest guide (the paper's design choice 2)
};

/// Robots hold their sub-goal states at the end of a window, so the sub-goals of one
/// segment must be apart like starts and goals are (r_i + r_j + subgoalGap), and a robot
/// holding at its sub-goal must not stand on the piece of guide another robot travels in
/// the same segment (r_i + r_j + tol + subgoalPathGap; in a crossing that would lock the
/// robots in for the rest of the window). Equal-length cuts often do both: slides a
/// clashing inner cut along its guide, nearest free state first, strictly between the
/// neighbouring cuts; where no state is free of guides it only keeps apart from the
/// sub-goals, and where none is free at all the cut stays. Returns how many cuts moved.
int separateSubgoals(const std::vector<double> &radii, const std::vector<std::vector<Eigen::Vector3d>> &positions,
                     double tolerance, const KarcParams &params, std::vector<std::vector<size_t>> &cuts);

class Segments {
public:
  /// Cuts every guide into `m` segments and separates the sub-goals.
  Segments(const Instance &inst, std::vector<GuidePath> guides, int m, const KarcParams &params,
           SegmentBy by = SegmentBy::Count);

  int count() const { return m_; }
  /// Segment e is the last one: its window ends in the instance's goal regions, where
  /// finished robots stay; every earlier window ends at rest at sub-goals and is held.
  bool isLast(int e) const { return e == m_ - 1; }
  /// Sub-goal tolerance (KarcParams::localTolerance).
  double tolerance() const { return tolerance_; }
  int subgoalsMoved() const { return moved_; }
  /// Every robot's whole guide path.
  const std::vector<GuidePath> &guides() const { return guides_; }
  /// Guide state index of robot i's sub-goal j (0: start, count(): goal).
  size_t cut(int i, int j) const { return cuts_[static_cast<size_t>(i)][static_cast<size_t>(j)]; }

  /// Robot i from `start` to the end of segment e: below the last segment the goal is the
  /// sub-goal's position and heading at rest (every robot must be able to hold its window
  /// end until the window is over) with the sub-goal tolerance.
  RobotQuery query(int i, const Vec &start, int e) const;
  /// Guide states of robot i over segments s..e, the first replaced by `start`; at least two.
  std::vector<Vec> warm(int i, const Vec &start, int s, int e) const;

private:
  const Instance &inst_;
  std::vector<GuidePath> guides_;
  int m_;
  double tolerance_;
  std::vector<std::vector<size_t>> cuts_;
  int moved_ = 0;
};

} // namespace karc
