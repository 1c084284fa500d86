// Continuous-time positions of robots, as the checker sees them: inside an Euler step
// the footprint centre moves linearly in time; before its first knot and after its last
// a robot stays where it is. Inter-robot conflicts are found exactly from the closed-form
// closest approach of two linear motions on every interval between merged knots.
#pragma once

#include "karc/core/instance.hpp"
#include "karc/core/trajectory.hpp"
#include "karc/geometry/footprint.hpp"

#include <optional>
#include <vector>

namespace karc {

struct Motion {
  std::vector<Eigen::Vector3d> pos; ///< footprint centre at each knot
  std::vector<double> times;        ///< knot times, non-decreasing
  double radius = 0.0;              ///< of the disc around the centre that covers the footprint
  /// A footprint that is not one disc: one motion per disc of Footprint::cover, its centre
  /// at each knot and its radius grown by the largest sagitta of its arc in a step (the
  /// checker turns the angles uniformly inside a step, these centres move straight), so
  /// that the discs contain the footprint at every instant. Empty for a disc footprint.
  std::vector<Motion> cover;

  double start() const { return times.front(); }
  double end() const { return times.back(); }
  /// Position at time t (clamped to the first/last knot outside [start, end]).
  Eigen::Vector3d at(double t) const;
  /// Axis-aligned bounds of the whole motion.
  Eigen::AlignedBox3d bounds() const;
};

/// The motion of a trajectory whose first state is at time t0.
Motion motionOf(const Model &model, const Trajectory &traj, double radius, double t0 = 0.0);
/// The same with the cover-disc motions of `footprint` when it is not one disc.
Motion motionOf(const Model &model, const Footprint &footprint, const Trajectory &traj, double radius, double t0 = 0.0);
/// Robot r's motion along traj (its model, footprint and covering radius), first state at t0.
Motion motionOf(const RobotSpec &r, const Trajectory &traj, double t0 = 0.0);
/// The motion of states at the given times (one state: standing there from that time on).
Motion motionOf(const Model &model, const Footprint &footprint, const std::vector<Vec> &states,
                const std::vector<double> &times, double radius);
/// The same with the footprint's cover discs given (`Footprint::cover().parts`; empty for a
/// disc footprint), for callers that build many motions of one robot.
Motion motionOf(const Model &model, const std::vector<FootprintPart> &cover, const std::vector<Vec> &states,
                const std::vector<double> &times, double radius);
/// The disc motions a motion is tested by: its cover, or itself when it has none.
std::vector<Motion> discMotions(const Motion &m);

struct Conflict {
  int a = -1, b = -1;    ///< robot indices, a < b
  double time = 0.0;     ///< first instant their footprints overlap
  double distance = 0.0; ///< closest distance of the centres around that instant
  Eigen::Vector3d pa = Eigen::Vector3d::Zero(), pb = Eigen::Vector3d::Zero();
};

/// First instant in [from, to] at which the two footprints are closer than
/// ra + rb - slack, if any (motions with a cover: any disc of one closer than that to any
/// disc of the other; pa and pb are those discs' centres); never before the earlier of the
/// two first knots (both stand still until then, so an overlap there is reported at that
/// knot or at `from`).
std::optional<Conflict> firstConflict(const Motion &a, const Motion &b, double from = -1e300, double to = 1e300,
                                      double slack = 1e-9);
/// The earliest conflict among all pairs (ties broken by the lowest pair), if any.
std::optional<Conflict> firstConflict(const std::vector<Motion> &motions, double from = -1e300, double to = 1e300);
/// Last instant at which the centre of `m` is closer than `clearance` to the point p:
/// +inf when it ends there (it stays for ever), -inf when it never comes that close.
double lastTimeNear(const Motion &m, const Eigen::Vector3d &p, double clearance);
/// Smallest distance between the two footprints' boundaries over [from, to] (negative when
/// overlapping); the covering discs', whatever the cover.
double minClearance(const Motion &a, const Motion &b, double from = -1e300, double to = 1e300);

} // namespace karc
