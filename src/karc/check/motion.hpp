// Continuous-time positions of robots, as the checker sees them: inside an Euler step
// the footprint centre moves linearly in time; before its first knot and after its last
// a robot stays where it is. Inter-robot conflicts are found exactly from the closed-form
// closest approach of two linear motions on every interval between merged knots.
#pragma once

#include "karc/core/instance.hpp"
#include "karc/core/keep_out.hpp"
#include "karc/core/trajectory.hpp"
#include "karc/geometry/footprint.hpp"

#include <memory>
#include <optional>
#include <vector>

namespace karc {

/// A robot's footprint over time: its states at the knot times (the exact footprint tests,
/// check/footprint_check.hpp).
struct BodyMotion {
  const Model *model = nullptr;
  const Footprint *footprint = nullptr;
  std::vector<Vec> states;
  std::vector<double> times;
};

/// A BodyMotion with its own copy of the footprint, shared by the copies of a Motion.
struct MotionBody {
  MotionBody(const Model &model, Footprint f, std::vector<Vec> states, std::vector<double> times);
  MotionBody(const MotionBody &) = delete;
  MotionBody &operator=(const MotionBody &) = delete;
  Footprint footprint;
  BodyMotion motion; ///< motion.footprint is &footprint
};

struct Motion {
  std::vector<Eigen::Vector3d> pos; ///< footprint centre at each knot
  std::vector<double> times;        ///< knot times, non-decreasing
  double radius = 0.0;              ///< of the disc around the centre that covers the footprint
  /// A footprint that is not one disc: one motion per disc of Footprint::cover, its centre
  /// at each knot and its radius grown by the largest sagitta of its arc in a step (the
  /// checker turns the angles uniformly inside a step, these centres move straight), so
  /// that the discs contain the footprint at every instant. Empty for a disc footprint.
  std::vector<Motion> cover;
  /// The exact footprint along the same knots, for the exact test where cover discs meet
  /// (firstFootprintConflict, check/footprint_check.hpp): set by the motionOf overloads
  /// given a Footprint that is not one disc, for the whole motion; null otherwise.
  std::shared_ptr<const MotionBody> body;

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

/// One of a robot's discs (a cover disc, or the disc of its radius) where it stands.
struct PlacedDisc {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
};
/// The discs the solvers test a robot by at state x: its footprint's cover discs, or the
/// disc of `radius` when the footprint is one disc (Footprint::isDiscOfRadius).
std::vector<PlacedDisc> placedDiscs(const Model &model, const Footprint &footprint, double radius, const Vec &x);

/// Where a robot rests beside keep-outs: its discs at its start (at t0) and at its goal.
struct RestDiscs {
  std::vector<PlacedDisc> start, goal;
  bool disc = true; ///< the robot's footprint is one disc
};

/// discMotions of every keep-out, in order, with the discs shrunk where the robot's own
/// discs already overlap them at rest (docs/formats.md, Footprints: cover discs at starts
/// and goals): a disc of keep-out k is given at most the radius r' with
/// sqrt((r_own + r' + margin)^2 + pad^2) <= d for each own disc of `rest.start` at distance
/// d from it at t0 and each own disc of `rest.goal` from its last position, pad =
/// (ownSpeed + the disc's top speed) dt / 2 (the optimiser's clearance rows), never below 0.
/// Cover discs overlap where the footprints may not (two boxes nose to tail 0.056 m apart:
/// the end discs reach 0.067 m beyond each box), so every test on them would fail at the
/// start or goal itself; the exact footprint test (firstFootprintConflict) decides there.
/// Only box keep-outs of a box robot are shrunk (disc motions carry no body for that test).
std::vector<Motion> keepOutDiscs(const std::vector<Motion> &keepOuts, double t0, const RestDiscs &rest, double margin,
                                 double ownSpeed, double dt);

/// A motion that is there only during its own time span (a CBS constraint) as discs over
/// time intervals, SIPP's keep-outs and the optimiser's timed keep-outs: each straight
/// piece of each disc motion lies inside a disc centred at its middle with the radius
/// grown by half its length, during that piece's time interval.
std::vector<KeepOut> spanKeepOuts(const Motion &m);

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
