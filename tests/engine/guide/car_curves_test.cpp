#include "karc/engine/guide/car_curves.hpp"

#include <ompl/base/ScopedState.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace karc::car {
namespace {

namespace ob = ompl::base;

// RRT-Connect's own steps with OMPL 1.5's Dubins curves: a state part way along a curve,
// then the curve on from it to the same target. Plain DubinsStateSpace aborts on such
// pairs (its assertion that the snapped curve still ends within 2e-6) within the first
// 50,000 of these (turning radius 0.46 m, a 5 m square); the checked space does not.
TEST(CarCurves, CheckedDubinsSurvivesRrtConnectsInterpolation) {
  const double rho = 0.46;
  auto space = std::make_shared<CheckedDubinsStateSpace>(rho);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0);
  bounds.setHigh(5);
  space->setBounds(bounds);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ob::ScopedState<> a(space), s(space), x(space), y(space);
  const auto random = [&](ob::ScopedState<> &st) { setPose(st.get(), {5 * u(rng), 5 * u(rng), 2 * M_PI * u(rng)}); };
  for (int i = 0; i < 200'000; ++i) {
    random(a);
    random(s);
    space->interpolate(a.get(), s.get(), u(rng), x.get());
    const double d = space->distance(x.get(), s.get());
    ASSERT_TRUE(std::isfinite(d));
    space->interpolate(x.get(), s.get(), u(rng), y.get());
  }
  // The ends of an interpolation are the states given.
  space->interpolate(a.get(), s.get(), 1.0, x.get());
  EXPECT_TRUE(space->equalStates(x.get(), s.get()));
  space->interpolate(a.get(), s.get(), 0.0, x.get());
  EXPECT_TRUE(space->equalStates(x.get(), a.get()));
}

} // namespace
} // namespace karc::car
