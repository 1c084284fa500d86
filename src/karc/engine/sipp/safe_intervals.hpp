// Keep-outs against one robot over time, the geometry under SIPP (engine/sipp/sipp.hpp):
// a keep-out is tested against the robot's own discs (the covering disc, or the discs of a
// box footprint's cover); the safe intervals of a state, and the departure times at which
// an edge's piecewise-linear motion overlaps a keep-out, in closed form per Euler step; the
// exact verification of a finished motion with the checker's firstConflict.
#pragma once

#include "karc/check/checker.hpp"
#include "karc/core/keep_out.hpp"
#include "karc/engine/sipp/roadmap.hpp"

#include <limits>
#include <vector>

namespace karc {

/// A closed time interval; hi may be +infinity.
struct TimeInterval {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
};

/// The planner keeps this much extra distance (m) and time (s) from every keep-out, so
/// that its closed-form times survive rounding and the exact final verification.
inline constexpr double kSippSpaceMargin = 1e-5;
inline constexpr double kSippTimeMargin = 1e-6;

/// Maximal intervals (sorted, disjoint) in which a footprint of `radius` at p stays clear
/// of every keep-out, keep-outs grown by the margins above.
std::vector<TimeInterval> safeIntervals(const Eigen::Vector3d &p, double radius, const std::vector<KeepOut> &keepOuts);
/// The same for a robot at state x: a footprint that is not one disc is tested by the
/// discs of its cover (turned by x's angles), each against every keep-out.
std::vector<TimeInterval> safeIntervals(const Model &model, const Footprint &footprint, double radius, const Vec &x,
                                        const std::vector<KeepOut> &keepOuts);

/// Whether `motion`, starting at absolute time t0 (and standing at its last state forever
/// after), keeps clear of every keep-out in continuous time: the checker's exact
/// firstConflict against each keep-out over its interval. Returns the index of the first
/// keep-out it overlaps, or -1.
int keepOutViolated(const Model &model, double radius, const Trajectory &motion, double t0,
                    const std::vector<KeepOut> &keepOuts);
/// The same with the cover discs of `footprint` when it is not one disc (motionOf).
int keepOutViolated(const Model &model, const Footprint &footprint, double radius, const Trajectory &motion, double t0,
                    const std::vector<KeepOut> &keepOuts);

/// The pieces planSipp searches with (safe_intervals.cpp).
namespace sipp {

/// The discs of the robot a keep-out is tested against: the covering disc around the
/// position for a disc footprint, otherwise each disc of Footprint::cover, its radius grown
/// by the sagitta of its arc in one roadmap step (the discs turn with the robot, their
/// centres here move straight between states).
struct OwnDiscs {
  const Model *model = nullptr;
  std::vector<FootprintPart> discs; ///< offset and turning angle; radius grown
  /// Centre of each disc at state x.
  std::vector<Eigen::Vector3d> at(const Vec &x) const {
    const Eigen::Vector3d p = model->position(x);
    std::vector<Eigen::Vector3d> out;
    for (const FootprintPart &d : discs)
      out.push_back(partPose(d, p, d.angle >= 0 ? x[d.angle] : 0.0).centre);
    return out;
  }
};

OwnDiscs ownDiscs(const Model &model, const Footprint &footprint, double radius);

/// A keep-out as the planner sees it against own disc `disc`: grown by the margins, radius
/// including the disc's; `reach` is how far that disc's centre is from the robot's position.
struct Grown {
  Eigen::Vector3d c;
  double r, t0, t1;
  size_t disc;
  double reach;
};

std::vector<Grown> grow(const std::vector<KeepOut> &keepOuts, const OwnDiscs &own);

/// Safe intervals of a state whose own discs are centred at `centres`.
std::vector<TimeInterval> safeAt(const std::vector<Eigen::Vector3d> &centres, const std::vector<Grown> &keepOuts);

/// Departure times (open intervals, sorted by start) at which the edge's motion overlaps a
/// keep-out. Inside Euler step j each own disc's centre moves linearly, so the relative
/// times at which it is within r of the centre form one interval (s0, s1) from a quadratic;
/// a departure at t overlaps iff t + s lies in [t0, t1] for some such s, i.e. t in (t0 - s1, t1 - s0).
std::vector<TimeInterval> blockedDepartures(const OwnDiscs &own, const RoadmapEdge &e,
                                            const std::vector<Grown> &keepOuts);

/// Smallest t >= from outside every open interval of `blocked` (sorted by start).
double earliestFree(const std::vector<TimeInterval> &blocked, double from);

} // namespace sipp

} // namespace karc
