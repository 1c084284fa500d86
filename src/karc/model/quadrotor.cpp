// The paper's second-order quadrotor (builtin_models.hpp): thrust and three torques.
#include "karc/model/builtin_models.hpp"

#include <cmath>
#include <numbers>

namespace karc::builtin {
namespace {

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

} // namespace

ModelPtr quadrotor() { return std::make_shared<Quadrotor>(); }

} // namespace karc::builtin
