// The kinodynamic RRT's feedback steering: the LQR gain, and the rest feedback bringing a
// tilted, rotating quadrotor to hover within its bounds.
#include "karc/engine/kinorrt/feedback.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace karc::kinorrt {
namespace {

// x+ = x + u with unit weights: the Riccati fixed point is the golden ratio phi, K = phi / (1 + phi).
TEST(LqrGain, ScalarIntegrator) {
  const Mat one = Mat::Identity(1, 1);
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  EXPECT_NEAR(lqrGain(one, one, one, one)(0, 0), phi / (1.0 + phi), 1e-9);
}

TEST(RestFeedback, OnlyModelsWithoutABrakingLaw) {
  for (const auto &name : modelNames())
    EXPECT_EQ(steersByFeedback(*makeModel(name)), name == "quadrotor") << name;
}

/// Closed loop from x towards ref: every state and control within bounds; returns the
/// number of steps until the state is within `within` of ref (-1: not in `steps`).
int stepsToReach(const Model &m, Vec x, const Vec &ref, double within, int steps) {
  const RestFeedback fb(m, kMaxStepDuration);
  for (int n = 1; n <= steps; ++n) {
    const Vec u = fb.control(x, ref);
    EXPECT_EQ(u, m.clampControl(u));
    x = m.step(x, u, kMaxStepDuration);
    EXPECT_TRUE(m.withinBounds(x)) << "step " << n;
    if (m.distance(x, ref) <= within)
      return n;
  }
  return -1;
}

TEST(RestFeedback, TiltedRotatingQuadrotorReachesHover) {
  const ModelPtr m = makeModel("quadrotor");
  const Vec hover = m->restState({5, 3, 1.5}, 0.0);
  // 0.6 m off, tilted, moving and turning about all three axes.
  const Vec x = vec({4.5, 3.2, 1.3, 0.15, -0.1, 0.4, 0.3, -0.3, 0.2, 0.5, -0.5, 0.5});
  const int inGoal = stepsToReach(*m, x, hover, 0.5, 300);
  EXPECT_GT(inGoal, 0);
  EXPECT_LE(inGoal, 20); // the quadrotor-cross goal region within 2 s
  EXPECT_GT(stepsToReach(*m, x, hover, 1e-3, 300), 0);
  // Headed the other way: the gain of its own heading bin turns it back.
  Vec turned = x;
  turned[5] = 2.5;
  EXPECT_GT(stepsToReach(*m, turned, hover, 1e-3, 300), 0);
}

// A reference 4 m away is approached as if 1 m away: the speed stays within the bound.
TEST(RestFeedback, FarReferenceWithinBounds) {
  const ModelPtr m = makeModel("quadrotor");
  EXPECT_GT(stepsToReach(*m, m->restState({1, 3, 1.5}, 0.0), m->restState({5, 3, 1.5}, 0.0), 1e-2, 300), 0);
}

} // namespace
} // namespace karc::kinorrt
