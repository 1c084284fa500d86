// The kinodynamic RRT's samplers (kinorrt.cpp): the state sampler with its per-robot goal
// bias, and the directed control sampler that steers robot by robot.
#pragma once

#include "karc/engine/kinorrt/layout.hpp"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/control/DirectedControlSampler.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

#include <cstdint>

namespace karc::kinorrt {

namespace ob = ompl::base;
namespace oc = ompl::control;

/// Samples in two modes. Mostly uniform, but each robot's part is its goal with probability
/// kRobotGoalBias, independently per robot: the tree grows towards configurations where some
/// robots have arrived while others still manoeuvre (a joint goal bias alone almost never
/// samples those). With probability kNearGoalMode every robot's part is its goal or a state
/// near it: this fills the joint goal's neighbourhood with other headings and offsets, from
/// which a nonholonomic robot corrects a sideways offset that steering straight at the goal
/// cannot, while the others stay where they are.
class GoalBiasedSampler : public ob::RealVectorStateSampler {
public:
  GoalBiasedSampler(const ob::StateSpace *s, const Layout &l, std::uint_fast32_t seed)
      : ob::RealVectorStateSampler(s), l_(l) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State *state) override;

private:
  /// Robot i's position part of v, when its footprint's disc there is not free, drawn again
  /// until it is (at most kFreeTries draws): for a robot steered by feedback, which flies
  /// towards the sampled position (into a wall, were it inside one).
  void sampleFreePosition(double *v, size_t i, const ob::RealVectorBounds &b);
  const Layout &l_;
};

/// Per robot, the best of kCandidates uniform controls, the hold control and, for a robot
/// steered by feedback (feedback.hpp), the feedback towards the rest at the target's
/// position and heading, for the number of steps (1..10) at which the robots together come
/// closest; then propagated while valid, as OMPL's SimpleDirectedControlSampler does. The robots'
/// dynamics are independent, so the per-robot choices combine.
class PerRobotDirectedSampler : public oc::DirectedControlSampler {
public:
  PerRobotDirectedSampler(const oc::SpaceInformation *si, const Layout &l, std::uint_fast32_t seed, int *calls)
      : oc::DirectedControlSampler(si), l_(l), calls_(calls) {
    rng_.setLocalSeed(seed);
  }
  unsigned int sampleTo(oc::Control *c, const ob::State *source, ob::State *dest) override;
  unsigned int sampleTo(oc::Control *c, const oc::Control *, const ob::State *source, ob::State *dest) override {
    return sampleTo(c, source, dest);
  }

private:
  const Layout &l_;
  ompl::RNG rng_;
  int *calls_;
};

} // namespace karc::kinorrt
