// The integrators (builtin_models.hpp): the planar double integrator, dynobench's planar
// single integrator and its 3D double integrator, each a 0.1 m disc.
#include "karc/model/builtin_models.hpp"

#include <cmath>

namespace karc::builtin {
namespace {

/// Planar double integrator: x = [x, y, vx, vy], u = [ax, ay].
class DoubleIntegrator final : public Model {
public:
  DoubleIntegrator() {
    xlo_ = vec({-kInf, -kInf, -0.5, -0.5});
    xhi_ = vec({kInf, kInf, 0.5, 0.5});
    ulo_ = vec({-2.0, -2.0});
    uhi_ = vec({2.0, 2.0});
    setFootprint(Footprint::disc(0.1));
  }
  std::string name() const override { return "double_integrator"; }
  int stateDim() const override { return 4; }
  int controlDim() const override { return 2; }
  int workspaceDim() const override { return 2; }
  Vec dynamics(const Vec &x, const Vec &u) const override { return vec({x[2], x[3], u[0], u[1]}); }
  void jacobians(const Vec &, const Vec &, Mat &fx, Mat &fu) const override {
    fx = Mat::Zero(4, 4);
    fu = Mat::Zero(4, 2);
    fx(0, 2) = fx(1, 3) = 1.0;
    fu(2, 0) = fu(3, 1) = 1.0;
  }
  double maxSpeed() const override { return std::hypot(xhi_[2], xhi_[3]); }
  double maxAcceleration() const override { return std::hypot(uhi_[0], uhi_[1]); }
  double cruiseSpeed() const override { return 0.8 * xhi_[2]; }
  std::optional<Vec> holdControl(const Vec &x) const override {
    if (x[2] == 0.0 && x[3] == 0.0)
      return Vec::Zero(2);
    return std::nullopt;
  }
  std::vector<int> restIndices() const override { return {2, 3}; }
  std::optional<Vec> brakeControl(const Vec &x, double dt) const override {
    return clampControl(vec({-x[2] / dt, -x[3] / dt}));
  }
  Vec restState(const Eigen::Vector3d &p, double) const override { return vec({p.x(), p.y(), 0.0, 0.0}); }
  Vec movingState(const Eigen::Vector3d &p, double, const Eigen::Vector3d &v, double) const override {
    return vec({p.x(), p.y(), v.x(), v.y()});
  }
};

/// Planar single integrator (dynobench integrator1_2d): x = [x, y], u = [vx, vy].
class Integrator1 final : public Model {
public:
  Integrator1() {
    xlo_ = vec({-kInf, -kInf});
    xhi_ = vec({kInf, kInf});
    ulo_ = vec({-0.5, -0.5});
    uhi_ = vec({0.5, 0.5});
    setFootprint(Footprint::disc(0.1));
  }
  std::string name() const override { return "integrator1_2d_v0"; }
  int stateDim() const override { return 2; }
  int controlDim() const override { return 2; }
  int workspaceDim() const override { return 2; }
  Vec dynamics(const Vec &, const Vec &u) const override { return u; }
  void jacobians(const Vec &, const Vec &, Mat &fx, Mat &fu) const override {
    fx = Mat::Zero(2, 2);
    fu = Mat::Identity(2, 2);
  }
  double maxSpeed() const override { return std::hypot(uhi_[0], uhi_[1]); }
  double cruiseSpeed() const override { return 0.8 * uhi_[0]; }
  std::optional<Vec> holdControl(const Vec &) const override { return Vec::Zero(2); }
  Vec restState(const Eigen::Vector3d &p, double) const override { return vec({p.x(), p.y()}); }
};

/// 3D double integrator (dynobench integrator2_3d): x = [p (3), p' (3)], u = p''.
class Integrator2_3d final : public Model {
public:
  Integrator2_3d() {
    xlo_ = vec({-kInf, -kInf, -kInf, -0.5, -0.5, -0.5});
    xhi_ = vec({kInf, kInf, kInf, 0.5, 0.5, 0.5});
    ulo_ = vec({-2.0, -2.0, -2.0});
    uhi_ = vec({2.0, 2.0, 2.0});
    setFootprint(Footprint::disc(0.1));
  }
  std::string name() const override { return "integrator2_3d_v0"; }
  int stateDim() const override { return 6; }
  int controlDim() const override { return 3; }
  int workspaceDim() const override { return 3; }
  Vec dynamics(const Vec &x, const Vec &u) const override {
    Vec f(6);
    f << x.tail<3>(), u;
    return f;
  }
  void jacobians(const Vec &, const Vec &, Mat &fx, Mat &fu) const override {
    fx = Mat::Zero(6, 6);
    fu = Mat::Zero(6, 3);
    fx.block<3, 3>(0, 3).setIdentity();
    fu.block<3, 3>(3, 0).setIdentity();
  }
  double maxSpeed() const override { return xhi_.tail<3>().norm(); }
  double maxAcceleration() const override { return uhi_.norm(); }
  double cruiseSpeed() const override { return 0.8 * xhi_[3]; }
  std::optional<Vec> holdControl(const Vec &x) const override {
    if (x.tail<3>().isZero(0.0))
      return Vec::Zero(3);
    return std::nullopt;
  }
  std::vector<int> restIndices() const override { return {3, 4, 5}; }
  std::optional<Vec> brakeControl(const Vec &x, double dt) const override {
    return clampControl(Vec(-x.tail<3>() / dt));
  }
  Vec restState(const Eigen::Vector3d &p, double) const override {
    Vec x = Vec::Zero(6);
    x.head<3>() = p;
    return x;
  }
  Vec movingState(const Eigen::Vector3d &p, double, const Eigen::Vector3d &v, double) const override {
    Vec x(6);
    x << p, v;
    return x;
  }
};

} // namespace

ModelPtr doubleIntegrator() { return std::make_shared<DoubleIntegrator>(); }

ModelPtr integrator1() { return std::make_shared<Integrator1>(); }

ModelPtr integrator2_3d() { return std::make_shared<Integrator2_3d>(); }

} // namespace karc::builtin
