// Robot dynamics: one interface for every model karc plans for.
// A model is x' = f(x, u) with box bounds on x and u, a disc (2D) or sphere (3D)
// footprint centred on the position part of the state, and the explicit Euler step
// x+ = x + f(x, u) dt that every planner, the optimiser and the checker share.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace karc {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

/// Largest duration a control may be held for (db-CBS's dt).
inline constexpr double kMaxStepDuration = 0.1;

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
  /// Default footprint radius (an instance may override it per robot).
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
  /// A state at position p with heading yaw, its centre moving with velocity v and its heading
  /// turning at rate w, as far as the state holds velocities (restState where it holds none).
  virtual Vec movingState(const Eigen::Vector3d &p, double yaw, const Eigen::Vector3d &v, double w) const {
    (void)v;
    (void)w;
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
  /// Clamp a control into its bounds.
  Vec clampControl(const Vec &u) const { return u.cwiseMax(ulo_).cwiseMin(uhi_); }

protected:
  Vec xlo_, xhi_, ulo_, uhi_;
  std::vector<int> angles_;
  double radius_ = 0.0;
};

using ModelPtr = std::shared_ptr<const Model>;

/// The model of that name or alias, or nullptr when karc does not know it.
ModelPtr makeModel(const std::string &name);
/// Every canonical model name.
std::vector<std::string> modelNames();

/// Wrap an angle to (-pi, pi].
double wrapAngle(double a);

} // namespace karc
