// The kinodynamic RRT's propagator and goal (propagation.hpp).
#include "karc/engine/kinorrt/propagation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace karc::kinorrt {

void EulerPropagator::propagate(const ob::State *from, const oc::Control *u, double duration, ob::State *to) const {
  const double *xv = from->as<ob::RealVectorStateSpace::StateType>()->values;
  const double *uv = u->as<oc::RealVectorControlSpace::ControlType>()->values;
  double *yv = to->as<ob::RealVectorStateSpace::StateType>()->values;
  std::vector<Vec> x(l_.size()), y(l_.size());
  for (size_t i = 0; i < l_.size(); ++i)
    x[i] = l_.state(xv, i);
  double t = xv[l_.timeIndex()];
  bool ok = !std::isnan(t);
  for (long n = std::max(1L, std::lround(duration / kDt)); n > 0 && ok; --n) {
    for (size_t i = 0; i < l_.size(); ++i)
      y[i] = l_.model(i).step(x[i], l_.control(uv, i, x[i]), kDt);
    ok = l_.validStep(x, y, t);
    t += kDt;
    x.swap(y);
  }
  for (size_t i = 0; i < l_.size(); ++i)
    Eigen::Map<Vec>(yv + l_.xOff[i], x[i].size()) = x[i];
  yv[l_.timeIndex()] = ok ? t : std::numeric_limits<double>::quiet_NaN();
}

double JointGoal::distanceGoal(const ob::State *s) const {
  const double *v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  double d = 0.0;
  for (size_t i = 0; i < l_.size(); ++i) {
    const RobotQuery &q = l_.pb->robots[i];
    d += std::max(0.0, q.model->distance(l_.state(v, i), q.goal) - q.goalTolerance);
  }
  return d;
}

bool JointGoal::isSatisfied(const ob::State *s, double *dist) const {
  const double d = distanceGoal(s);
  if (dist)
    *dist = d;
  if (d > 0.0)
    return false;
  const double *v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  std::vector<Vec> x(l_.size());
  for (size_t i = 0; i < l_.size(); ++i)
    x[i] = l_.state(v, i);
  double t = v[l_.timeIndex()];
  if (l_.brakes) {
    const auto tails = l_.brake(x, t);
    if (!tails)
      return false;
    for (size_t i = 0; i < l_.size(); ++i) {
      const RobotQuery &q = l_.pb->robots[i];
      x[i] = (*tails)[i].states.back();
      if (!(q.model->distance(x[i], q.goal) <= q.goalTolerance))
        return false;
    }
    t += (*tails)[0].duration();
  }
  if (!l_.pb->goalMustStayFree || (l_.pb->keepOuts.empty() && l_.pb->boundedKeepOuts.empty()))
    return true;
  for (size_t i = 0; i < l_.size(); ++i)
    if (!l_.freeFrom(i, x[i], t))
      return false;
  return true;
}

void JointGoal::sampleGoal(ob::State *s) const {
  double *v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  for (size_t i = 0; i < l_.size(); ++i)
    Eigen::Map<Vec>(v + l_.xOff[i], l_.model(i).stateDim()) = l_.pb->robots[i].goal;
  v[l_.timeIndex()] = l_.pb->t0;
}

} // namespace karc::kinorrt
