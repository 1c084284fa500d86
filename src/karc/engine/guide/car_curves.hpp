// The curves a car-like guide is made of (engine/guide/car_guide.cpp): SE(2) poses in OMPL's
// states, a Dubins (forward only) or Reeds-Shepp (forward and reverse) curve family of one
// turning radius, each curve's pieces of one driving direction and their driving time, and
// the guide's validity rule checked along the curve.
#pragma once

#include "karc/geometry/environment.hpp"

#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>

#include <array>
#include <memory>
#include <optional>
#include <vector>

namespace karc::car {

struct Pose {
  double x = 0.0, y = 0.0, yaw = 0.0;
  Eigen::Vector3d position() const { return {x, y, 0.0}; }
};

void setPose(ompl::base::State *s, const Pose &p);
Pose getPose(const ompl::base::State *s);

/// OMPL's Dubins curves with inputs that trip its assertions moved aside first. OMPL 1.5
/// (Debian 12) snaps a first arc within 0.5e-6 rad of a full turn to zero and then asserts
/// that the curve still meets the goal within 2e-6: false for straight pieces longer than
/// about 4 turning radii, which RRT-Connect's interpolation makes on its own (a state on a
/// curve's straight piece, then the curve on from it). Such a start heading is turned by a
/// few micro-radians (at most 3e-5 rad) until no word of the four with a straight piece is
/// in that zone, in either direction; poses at the curve's ends stay as given.
class CheckedDubinsStateSpace final : public ompl::base::DubinsStateSpace {
public:
  explicit CheckedDubinsStateSpace(double rho) : DubinsStateSpace(rho) {}
  using DubinsStateSpace::interpolate;
  double distance(const ompl::base::State *a, const ompl::base::State *b) const override;
  void interpolate(const ompl::base::State *from, const ompl::base::State *to, double t,
                   ompl::base::State *state) const override;
  /// The turns of a's and b's headings OMPL's curves need; nullopt where the given ones do
  /// (nearly always: distance and interpolate then call OMPL on the states as they are).
  std::optional<std::array<double, 2>> turns(const Pose &a, const Pose &b) const;
  /// Turns state s's heading by `by` (nothing for 0).
  static void turn(ompl::base::State *s, double by);
};

/// Part of a curve driven in one direction: curve parameters t0 to t1, dir +1 forward, -1 reverse.
struct Piece {
  double t0 = 0.0, t1 = 1.0;
  int dir = 1;
};

/// One curve family of one turning radius and the guide's validity rule: the footprint
/// centre inside the workspace and `clearance` away from every obstacle along the curve.
class Curves {
public:
  Curves(const Environment &env, double rho, bool reverse, double clearance, double forward, double backward);

  const std::shared_ptr<ompl::base::SE2StateSpace> &space() const { return space_; }
  const Environment &env() const { return env_; }

  double length(const Pose &a, const Pose &b) const;

  /// Poses at the curve parameters ts (in [0, 1]) of the curve from a to b.
  std::vector<Pose> at(const Pose &a, const Pose &b, const std::vector<double> &ts) const;

  /// The curve's pieces of one driving direction (one forward piece for Dubins curves).
  std::vector<Piece> pieces(const Pose &a, const Pose &b) const;

  double speed(int dir) const { return dir > 0 ? forward_ : backward_; }

  /// Time to drive the curve from a to b: its forward length at the forward speed, its
  /// reverse length at the reverse speed.
  double seconds(const Pose &a, const Pose &b) const;

  bool valid(const Pose &p) const;

  /// Number of leading samples of the curve a-b (kValidationStep apart) whose chords are
  /// clear, widened by the arc's sagitta so that the arc between two samples is clear too;
  /// the samples in `poses`. All samples: the motion is valid.
  size_t validPrefix(const Pose &a, const Pose &b, std::vector<Pose> &poses) const;

  bool validMotion(const Pose &a, const Pose &b) const;

private:
  const Environment &env_;
  double rho_;
  bool reverse_;
  double clearance_, forward_, backward_;
  std::shared_ptr<ompl::base::SE2StateSpace> space_;
  std::shared_ptr<ompl::base::ReedsSheppStateSpace> reeds_; ///< space_ when reversing
  std::shared_ptr<CheckedDubinsStateSpace> dubins_;         ///< space_ otherwise
};

} // namespace karc::car
