// A keep-out: a disc/sphere a robot must keep clear of during a time interval, the piece a
// CBS constraint is cut into (constraintDiscs) and what SIPP searches around and the
// optimiser keeps clear of.
#pragma once

#include <Eigen/Dense>

#include <limits>

namespace karc {

/// Clearance beyond the radii the trajectory optimiser keeps from keep-outs
/// (OptimizeProblem::margin, PrioritizedProblem::margin), and so the clearance a robot
/// resting in the timed corridor search's goal region keeps (CorridorProblem::restMargin):
/// the corridor must not call a goal taken that the optimiser can reach.
inline constexpr double kKeepOutMargin = 0.02;

/// The robot's footprint must not overlap the disc/sphere (center, radius) at any time in
/// [t0, t1] (absolute time; t1 may be +infinity). Touching is allowed.
struct KeepOut {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double t0 = 0.0;
  double t1 = std::numeric_limits<double>::infinity();
};

} // namespace karc
