// Robot dynamics: one interface for every model karc plans for.
// A model is x' = f(x, u) with box bounds on x and u, a footprint (geometry/footprint.hpp:
// a disc or sphere on the position part of the state, or boxes turned by its angles), and
// the explicit Euler step x+ = x + f(x, u) dt that every planner, the optimiser and the
// checker share.
#pragma once

#include "karc/geometry/footprint.hpp"

#include <Eigen/Dense>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace karc {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

/// A state or control from its components: vec({x, y, theta}).
Vec vec(std::initializer_list<double> v);

/// Largest duration a control may be held for (db-CBS's dt).
inline constexpr double kMaxStepDuration = 0.1;

/// |wrap(x[a] - x[b])| <= limit: a bound on the difference of two angles (a hitch angle).
struct AngleLimit {
  int a = 0, b = 0;
  double limit = 0.0;
};

class Model {
public:
  virtual ~Model() = default;

  /// Canonical name (the one karc writes); aliases resolve to it in makeModel.
  virtual std::string name() const = 0;
  virtual int stateDim() const = 0;
  virtual int controlDim() const = 0;
  /// 2 for planar robots, 3 for aerial ones; the position is x.head(workspaceDim()).
  virtual int workspaceDim() const = 0;

  /// f(x, u).
  virtual Vec dynamics(const Vec &x, const Vec &u) const = 0;
  /// df/dx (stateDim x stateDim) and df/du (stateDim x controlDim), analytic.
  virtual void jacobians(const Vec &x, const Vec &u, Mat &fx, Mat &fu) const = 0;

  /// Bounds; +-infinity where a component is free.
  const Vec &stateLower() const { return xlo_; }
  const Vec &stateUpper() const { return xhi_; }
  const Vec &controlLower() const { return ulo_; }
  const Vec &controlUpper() const { return uhi_; }

  /// State components that are angles (wrapped in distances and goal tests).
  const std::vector<int> &angleIndices() const { return angles_; }
  /// Bounds on angle differences (the car's hitch angle), beyond the box bounds.
  virtual std::vector<AngleLimit> angleLimits() const { return {}; }
  /// The footprint the checker tests (an instance's `radius` replaces it by a disc).
  const Footprint &footprint() const { return footprint_; }
  /// Radius of the disc around the position that covers the footprint: the disc the
  /// planners keep clear (the footprint's radius when it is a disc).
  double radius() const { return radius_; }
  /// Upper bound on the speed of the footprint centre, from the state/control bounds.
  virtual double maxSpeed() const = 0;
  /// Upper bound on the acceleration of the footprint centre along its motion (infinite
  /// where the speed is a control, as for first-order models).
  virtual double maxAcceleration() const { return std::numeric_limits<double>::infinity(); }
  /// Speed a kinematic guide path is time-parameterised at.
  virtual double cruiseSpeed() const { return 0.8 * maxSpeed(); }

  /// The control that keeps x exactly in place (f(x, u) == 0 bit for bit), if any.
  virtual std::optional<Vec> holdControl(const Vec &x) const = 0;
  /// State components that must be exactly zero for holdControl to exist (velocities,
  /// rates, tilt); empty where every state can be held.
  virtual std::vector<int> restIndices() const { return {}; }
  /// The control of one step of duration dt that brings the rest components towards zero
  /// as fast as the control bounds allow (straight-line braking), where the model has so
  /// simple a braking law; nullopt otherwise (quadrotor: its rest includes the tilt).
  virtual std::optional<Vec> brakeControl(const Vec &x, double dt) const {
    (void)x;
    (void)dt;
    return std::nullopt;
  }
  /// A state at position p with heading yaw (where the model has one), at rest.
  virtual Vec restState(const Eigen::Vector3d &p, double yaw) const = 0;
  /// Heading of a state (0 where the model has none).
  virtual double heading(const Vec &x) const {
    (void)x;
    return 0.0;
  }
  /// Bound on the heading rate (0 where the model has no heading).
  virtual double maxTurnRate() const { return 0.0; }
  /// A unicycle: the footprint centre moves only along the heading and the robot can turn on
  /// the spot, so a path that changes direction takes time to turn (engine/guide/corridor).
  virtual bool turnsOnTheSpot() const { return false; }
  /// Bound on the rate of angle component i (the heading's maxTurnRate unless a model says
  /// otherwise: the trailer's angle).
  virtual double maxAngleRate(int i) const {
    (void)i;
    return maxTurnRate();
  }
  /// A state at position p with heading yaw, its centre moving with velocity v and its heading
  /// turning at rate w, as far as the state holds velocities (restState where it holds none).
  virtual Vec movingState(const Eigen::Vector3d &p, double yaw, const Eigen::Vector3d &v, double w) const {
    (void)v;
    (void)w;
    return restState(p, yaw);
  }

