// The unicycles (builtin_models.hpp): first order (velocity and turn rate controlled) and
// second order (accelerations controlled), each with a disc or box footprint.
#include "karc/model/builtin_models.hpp"

#include <algorithm>
#include <cmath>

namespace karc::builtin {
namespace {

/// First-order unicycle: x = [x, y, theta], u = [v, omega].
class Unicycle1 final : public Model {
public:
  Unicycle1(std::string name, double wmax, Footprint footprint) : name_(std::move(name)) {
    xlo_ = vec({-kInf, -kInf, -kInf});
    xhi_ = vec({kInf, kInf, kInf});
    ulo_ = vec({-0.5, -wmax});
    uhi_ = vec({0.5, wmax});
    angles_ = {2};
    setFootprint(std::move(footprint));
  }
  std::string name() const override { return name_; }
  int stateDim() const override { return 3; }
  int controlDim() const override { return 2; }
  int workspaceDim() const override { return 2; }
  Vec dynamics(const Vec &x, const Vec &u) const override {
    return vec({u[0] * std::cos(x[2]), u[0] * std::sin(x[2]), u[1]});
  }
  void jacobians(const Vec &x, const Vec &u, Mat &fx, Mat &fu) const override {
    fx = Mat::Zero(3, 3);
    fu = Mat::Zero(3, 2);
    const double c = std::cos(x[2]), s = std::sin(x[2]);
    fx(0, 2) = -u[0] * s;
    fx(1, 2) = u[0] * c;
    fu(0, 0) = c;
    fu(1, 0) = s;
    fu(2, 1) = 1.0;
  }
  double maxSpeed() const override { return uhi_[0]; }
  std::optional<Vec> holdControl(const Vec &) const override { return Vec::Zero(2); }
  Vec restState(const Eigen::Vector3d &p, double yaw) const override { return vec({p.x(), p.y(), yaw}); }
  double heading(const Vec &x) const override { return x[2]; }
  double maxTurnRate() const override { return uhi_[1]; }
  bool turnsOnTheSpot() const override { return true; }
  double maxReverseSpeed() const override { return std::max(0.0, -ulo_[0]); }

private:
  std::string name_;
};

/// Second-order unicycle: x = [x, y, theta, v, omega], u = [a, alpha].
class Unicycle2 final : public Model {
public:
  Unicycle2(std::string name, Footprint footprint) : name_(std::move(name)) {
    xlo_ = vec({-kInf, -kInf, -kInf, -0.5, -0.5});
    xhi_ = vec({kInf, kInf, kInf, 0.5, 0.5});
    ulo_ = vec({-0.25, -0.25});
    uhi_ = vec({0.25, 0.25});
    angles_ = {2};
    setFootprint(std::move(footprint));
  }
  std::string name() const override { return name_; }
  int stateDim() const override { return 5; }
  int controlDim() const override { return 2; }
  int workspaceDim() const override { return 2; }
  Vec dynamics(const Vec &x, const Vec &u) const override {
    return vec({x[3] * std::cos(x[2]), x[3] * std::sin(x[2]), x[4], u[0], u[1]});
  }
  void jacobians(const Vec &x, const Vec &, Mat &fx, Mat &fu) const override {
    fx = Mat::Zero(5, 5);
    fu = Mat::Zero(5, 2);
    const double c = std::cos(x[2]), s = std::sin(x[2]);
    fx(0, 2) = -x[3] * s;
    fx(0, 3) = c;
    fx(1, 2) = x[3] * c;
    fx(1, 3) = s;
    fx(2, 4) = 1.0;
    fu(3, 0) = 1.0;
    fu(4, 1) = 1.0;
  }
  double maxSpeed() const override { return xhi_[3]; }
  double maxAcceleration() const override { return uhi_[0]; }
  std::optional<Vec> holdControl(const Vec &x) const override {
    if (x[3] == 0.0 && x[4] == 0.0)
      return Vec::Zero(2);
    return std::nullopt;
  }
  std::vector<int> restIndices() const override { return {3, 4}; }
  std::optional<Vec> brakeControl(const Vec &x, double dt) const override {
    return clampControl(vec({-x[3] / dt, -x[4] / dt}));
  }
  Vec restState(const Eigen::Vector3d &p, double yaw) const override { return vec({p.x(), p.y(), yaw, 0.0, 0.0}); }
  double heading(const Vec &x) const override { return x[2]; }
  double maxTurnRate() const override { return xhi_[4]; }
  bool turnsOnTheSpot() const override { return true; }
  double maxReverseSpeed() const override { return std::max(0.0, -xlo_[3]); }
  Vec movingState(const Eigen::Vector3d &p, double yaw, const Eigen::Vector3d &v, double w) const override {
    return vec({p.x(), p.y(), yaw, v.x() * std::cos(yaw) + v.y() * std::sin(yaw), w});
  }

private:
  std::string name_;
};

} // namespace

ModelPtr unicycle1(std::string name, double wmax, Footprint footprint) {
  return std::make_shared<Unicycle1>(std::move(name), wmax, std::move(footprint));
}

ModelPtr unicycle2(std::string name, Footprint footprint) {
  return std::make_shared<Unicycle2>(std::move(name), std::move(footprint));
}

} // namespace karc::builtin
