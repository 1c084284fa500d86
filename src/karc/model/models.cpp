// The built-in robot models (docs/formats.md, "Models") and dynobench's, by their db-CBS names.
#include "karc/model/model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

namespace karc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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

/// The paper's second-order quadrotor, x = [p, (phi, theta, psi), p', (phi', theta', psi')],
/// u = [T, tau_phi, tau_theta, tau_psi].
class Quadrotor final : public Model {
public:
  static constexpr double kMass = 1.0, kG = 9.81, kIxx = 0.01, kIyy = 0.01, kIzz = 0.02;
  Quadrotor() {
    const double a = std::numbers::pi / 4;
    xlo_ = vec({-kInf, -kInf, -kInf, -a, -a, -kInf, -1, -1, -1, -2, -2, -2});
    xhi_ = vec({kInf, kInf, kInf, a, a, kInf, 1, 1, 1, 2, 2, 2});
    ulo_ = vec({0.0, -0.1, -0.1, -0.1});
    uhi_ = vec({2.0 * kMass * kG, 0.1, 0.1, 0.1});
    angles_ = {3, 4, 5};
    setFootprint(Footprint::disc(0.2));
  }
  std::string name() const override { return "quadrotor"; }
  int stateDim() const override { return 12; }
  int controlDim() const override { return 4; }
  int workspaceDim() const override { return 3; }
  Vec dynamics(const Vec &x, const Vec &u) const override {
    const double cf = std::cos(x[3]), sf = std::sin(x[3]), ct = std::cos(x[4]), st = std::sin(x[4]);
    const double cp = std::cos(x[5]), sp = std::sin(x[5]), a = u[0] / kMass;
    Vec f(12);
    f.segment<6>(0) = x.segment<6>(6);
    f[6] = a * (cf * st * cp + sf * sp);
    f[7] = a * (cf * st * sp - sf * cp);
    f[8] = a * cf * ct - kG;
    f[9] = u[1] / kIxx;
    f[10] = u[2] / kIyy;
    f[11] = u[3] / kIzz;
    return f;
  }
  void jacobians(const Vec &x, const Vec &u, Mat &fx, Mat &fu) const override {
    fx = Mat::Zero(12, 12);
    fu = Mat::Zero(12, 4);
    fx.block<6, 6>(0, 6).setIdentity();
    const double cf = std::cos(x[3]), sf = std::sin(x[3]), ct = std::cos(x[4]), st = std::sin(x[4]);
    const double cp = std::cos(x[5]), sp = std::sin(x[5]), a = u[0] / kMass;
    // d/dphi, d/dtheta, d/dpsi of the three translational accelerations.
    fx(6, 3) = a * (-sf * st * cp + cf * sp);
    fx(6, 4) = a * (cf * ct * cp);
    fx(6, 5) = a * (-cf * st * sp + sf * cp);
    fx(7, 3) = a * (-sf * st * sp - cf * cp);
    fx(7, 4) = a * (cf * ct * sp);
    fx(7, 5) = a * (cf * st * cp + sf * sp);
    fx(8, 3) = -a * sf * ct;
    fx(8, 4) = -a * cf * st;
    fu(6, 0) = (cf * st * cp + sf * sp) / kMass;
    fu(7, 0) = (cf * st * sp - sf * cp) / kMass;
    fu(8, 0) = cf * ct / kMass;
    fu(9, 1) = 1.0 / kIxx;
    fu(10, 2) = 1.0 / kIyy;
    fu(11, 3) = 1.0 / kIzz;
  }
  double maxSpeed() const override { return std::sqrt(3.0); }
  /// Full thrust at the largest tilt: a bound on the horizontal acceleration.
  double maxAcceleration() const override { return uhi_[0] / kMass * std::sin(xhi_[3]); }
  double cruiseSpeed() const override { return 0.5; }
  std::optional<Vec> holdControl(const Vec &x) const override {
    if (x[3] == 0.0 && x[4] == 0.0 && x.tail<6>().isZero(0.0))
      return vec({kMass * kG, 0.0, 0.0, 0.0});
    return std::nullopt;
  }
  std::vector<int> restIndices() const override { return {3, 4, 6, 7, 8, 9, 10, 11}; }
  Vec restState(const Eigen::Vector3d &p, double yaw) const override {
    Vec x = Vec::Zero(12);
    x.head<3>() = p;
    x[5] = yaw;
    return x;
  }
  double heading(const Vec &x) const override { return x[5]; }
  double maxTurnRate() const override { return xhi_[11]; }
  Vec movingState(const Eigen::Vector3d &p, double yaw, const Eigen::Vector3d &v, double w) const override {
    Vec x = restState(p, yaw);
    x.segment<3>(6) = v;
    x[11] = w;
    return x;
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

/// dynobench's car with one trailer (car_with_trailers, car_first_order_with_1_trailers_0):
/// x = [x, y, theta0, theta1], u = [v, steering phi];
/// f = (v cos theta0, v sin theta0, v / l tan phi, v / d sin(theta0 - theta1)), l = 0.25 the
/// wheelbase, d = 0.5 the hitch length. The car's 0.5 x 0.25 box is centred at (x, y) and
/// turned by theta0; the trailer's 0.3 x 0.25 box is centred d behind it along theta1 and
/// turned by theta1. The hitch angle |theta0 - theta1| stays within pi/4 (AngleLimit).
class CarTrailer final : public Model {
public:
  static constexpr double kWheelbase = 0.25, kHitch = 0.5;
  CarTrailer() {
    xlo_ = vec({-kInf, -kInf, -kInf, -kInf});
    xhi_ = vec({kInf, kInf, kInf, kInf});
    ulo_ = vec({-0.1, -std::numbers::pi / 3});
    uhi_ = vec({0.5, std::numbers::pi / 3});
    angles_ = {2, 3};
    Footprint f;
    f.parts.push_back(FootprintPart::box({0.25, 0.125}, 2, {0.0, 0.0}));
    f.parts.push_back(FootprintPart::box({0.15, 0.125}, 3, {-kHitch, 0.0}));
    setFootprint(std::move(f));
  }
  std::string name() const override { return "car_first_order_with_1_trailers_0"; }
  int stateDim() const override { return 4; }
  int controlDim() const override { return 2; }
  int workspaceDim() const override { return 2; }
  Vec dynamics(const Vec &x, const Vec &u) const override {
    return vec({u[0] * std::cos(x[2]), u[0] * std::sin(x[2]), u[0] / kWheelbase * std::tan(u[1]),
                u[0] / kHitch * std::sin(x[2] - x[3])});
  }
  void jacobians(const Vec &x, const Vec &u, Mat &fx, Mat &fu) const override {
    fx = Mat::Zero(4, 4);
    fu = Mat::Zero(4, 2);
    const double c = std::cos(x[2]), s = std::sin(x[2]), t = std::tan(u[1]);
    const double sd = std::sin(x[2] - x[3]), cd = std::cos(x[2] - x[3]);
    fx(0, 2) = -u[0] * s;
    fx(1, 2) = u[0] * c;
    fx(3, 2) = u[0] / kHitch * cd;
    fx(3, 3) = -u[0] / kHitch * cd;
    fu(0, 0) = c;
    fu(1, 0) = s;
    fu(2, 0) = t / kWheelbase;
    fu(2, 1) = u[0] / kWheelbase * (1.0 + t * t);
    fu(3, 0) = sd / kHitch;
  }
  std::vector<AngleLimit> angleLimits() const override { return {{2, 3, std::numbers::pi / 4}}; }
  double maxSpeed() const override { return uhi_[0]; }
  std::optional<Vec> holdControl(const Vec &) const override { return Vec::Zero(2); }
  Vec restState(const Eigen::Vector3d &p, double yaw) const override { return vec({p.x(), p.y(), yaw, yaw}); }
  double heading(const Vec &x) const override { return x[2]; }
  double maxTurnRate() const override { return uhi_[0] / kWheelbase * std::tan(uhi_[1]); }
  /// theta1' = v / d sin(theta0 - theta1), |v| <= 0.5.
  double maxAngleRate(int i) const override { return i == 3 ? uhi_[0] / kHitch : maxTurnRate(); }
  /// On a turn of radius R for good the hitch settles at sin(theta0 - theta1) = d / R, so
  /// the hitch limit pi/4 bounds R below by d / sin(pi/4) = 0.71 m (the steering's own
  /// l / tan(pi/3) = 0.14 m binds only briefly).
  double minTurningRadius() const override {
    return std::max(kWheelbase / std::tan(uhi_[1]), kHitch / std::sin(std::numbers::pi / 4));
  }
  double maxReverseSpeed() const override { return -ulo_[0]; }
  /// Forward, the trailer dragged by the car: theta1 += ds / d sin(theta0 - theta1).
  /// Backward that drag is unstable (the hitch folds): the car reversing on a curvature
  /// k = dtheta0 / ds holds the hitch where the trailer turns as fast, sin(theta0 - theta1) = d k.
  Vec followState(const Vec &prev, const Eigen::Vector3d &p, double yaw, double ds) const override {
    if (ds >= 0.0)
      return vec({p.x(), p.y(), yaw, prev[3] + ds / kHitch * std::sin(prev[2] - prev[3])});
    const double k = (yaw - prev[2]) / ds;
    return vec({p.x(), p.y(), yaw, yaw - std::asin(std::clamp(kHitch * k, -1.0, 1.0))});
  }
};

} // namespace

ModelPtr makeModel(const std::string &name) {
  static const std::map<std::string, ModelPtr> models = [] {
    std::map<std::string, ModelPtr> m;
    // dynobench's unicycles are 0.5 x 0.25 m boxes turned with the heading; karc's own
    // unicycle1 / unicycle2 keep the 0.28 m disc of the paper's scenarios.
    const Footprint box = Footprint::box(0.25, 0.125, 2);
    m["unicycle1"] = std::make_shared<Unicycle1>("unicycle1", 0.5, Footprint::disc(0.28));
    auto u1box = std::make_shared<Unicycle1>("unicycle_first_order_0", 0.5, box);
    for (const char *n : {"unicycle_first_order_0", "unicycle1_v0", "unicycle_first_order"})
      m[n] = u1box;
    m["unicycle_first_order_0_sphere"] =
        std::make_shared<Unicycle1>("unicycle_first_order_0_sphere", 2.0, Footprint::disc(0.4));
    m["unicycle2"] = std::make_shared<Unicycle2>("unicycle2", Footprint::disc(0.28));
    auto u2box = std::make_shared<Unicycle2>("unicycle_second_order_0", box);
    for (const char *n : {"unicycle_second_order_0", "unicycle2_v0"})
      m[n] = u2box;
    auto di = std::make_shared<DoubleIntegrator>();
    for (const char *n : {"double_integrator", "double_integrator_0", "integrator2_2d_v0"})
      m[n] = di;
    auto si = std::make_shared<Integrator1>();
    for (const char *n : {"integrator1_2d_v0", "single_integrator", "single_integrator_0"})
      m[n] = si;
    m["integrator2_3d_v0"] = std::make_shared<Integrator2_3d>();
    m["car_first_order_with_1_trailers_0"] = std::make_shared<CarTrailer>();
    m["quadrotor"] = std::make_shared<Quadrotor>();
    return m;
  }();
  auto it = models.find(name);
  return it == models.end() ? nullptr : it->second;
}

std::vector<std::string> modelNames() {
  return {"unicycle1",         "unicycle_first_order_0",  "unicycle_first_order_0_sphere",
          "unicycle2",         "unicycle_second_order_0", "double_integrator",
          "integrator1_2d_v0", "integrator2_3d_v0",       "car_first_order_with_1_trailers_0",
          "quadrotor"};
}

} // namespace karc
