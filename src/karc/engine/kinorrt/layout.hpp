// The kinodynamic RRT's joint state (engine/kinorrt/kinorrt.hpp): where each robot lives in
// the joint state and control vectors, and what an edge must satisfy. Every Euler step is
// checked exactly as the solution checker will see it: the footprint moves straight during
// a step (obstacles via segment distance, or for a box footprint the checker's own
// swept-footprint test; keep-outs via the closed-form closest approach of linear motions
// of the covering discs and, for a box, of its cover discs; two robots of the tree via the
// covering discs, and for a box the checker's exact footprint test).
#pragma once

#include "karc/engine/kinorrt/feedback.hpp"
#include "karc/engine/kinorrt/kinorrt.hpp"

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace karc::kinorrt {

constexpr double kDt = kMaxStepDuration; ///< one tree edge: one Euler step of 0.1 s
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMargin = 1e-6;   ///< stricter than the checker, against rounding
constexpr int kMaxBrakeSteps = 60; ///< braking to rest from any speed karc's models reach
constexpr double kRestSnap = 1e-9; ///< rounding residue of a braked rest component

/// One braking (or holding) step of `model` with control u for dt appended to t, the
/// rounding residue of its rest components (below kRestSnap: exact zeros in real
/// arithmetic) snapped to zero, far inside the checker's dynamics tolerance, so that a
/// braked end can be held exactly.
void pushBrakeStep(const Model &model, const Vec &u, double dt, Trajectory &t);

/// Whether robot q's footprint touches an obstacle on the Euler step x -> y: the covering
/// disc's segment test for a disc footprint, the checker's swept-footprint test otherwise.
bool hitsObstacle(const Environment &env, const RobotQuery &q, const Vec &x, const Vec &y);

/// Where each robot lives in the joint state and control vectors, and what an edge must satisfy.
struct Layout {
  const KinoRrtProblem *pb = nullptr;
  std::vector<int> xOff, uOff;
  int xDim = 0, uDim = 0;
  std::vector<char> angle; ///< joint state components that are angles
  /// Per robot: the cover discs of a footprint that is not one disc (none for a disc), and
  /// what the checker tests (its footprint, or the disc of its radius).
  std::vector<std::vector<FootprintPart>> cover;
  std::vector<Footprint> shape;
  /// Robots end at rest: restAtEnd, and every model has a braking law (Model::brakeControl).
  bool brakes = false;
  /// Per robot: its rest feedback where it is steered by feedback too (steersByFeedback),
  /// else null. Such a robot's block of the joint control vector is its control, a flag and
  /// a rest state: flag 1 means "the feedback towards that rest state, at every step".
  std::vector<std::shared_ptr<const RestFeedback>> feedback;

  explicit Layout(const KinoRrtProblem &p);
  size_t size() const { return pb->robots.size(); }
  int timeIndex() const { return xDim; }
  const Model &model(size_t i) const { return *pb->robots[i].model; }

  Vec state(const double *v, size_t i) const { return Eigen::Map<const Vec>(v + xOff[i], model(i).stateDim()); }
  /// Size of robot i's block of the joint control vector.
  int controlBlock(size_t i) const { return model(i).controlDim() + (feedback[i] ? 1 + model(i).stateDim() : 0); }
  /// The control robot i applies at state x under its block of a joint control.
  Vec blockControl(const double *block, size_t i, const Vec &x) const;
  /// The control robot i applies at state x under the joint control u.
  Vec control(const double *u, size_t i, const Vec &x) const { return blockControl(u + uOff[i], i, x); }
  /// Robot i's block for the constant control c, and for the feedback towards rest state ref.
  Vec constantBlock(size_t i, const Vec &c) const;
  Vec feedbackBlock(size_t i, const Vec &ref) const;

  /// Whether bounded keep-out k applies to robot i.
  bool applies(const BoundedKeepOut &k, size_t i) const { return k.robot < 0 || static_cast<size_t>(k.robot) == i; }

  /// Robot i's motion through states xs at times ts: its covering disc and, for a footprint
  /// that is not one disc, its cover discs (what the keep-outs are tested against).
  Motion motion(size_t i, const std::vector<Vec> &xs, const std::vector<double> &ts) const;
  /// Whether robots i and j both have disc footprints (the closed form between centres).
  bool discPair(size_t i, size_t j) const { return cover[i].empty() && cover[j].empty(); }
  /// Whether robots i and j may touch during [t0, t1] moving x -> y: the covering discs'
  /// closed form (with kMargin), then for a box the checker's exact footprint test.
  bool pairTouches(size_t i, size_t j, const Vec &xi, const Vec &yi, const Vec &xj, const Vec &yj, double t0,
                   double t1) const;

  /// Robot i's footprint standing at state x from time t on stays clear of every keep-out.
  bool freeFrom(size_t i, const Vec &x, double t) const;

  /// Every robot brakes from x at time t (robots at rest hold) until all are at rest, each
  /// step checked like an edge. Returns the braking steps per robot, or nullopt when a step
  /// is invalid or braking takes longer than kMaxBrakeSteps. Rounding residue of the rest
  /// components (exact zeros in real arithmetic) is snapped to zero, far inside the
  /// checker's dynamics tolerance, so that the last state can be held exactly.
  std::optional<std::vector<Trajectory>> brake(std::vector<Vec> x, double t) const;

  /// The Euler step x -> y starting at time t, exactly as the checker tests it.
  bool validStep(const std::vector<Vec> &x, const std::vector<Vec> &y, double t) const;
};

/// The starts are inside, off the obstacles, apart and clear of the keep-outs at t0.
bool validStart(const Layout &l);

/// With goalMustStayFree, a keep-out that ends (and so stays forever) closer to a robot's goal
/// region than the two footprints allow makes the goal unreachable: no need to search.
bool goalBlockedForever(const Layout &l);

/// With restAtEnd, the braking steps the goal test accepted, appended (the same
/// arithmetic from the same states, so the same steps).
void addBrakingTails(const Layout &l, std::vector<Trajectory> &trajs);

/// The trajectories pass the checker against the environment, each other and the keep-outs.
bool accepted(const Layout &l, const std::vector<Trajectory> &trajs);

} // namespace karc::kinorrt
