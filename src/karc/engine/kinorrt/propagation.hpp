// The kinodynamic RRT's propagator and goal region (kinorrt.cpp): Euler steps checked as
// the checker checks them, and the joint goal with its braking and staying-free tests.
#pragma once

#include "karc/engine/kinorrt/layout.hpp"

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/StatePropagator.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

namespace karc::kinorrt {

namespace ob = ompl::base;
namespace oc = ompl::control;

/// Euler steps of 0.1 s; a step that the checker would reject leaves a NaN time, which the
/// validity checker refuses, so propagateWhileValid stops exactly there.
class EulerPropagator : public oc::StatePropagator {
public:
  EulerPropagator(const oc::SpaceInformationPtr &si, const Layout &l) : oc::StatePropagator(si), l_(l) {}
  void propagate(const ob::State *from, const oc::Control *u, double duration, ob::State *to) const override;

private:
  const Layout &l_;
};

/// Every robot within its goal tolerance; with goalMustStayFree, also free of keep-outs there from now on.
class JointGoal : public ob::GoalSampleableRegion {
public:
  JointGoal(const ob::SpaceInformationPtr &si, const Layout &l) : ob::GoalSampleableRegion(si), l_(l) {
    threshold_ = 0.0;
  }
  double distanceGoal(const ob::State *s) const override;
  bool isSatisfied(const ob::State *s, double *dist) const override;
  bool isSatisfied(const ob::State *s) const override { return isSatisfied(s, nullptr); }
  void sampleGoal(ob::State *s) const override;
  unsigned int maxSampleCount() const override { return 1; }

private:
  const Layout &l_;
};

} // namespace karc::kinorrt