  /// Smallest radius the footprint centre can keep turning on for good (0: it can turn on
  /// the spot). Kinematic guides of such models follow arcs no tighter than this.
  virtual double minTurningRadius() const { return 0.0; }
  /// Largest speed of the footprint centre backwards along the heading (0: the model only
  /// drives forwards, or moves independently of its heading).
  virtual double maxReverseSpeed() const { return 0.0; }
  /// The state at position p with heading yaw reached from `prev` by moving the centre a
  /// signed distance ds along the heading (negative: reversing): the components that the
  /// pose does not fix (the trailer's angle) follow one Euler step of the dynamics; the
  /// rest state elsewhere.
  virtual Vec followState(const Vec &prev, const Eigen::Vector3d &p, double yaw, double ds) const {
    (void)prev;
    (void)ds;
    return restState(p, yaw);
  }

  /// Explicit Euler step x + f(x, u) dt.
  Vec step(const Vec &x, const Vec &u, double dt) const { return x + dynamics(x, u) * dt; }
  /// Position of the footprint centre, padded with z = 0 for planar models.
  Eigen::Vector3d position(const Vec &x) const;
  /// x - y with angle components wrapped to (-pi, pi].
  Vec difference(const Vec &x, const Vec &y) const;
  /// Euclidean norm of difference(x, y): the goal-region metric of the problem files.
  double distance(const Vec &x, const Vec &y) const { return difference(x, y).norm(); }
  /// x within the state bounds and the angle limits (exactly, no tolerance).
  bool withinBounds(const Vec &x) const;
  /// Clamp a control into its bounds.
  Vec clampControl(const Vec &u) const { return u.cwiseMax(ulo_).cwiseMin(uhi_); }

protected:
  void setFootprint(Footprint f) {
    footprint_ = std::move(f);
    radius_ = footprint_.coveringRadius();
  }
  Vec xlo_, xhi_, ulo_, uhi_;
  std::vector<int> angles_;

private:
  Footprint footprint_;
  double radius_ = 0.0;
};

using ModelPtr = std::shared_ptr<const Model>;

/// The model of that name or alias, or nullptr when karc does not know it.
ModelPtr makeModel(const std::string &name);
/// Every canonical model name.
std::vector<std::string> modelNames();

/// Wrap an angle to (-pi, pi].
double wrapAngle(double a);

/// A footprint at one state of its model: where each part is.
struct PlacedFootprint {
  const Footprint *footprint = nullptr;
  std::vector<PartPose> poses; ///< one per part

  /// Smallest separation (geometry/footprint.hpp) between a part of this and one of `other`.
  double separation(const PlacedFootprint &other) const;
  /// Smallest separation of a part from the obstacle.
  double separation(const Obstacle &o) const;
  /// Index of the first obstacle a part overlaps (separation < 0), or -1.
  int collidingObstacle(const Environment &env) const;
};
PlacedFootprint place(const Footprint &f, const Model &m, const Vec &x);
/// "radius 0.28", "0.5 x 0.25 box", "0.5 x 0.25 box + 0.3 x 0.25 box".
std::string describeFootprint(const Footprint &f);

} // namespace karc
