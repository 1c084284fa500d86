// Dubins and Reeds-Shepp curves for the car-like guides (car_curves.hpp): OMPL's state
// spaces give the curves, karc samples them for validity and splits them by direction.
#include "karc/engine/guide/car_curves.hpp"

#include "karc/model/model.hpp"

#include <ompl/base/ScopedState.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace karc::car {

namespace {

namespace ob = ompl::base;

/// Arc length between the samples a motion is validated at.
constexpr double kValidationStep = 0.05;

/// Where OMPL 1.5 snaps an angle to zero (its mod2pi: within 0.5e-6 below a full turn,
/// or -1e-7 to 0), with a margin.
constexpr double kSnapZone = 1e-6;
/// OMPL asserts the curve's end within 2e-6; snapping a first arc by e moves it by about
/// e times the rest of the word's length (in turning radii): tolerated up to a tenth.
constexpr double kSnapError = 2e-7;

double mod2pi(double x) { return x - 2.0 * std::numbers::pi * std::floor(x / (2.0 * std::numbers::pi)); }

/// Whether OMPL's snapping of this raw first arc, of a word whose other pieces reach
/// `reach` turning radii, trips its assertion.
bool snapTrips(double raw, double reach) {
  const double gap = 2.0 * std::numbers::pi - mod2pi(raw);
  return gap < kSnapZone && gap * reach > kSnapError;
}

/// Whether OMPL's curve from a to b computes a word whose first arc its snapping moves too
/// far (the normalisation of DubinsStateSpace::dubins; the words with a straight piece p:
/// LSL, RSR, RSL, LSR; the others reach no more than 2 pi).
bool snaps(const Pose &a, const Pose &b, double rho) {
  const double dx = b.x - a.x, dy = b.y - a.y, d = std::sqrt(dx * dx + dy * dy) / rho, th = std::atan2(dy, dx);
  const double alpha = mod2pi(a.yaw - th), beta = mod2pi(b.yaw - th);
  if (d < 1e-6 && std::abs(alpha - beta) < 1e-6)
    return false;
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  constexpr double kZero = -1e-7; // OMPL's test that a word exists
  if (const double tmp = 2. + d * d - 2. * (ca * cb + sa * sb - d * (sa - sb)); tmp >= kZero) {
    if (snapTrips(-alpha + std::atan2(cb - ca, d + sa - sb), std::sqrt(std::max(tmp, 0.0)) + 1.0))
      return true;
  }
  if (const double tmp = 2. + d * d - 2. * (ca * cb + sa * sb - d * (sb - sa)); tmp >= kZero) {
    if (snapTrips(alpha - std::atan2(ca - cb, d - sa + sb), std::sqrt(std::max(tmp, 0.0)) + 1.0))
      return true;
  }
  if (const double tmp = d * d - 2. + 2. * (ca * cb + sa * sb - d * (sa + sb)); tmp >= kZero) {
    const double p = std::sqrt(std::max(tmp, 0.0));
    if (snapTrips(alpha - (std::atan2(ca + cb, d - sa - sb) - std::atan2(2., p)), p + 2.0))
      return true;
  }
  if (const double tmp = -2. + d * d + 2. * (ca * cb + sa * sb + d * (sa + sb)); tmp >= kZero) {
    const double p = std::sqrt(std::max(tmp, 0.0));
    if (snapTrips(-alpha + (std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2., p)), p + 2.0))
      return true;
  }
  return false;
}

} // namespace

std::optional<std::array<double, 2>> CheckedDubinsStateSpace::turns(const Pose &a, const Pose &b) const {
  // Both directions: OMPL takes the shorter of the curves a-b and b-a (reversed).
  static constexpr double kTurns[] = {0.0, 3e-6, -3e-6, 1e-5, -1e-5, 3e-5, -3e-5};
  for (double da : kTurns)
    for (double db : kTurns) {
      const Pose ta{a.x, a.y, a.yaw + da}, tb{b.x, b.y, b.yaw + db};
      if (!snaps(ta, tb, rho_) && !snaps(tb, ta, rho_))
        return da == 0.0 && db == 0.0 ? std::nullopt : std::optional<std::array<double, 2>>({da, db});
    }
  return std::nullopt; // none found (never seen): the states as given
}

void CheckedDubinsStateSpace::turn(ob::State *s, double by) {
  if (by == 0.0)
    return;
  Pose p = getPose(s);
  p.yaw += by;
  setPose(s, p);
}

double CheckedDubinsStateSpace::distance(const ob::State *a, const ob::State *b) const {
  const auto t = turns(getPose(a), getPose(b));
  if (!t)
    return DubinsStateSpace::distance(a, b);
  ob::State *ca = cloneState(a), *cb = cloneState(b);
  turn(ca, (*t)[0]);
  turn(cb, (*t)[1]);
  const double d = DubinsStateSpace::distance(ca, cb);
  freeState(ca);
  freeState(cb);
  return d;
}

void CheckedDubinsStateSpace::interpolate(const ob::State *from, const ob::State *to, double t,
                                          ob::State *state) const {
  if (t <= 0.0 || t >= 1.0) {
    copyState(state, t <= 0.0 ? from : to);
    return;
  }
  const auto by = turns(getPose(from), getPose(to));
  if (!by) {
    DubinsStateSpace::interpolate(from, to, t, state);
    return;
  }
  ob::State *ca = cloneState(from), *cb = cloneState(to);
  turn(ca, (*by)[0]);
  turn(cb, (*by)[1]);
  DubinsStateSpace::interpolate(ca, cb, t, state);
  freeState(ca);
  freeState(cb);
}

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
    space_ = dubins_ = std::make_shared<CheckedDubinsStateSpace>(rho);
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
  const Pose ends[] = {getPose(sa.get()), getPose(sb.get())};
  if (!reverse_)
    if (const auto t = dubins_->turns(ends[0], ends[1])) {
      CheckedDubinsStateSpace::turn(sa.get(), (*t)[0]);
      CheckedDubinsStateSpace::turn(sb.get(), (*t)[1]);
    }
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
  // The ends as given (a checked heading is a few micro-radians off).
  for (size_t k = 0; k < ts.size(); ++k)
    if (ts[k] <= 0.0 || ts[k] >= 1.0)
      poses[k] = ends[ts[k] <= 0.0 ? 0 : 1];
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
