// When the keep-outs leave a point of the timed corridor search's grid free
// (engine/guide/corridor.cpp): the safe intervals of a cell, whether a point is clear at a
// half step, and the instant after which a cell stays free for good.
#pragma once

#include "karc/check/motion.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace karc {

/// The corridor search's goal region: the points within `reach` of the goal position. A
/// robot there keeps only `restMargin` beyond the radii from the keep-outs (it is about
/// to rest, and the optimiser holds its end to that margin), elsewhere the full margin
/// (which also covers the motion between steps).
struct GoalRegion {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double reach = 0.0;
  double restMargin = 0.0;
  bool contains(const Eigen::Vector3d &q) const { return (q - centre).norm() <= reach + 1e-12; }
};

/// A keep-out the clock times: a motion, and whether it is there only during its own time
/// span.
struct ClockKeepOut {
  const Motion *motion = nullptr;
  /// Gone before its first knot and after its last (a CBS constraint: the other robot's
  /// motion over the conflict's interval); otherwise it stands at its first position before
  /// and at its last for good (a robot's trajectory).
  bool spanOnly = false;
};

/// The keep-outs of `standing` and `passing` (spanOnly) whose bounds, grown by their radius
/// plus `grow`, meet `box`: those that can come near a robot inside it.
std::vector<ClockKeepOut> keepOutsNear(const std::vector<Motion> &standing, const std::vector<Motion> &passing,
                                       const Eigen::AlignedBox3d &box, double grow);

/// Steps a cell is clear in a row: [lo, hi], inclusive.
struct StepInterval {
  int lo, hi;
};

class CellClock {
public:
  CellClock() = default;
  /// The keep-outs `near`, from t0 in half steps of dt / 2 over maxSteps steps; a point is
  /// clear of a keep-out when farther than radius + its radius + margin from it
  /// (goal.restMargin instead of margin in the goal region). Their motions must outlive
  /// the clock.
  CellClock(std::vector<ClockKeepOut> near, double t0, double dt, int maxSteps, double radius, double margin,
            const GoalRegion &goal);

  /// Keep-out positions at every half step, boxed over chunks of half steps for quick
  /// rejection; before clearAt and intervals.
  void box();
  /// q clear of every keep-out at half step h.
  bool clearAt(const Eigen::Vector3d &q, int h) const;
  /// The steps k at which a robot may stand at q (cell `key`): clear at k and half a step
  /// before (waiting covers the half steps too), as maximal runs within the horizon.
  const std::vector<StepInterval> &intervals(std::int64_t key, const Eigen::Vector3d &q);
  /// The instant after which a robot resting at q (cell `key`) stays clear of every
  /// keep-out for good (standing keep-outs stay at their last position).
  double freeAfter(std::int64_t key, const Eigen::Vector3d &q);

private:
  /// Distance at which point q is clear of near keep-out a.
  double need(size_t a, const Eigen::Vector3d &q) const;

  std::vector<ClockKeepOut> near_;
  double t0_ = 0, dt_ = 0, radius_ = 0, margin_ = 0;
  int maxSteps_ = 0;
  GoalRegion goal_;
  /// [near keep-out][half step]; NaN where a spanOnly keep-out is not there (never near).
  std::vector<std::vector<Eigen::Vector3d>> kpos_;
  std::vector<std::vector<Eigen::AlignedBox3d>> kbox_; ///< [near keep-out][chunk]
  std::unordered_map<std::int64_t, std::vector<StepInterval>> intervals_;
  std::unordered_map<std::int64_t, double> freeAfter_;
};

} // namespace karc
