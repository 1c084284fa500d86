// The joint layout of the kinodynamic RRT and the exact validity of its steps (layout.hpp).
#include "karc/engine/kinorrt/layout.hpp"

#include "karc/check/checker.hpp"
#include "karc/check/footprint_check.hpp"

#include <algorithm>
#include <cmath>

namespace karc::kinorrt {

bool hitsObstacle(const Environment &env, const RobotQuery &q, const Vec &x, const Vec &y) {
  if (q.footprint.isDiscOfRadius())
    return env.collidingObstacle(q.model->position(x), q.model->position(y), q.radius) >= 0;
  return sweptObstacle(env, q.footprint, *q.model, x, y) >= 0;
}

Layout::Layout(const KinoRrtProblem &p) : pb(&p) {
  for (const auto &q : p.robots) {
    xOff.push_back(xDim);
    uOff.push_back(uDim);
    for (int k = 0; k < q.model->stateDim(); ++k)
      angle.push_back(0);
    for (int k : q.model->angleIndices())
      angle[static_cast<size_t>(xDim + k)] = 1;
    xDim += q.model->stateDim();
    feedback.push_back(steersByFeedback(*q.model) ? std::make_shared<const RestFeedback>(*q.model, kDt) : nullptr);
    uDim += controlBlock(feedback.size() - 1);
    const bool disc = q.footprint.isDiscOfRadius();
    cover.push_back(disc ? std::vector<FootprintPart>{} : q.footprint.cover().parts);
    shape.push_back(q.shape());
  }
  angle.push_back(0); // time
  brakes = p.restAtEnd;
  for (const auto &q : p.robots)
    brakes = brakes && q.model->brakeControl(q.model->restState(Eigen::Vector3d::Zero(), 0.0), kDt).has_value();
}

Vec Layout::blockControl(const double *b, size_t i, const Vec &x) const {
  const int c = model(i).controlDim();
  if (feedback[i] && b[c] > 0.5)
    return feedback[i]->control(x, Eigen::Map<const Vec>(b + c + 1, model(i).stateDim()));
  return Eigen::Map<const Vec>(b, c);
}

Vec Layout::constantBlock(size_t i, const Vec &c) const {
  Vec b = Vec::Zero(controlBlock(i));
  b.head(c.size()) = c;
  return b;
}

Vec Layout::feedbackBlock(size_t i, const Vec &ref) const {
  const int c = model(i).controlDim();
  Vec b = Vec::Zero(controlBlock(i));
  b[c] = 1.0;
  b.tail(ref.size()) = ref;
  return b;
}

Motion Layout::motion(size_t i, const std::vector<Vec> &xs, const std::vector<double> &ts) const {
  const RobotQuery &q = pb->robots[i];
  return motionOf(*q.model, cover[i], xs, ts, q.radius);
}

bool Layout::pairTouches(size_t i, size_t j, const Vec &xi, const Vec &yi, const Vec &xj, const Vec &yj, double t0,
                         double t1) const {
  const Model &mi = model(i), &mj = model(j);
  const double lim = pb->robots[i].radius + pb->robots[j].radius + kMargin;
  const bool near =
      closestApproach(mj.position(xj) - mi.position(xi), mj.position(yj) - mi.position(yi), lim).firstBelow >= 0;
  if (!near || discPair(i, j))
    return near;
  const BodyMotion a{&mi, &shape[i], {xi, yi}, {t0, t1}}, b{&mj, &shape[j], {xj, yj}, {t0, t1}};
  return firstContact(a, b, t0, t1).has_value();
}

bool Layout::freeFrom(size_t i, const Vec &x, double t) const {
  const Motion stand = motion(i, {x}, {t});
  for (const auto &k : pb->keepOuts)
    if (firstConflict(stand, k, t, std::numeric_limits<double>::max(), -kMargin))
      return false;
  for (const auto &k : pb->boundedKeepOuts)
    if (applies(k, i) && k.motion.end() >= t && firstConflict(stand, k.motion, t, k.motion.end(), -kMargin))
      return false;
  return true;
}

void pushBrakeStep(const Model &model, const Vec &u, double dt, Trajectory &t) {
  t.push(model, u, dt);
  for (int k : model.restIndices())
    if (std::abs(t.states.back()[k]) < kRestSnap)
      t.states.back()[k] = 0.0;
}

std::optional<std::vector<Trajectory>> Layout::brake(std::vector<Vec> x, double t) const {
  std::vector<Trajectory> tails(size());
  for (size_t i = 0; i < size(); ++i)
    tails[i].states = {x[i]};
  for (int n = 0;; ++n) {
    bool rest = true;
    for (size_t i = 0; i < size(); ++i)
      rest = rest && model(i).holdControl(x[i]).has_value();
    if (rest)
      return tails;
    if (n == kMaxBrakeSteps)
      return std::nullopt;
    std::vector<Vec> y(size());
    for (size_t i = 0; i < size(); ++i) {
      const Model &m = model(i);
      const std::optional<Vec> hold = m.holdControl(x[i]);
      pushBrakeStep(m, hold ? *hold : *m.brakeControl(x[i], kDt), kDt, tails[i]);
      y[i] = tails[i].states.back();
    }
    if (!validStep(x, y, t))
      return std::nullopt;
    t += kDt;
    x.swap(y);
  }
}

bool Layout::validStep(const std::vector<Vec> &x, const std::vector<Vec> &y, double t) const {
  const Environment &env = *pb->env;
  for (size_t i = 0; i < size(); ++i) {
    const Model &m = model(i);
    if (!m.withinBounds(y[i]))
      return false;
    if (!env.inside(m.position(y[i])) || hitsObstacle(env, pb->robots[i], x[i], y[i]))
      return false;
    if (!pb->keepOuts.empty() || !pb->boundedKeepOuts.empty()) {
      const Motion piece = motion(i, {x[i], y[i]}, {t, t + kDt});
      for (const auto &k : pb->keepOuts)
        if (firstConflict(piece, k, t, t + kDt, -kMargin))
          return false;
      for (const auto &k : pb->boundedKeepOuts) {
        if (!applies(k, i) || k.motion.end() < t || k.motion.start() > t + kDt)
          continue;
        if (firstConflict(piece, k.motion, std::max(t, k.motion.start()), std::min(t + kDt, k.motion.end()), -kMargin))
          return false;
      }
    }
  }
  for (size_t i = 0; i < size(); ++i)
    for (size_t j = i + 1; j < size(); ++j)
      if (pairTouches(i, j, x[i], y[i], x[j], y[j], t, t + kDt))
        return false;
  return true;
}

bool validStart(const Layout &l) {
  const KinoRrtProblem &p = *l.pb;
  std::vector<Vec> x;
  for (const auto &q : p.robots)
    x.push_back(q.start);
  for (size_t i = 0; i < l.size(); ++i) {
    const Eigen::Vector3d s = p.robots[i].model->position(x[i]);
    if (!p.env->inside(s) || hitsObstacle(*p.env, p.robots[i], x[i], x[i]))
      return false;
  }
  // A zero-length step at the start: pairwise and keep-out clearance at t0.
  for (size_t i = 0; i < l.size(); ++i)
    for (size_t j = i + 1; j < l.size(); ++j)
      if (l.discPair(i, j) ? (l.model(i).position(x[i]) - l.model(j).position(x[j])).norm() <
                                 p.robots[i].radius + p.robots[j].radius + kMargin
                           : l.pairTouches(i, j, x[i], x[i], x[j], x[j], p.t0, p.t0))
        return false;
  for (size_t i = 0; i < l.size(); ++i) {
    const Motion here = l.motion(i, {x[i]}, {p.t0});
    for (const auto &k : p.keepOuts)
      if (firstConflict(here, k, p.t0, p.t0, -kMargin))
        return false;
    for (const auto &k : p.boundedKeepOuts)
      if (l.applies(k, i) && k.motion.start() <= p.t0 && p.t0 <= k.motion.end() &&
          firstConflict(here, k.motion, p.t0, p.t0, -kMargin))
        return false;
  }
  return true;
}

/// With goalMustStayFree, a keep-out that ends (and so stays forever) closer to a robot's goal
/// region than the two footprints allow makes the goal unreachable: no need to search.
bool goalBlockedForever(const Layout &l) {
  const KinoRrtProblem &p = *l.pb;
  if (!p.goalMustStayFree)
    return false;
  for (const auto &q : p.robots)
    for (const auto &k : p.keepOuts)
      if ((k.pos.back() - q.model->position(q.goal)).norm() + q.goalTolerance < q.radius + k.radius)
        return true;
  return false;
}

void addBrakingTails(const Layout &l, std::vector<Trajectory> &trajs) {
  if (!l.brakes)
    return;
  std::vector<Vec> ends;
  for (const auto &t : trajs)
    ends.push_back(t.states.back());
  const auto tails = l.brake(ends, l.pb->t0 + trajs.front().duration());
  if (!tails)
    return; // cannot happen after the goal test; accepted() then refuses the ends
  for (size_t i = 0; i < trajs.size(); ++i)
    trajs[i].append((*tails)[i]);
}

bool accepted(const Layout &l, const std::vector<Trajectory> &trajs) {
  const KinoRrtProblem &p = *l.pb;
  std::vector<Motion> motions;
  for (size_t i = 0; i < l.size(); ++i) {
    const int ri = static_cast<int>(i);
    if (!checkTrajectory(*p.env, p.robots[i], trajs[i], ri, p.t0).empty())
      return false;
    if (l.brakes && !l.model(i).holdControl(trajs[i].states.back()))
      return false;
    motions.push_back(motionOf(l.model(i), p.robots[i].footprint, trajs[i], p.robots[i].radius, p.t0));
    const double until = p.goalMustStayFree ? std::numeric_limits<double>::max() : motions.back().end();
    for (const auto &k : p.keepOuts)
      if (firstConflict(motions.back(), k, p.t0, until))
        return false;
    for (const auto &k : p.boundedKeepOuts) {
      const double from = std::max(p.t0, k.motion.start()), to = std::min(until, k.motion.end());
      if (l.applies(k, i) && from <= to && firstConflict(motions.back(), k.motion, from, to))
        return false;
    }
  }
  for (size_t i = 0; i < l.size(); ++i)
    for (size_t j = i + 1; j < l.size(); ++j) {
      if (l.discPair(i, j)) {
        if (firstConflict(motions[i], motions[j]))
          return false;
        continue;
      }
      const BodyMotion a = bodyMotionOf(l.model(i), l.shape[i], trajs[i], p.t0);
      const BodyMotion b = bodyMotionOf(l.model(j), l.shape[j], trajs[j], p.t0);
      if (firstContact(a, b, -1e300, 1e300))
        return false;
    }
  return true;
}

} // namespace karc::kinorrt
