// dynobench's car with one trailer (builtin_models.hpp): its kinematics, hitch limit,
// turning radius and how the trailer follows the car along a guide.
#include "karc/model/builtin_models.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace karc::builtin {
namespace {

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

ModelPtr carTrailer() { return std::make_shared<CarTrailer>(); }

} // namespace karc::builtin
