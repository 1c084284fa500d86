// Dubins and Reeds-Shepp curves for the car-like guides (car_curves.hpp): OMPL's state
// spaces give the curves, karc samples them for validity and splits them by direction.
#include "karc/engine/guide/car_curves.hpp"

#include "karc/model/model.hpp"

#include <ompl/base/ScopedState.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace karc::car {

namespace {

namespace ob = ompl::base;

/// Arc length between the samples a motion is validated at.
constexpr double kValidationStep = 0.05;

} // namespace

void setPose(ob::State *s, const Pose &p) {
  auto *se = s->as<ob::SE2StateSpace::StateType>();
  se->setXY(p.x, p.y);
  // OMPL's SO(2) bounds are [-pi, pi): pi itself counts as out of bounds.
  const double yaw = wrapAngle(p.yaw);
  se->setYaw(yaw >= std::numbers::pi ? yaw - 2.0 * std::numbers::pi : yaw);
}

Pose getPose(const ob::State *s) {
  const auto *se = s->as<ob::SE2StateSpace::StateType>();
  return {se->getX(), se->getY(), se->getYaw()};
}

Curves::Curves(const Environment &env, double rho, bool reverse, double clearance, double forward, double backward)
    : env_(env), rho_(rho), reverse_(reverse), clearance_(clearance), forward_(forward), backward_(backward) {
  if (reverse)
    space_ = reeds_ = std::make_shared<ob::ReedsSheppStateSpace>(rho);
  else
    space_ = dubins_ = std::make_shared<ob::DubinsStateSpace>(rho);
  ob::RealVectorBounds b(2);
  for (unsigned k = 0; k < 2; ++k) {
    b.setLow(k, env.min[k]);
    b.setHigh(k, env.max[k]);
  }
  space_->setBounds(b);
}

double Curves::length(const Pose &a, const Pose &b) const {
  ob::ScopedState<> sa(space_), sb(space_);
  setPose(sa.get(), a);
  setPose(sb.get(), b);
  return space_->distance(sa.get(), sb.get());
}

std::vector<Pose> Curves::at(const Pose &a, const Pose &b, const std::vector<double> &ts) const {
  ob::ScopedState<> sa(space_), sb(space_), out(space_);
  setPose(sa.get(), a);
  setPose(sb.get(), b);
  std::vector<Pose> poses;
  poses.reserve(ts.size());
  bool first = true;
  ob::ReedsSheppStateSpace::ReedsSheppPath rs;
  ob::DubinsStateSpace::DubinsPath dubins;
  for (double t : ts) {
    if (reverse_)
      reeds_->interpolate(sa.get(), sb.get(), t, first, rs, out.get());
    else
      dubins_->interpolate(sa.get(), sb.get(), t, first, dubins, out.get());
    poses.push_back(getPose(out.get()));
  }
  return poses;
}

std::vector<Piece> Curves::pieces(const Pose &a, const Pose &b) const {
  if (!reverse_)
    return {Piece{}};
  ob::ScopedState<> sa(space_), sb(space_);
  setPose(sa.get(), a);
  setPose(sb.get(), b);
  const auto path = reeds_->reedsShepp(sa.get(), sb.get());
  std::vector<Piece> out;
  double s = 0.0;
  for (double l : path.length_) {
    if (std::abs(l) < 1e-12)
      continue;
    const int dir = l > 0 ? 1 : -1;
    const double t0 = s / path.totalLength_, t1 = (s + std::abs(l)) / path.totalLength_;
    if (!out.empty() && out.back().dir == dir)
      out.back().t1 = t1;
    else
      out.push_back({t0, t1, dir});
    s += std::abs(l);
  }
  if (out.empty())
    out.push_back(Piece{});
  out.back().t1 = 1.0;
  return out;
}

double Curves::seconds(const Pose &a, const Pose &b) const {
  const double len = length(a, b);
  double t = 0.0;
  for (const Piece &p : pieces(a, b))
    t += (p.t1 - p.t0) * len / speed(p.dir);
  return t;
}

bool Curves::valid(const Pose &p) const {
  return env_.inside(p.position()) && env_.collidingObstacle(p.position(), clearance_) < 0;
}

size_t Curves::validPrefix(const Pose &a, const Pose &b, std::vector<Pose> &poses) const {
  const double len = length(a, b);
  if (!std::isfinite(len))
    return 0;
  const int n = std::max(1, static_cast<int>(std::ceil(len / kValidationStep)));
  std::vector<double> ts;
  for (int k = 0; k <= n; ++k)
    ts.push_back(static_cast<double>(k) / n);
  poses = at(a, b, ts);
  const double arc = len / n;
  const double sagitta = rho_ * (1.0 - std::cos(std::min(arc / (2.0 * rho_), std::numbers::pi / 2)));
  if (!valid(poses.front()))
    return 0;
  for (size_t k = 0; k + 1 < poses.size(); ++k)
    if (!env_.inside(poses[k + 1].position()) ||
        env_.collidingObstacle(poses[k].position(), poses[k + 1].position(), clearance_ + sagitta) >= 0)
      return k + 1;
  return poses.size();
}

bool Curves::validMotion(const Pose &a, const Pose &b) const {
  std::vector<Pose> poses;
  return validPrefix(a, b, poses) == poses.size();
}

} // namespace karc::car
