#include "karc/check/motion.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

Motion line(Eigen::Vector3d a, Eigen::Vector3d b, double t0, double t1, double r) {
  Motion m;
  m.pos = {a, b};
  m.times = {t0, t1};
  m.radius = r;
  return m;
}

TEST(Motion, CrossingBetweenKnotsIsFound) {
  // Two robots swap through the same point; at the knots (t = 0, 1) they are far apart.
  const Motion a = line({0, 0, 0}, {2, 0, 0}, 0, 1, 0.2);
  const Motion b = line({2, 0, 0}, {0, 0, 0}, 0, 1, 0.2);
  auto c = firstConflict(a, b);
  ASSERT_TRUE(c.has_value());
  // |2 - 4t| < 0.4  first at t = 0.4.
  EXPECT_NEAR(c->time, 0.4, 1e-9);
  EXPECT_NEAR(minClearance(a, b), -0.4, 1e-9);
}

TEST(Motion, FinishedRobotStaysAtItsLastState) {
  const Motion a = line({0, 0, 0}, {1, 0, 0}, 0, 1, 0.1);
  const Motion b = line({1, 2, 0}, {1, 0.5, 0}, 0, 3, 0.1);
  auto c = firstConflict(a, b);
  EXPECT_FALSE(c.has_value());
  const Motion b2 = line({1, 2, 0}, {1, 0.1, 0}, 0, 3, 0.1);
  c = firstConflict(a, b2);
  ASSERT_TRUE(c.has_value());
  EXPECT_GT(c->time, 1.0);
}

} // namespace
} // namespace karc
