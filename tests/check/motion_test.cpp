#include "karc/check/motion.hpp"

#include "karc/check/footprint_check.hpp"
#include "karc/model/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <random>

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

TEST(Motion, WindowLimitsTheSearch) {
  const Motion a = line({0, 0, 0}, {2, 0, 0}, 0, 1, 0.2);
  const Motion b = line({2, 0, 0}, {0, 0, 0}, 0, 1, 0.2);
  // Overlapping while |2 - 4t| < 0.4, i.e. t in (0.4, 0.6).
  EXPECT_FALSE(firstConflict(a, b, 0.0, 0.39).has_value());
  EXPECT_FALSE(firstConflict(a, b, 0.61, 1.0).has_value());
  auto c = firstConflict(a, b, 0.5, 0.55);
  ASSERT_TRUE(c.has_value());
  EXPECT_DOUBLE_EQ(c->time, 0.5);
  c = firstConflict(a, b, 0.45, 0.45); // a single instant
  ASSERT_TRUE(c.has_value());
  EXPECT_DOUBLE_EQ(c->time, 0.45);
}

TEST(Motion, WindowsOutsideBothMotionsSeeTheirEnds) {
  // Both finished by t = 1, ending 0.3 apart (radii 0.2): they overlap forever after.
  const Motion a = line({0, 0, 0}, {1, 0, 0}, 0, 1, 0.2);
  const Motion b = line({1.3, 2, 0}, {1.3, 0, 0}, 0, 1, 0.2);
  auto c = firstConflict(a, b, 5.0, 6.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->time, 5.0);
  // Before either starts they are at their first knots, far apart.
  const Motion late = line({1.3, 2, 0}, {1.3, 0, 0}, 10, 11, 0.2);
  EXPECT_FALSE(firstConflict(a, late, 0.0, 9.0).has_value());
  EXPECT_TRUE(firstConflict(a, late, 0.0, 11.0).has_value());
}

TEST(Motion, RepeatedKnotTimesAreWalkedThrough) {
  Motion a;
  a.pos = {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  a.times = {0, 1, 1, 2};
  a.radius = 0.1;
  const Motion b = line({1.5, 1, 0}, {1.5, -1, 0}, 0, 2, 0.1);
  // b crosses y = 0 at t = 1; a is at x = 1 then: 0.5 apart. At t = 1.5 a is at 1.5, b at y = -0.5.
  EXPECT_FALSE(firstConflict(a, b).has_value());
  EXPECT_NEAR(minClearance(a, b), std::sqrt(0.125) - 0.2, 1e-12);
}

TEST(Motion, FirstConflictAgreesWithDenseSampling) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0, 1);
  auto random = [&] {
    Motion m;
    m.radius = 0.1 + 0.2 * u(rng);
    double t = u(rng);
    Eigen::Vector3d p(3 * u(rng), 3 * u(rng), 0);
    for (int k = 0; k < 8; ++k) {
      m.times.push_back(t);
      m.pos.push_back(p);
      t += 0.05 + 0.3 * u(rng);
      p += Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, 0);
    }
    return m;
  };
  int conflicts = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Motion a = random(), b = random();
    const double limit = a.radius + b.radius;
    const auto c = firstConflict(a, b, 0.0, 4.0);
    double sampledFirst = -1, sampledMin = 1e300;
    // Conflicts are reported from the first knot of either motion on (both stand still before).
    for (double t = std::min(a.start(), b.start()); t <= 4.0; t += 1e-4) {
      const double d = (a.at(t) - b.at(t)).norm();
      sampledMin = std::min(sampledMin, d);
      if (sampledFirst < 0 && d < limit - 1e-6)
        sampledFirst = t;
    }
    EXPECT_LE(minClearance(a, b, 0.0, 4.0), sampledMin - limit + 1e-12);
    EXPECT_GE(minClearance(a, b, 0.0, 4.0), sampledMin - limit - 1e-3);
    if (sampledFirst >= 0) {
      ASSERT_TRUE(c.has_value()) << trial;
      EXPECT_LE(c->time, sampledFirst + 1e-12);
      ++conflicts;
    }
    if (c) {
      EXPECT_LE((a.at(c->time) - b.at(c->time)).norm(), limit + 1e-9) << trial;
      if (c->time > std::max(0.0, std::min(a.start(), b.start())) + 1e-4) // not overlapping from the outset
        EXPECT_GE((a.at(c->time - 1e-4) - b.at(c->time - 1e-4)).norm(), limit - 1e-3) << trial;
    }
  }
  EXPECT_GT(conflicts, 20); // the sample exercises both outcomes
  EXPECT_LT(conflicts, 280);
}

Trajectory path(std::vector<Vec> states, double dt) {
  Trajectory t;
  t.states = std::move(states);
  t.durations.assign(t.states.size() - 1, dt);
  t.actions.assign(t.states.size() - 1, Vec::Zero(2));
  return t;
}

Vec pose(double x, double y, double th) {
  Vec v(3);
  v << x, y, th;
  return v;
}

/// Two 0.5 x 0.25 m boxes side by side, 0.35 m between their centre lines: the covering
/// discs (0.28 m) overlap, the cover discs (0.15 m) do not, so no conflict; closer than
/// 0.30 m, or head on, the cover discs meet.
TEST(Motion, BoxesSideBySideAreNoConflictWhereTheirCoveringDiscsOverlap) {
  const Model &m = *makeModel("unicycle_first_order_0");
  const Footprint &f = m.footprint();
  const Motion a = motionOf(m, f, path({pose(0, 0, 0), pose(2, 0, 0)}, 4.0), m.radius());
  const Motion b = motionOf(m, f, path({pose(2, 0.35, 0), pose(0, 0.35, 0)}, 4.0), m.radius());
  ASSERT_EQ(a.cover.size(), 3u);
  EXPECT_NEAR(a.cover[0].radius, f.coverRadius(), 1e-12); // no turn: no sagitta
  Motion aDisc = a, bDisc = b;
  aDisc.cover.clear();
  bDisc.cover.clear();
  EXPECT_TRUE(firstConflict(aDisc, bDisc).has_value());
  EXPECT_FALSE(firstConflict(a, b).has_value());
  const Motion near = motionOf(m, f, path({pose(2, 0.28, 0), pose(0, 0.28, 0)}, 4.0), m.radius());
  EXPECT_TRUE(firstConflict(a, near).has_value());
  const Motion ahead = motionOf(m, f, path({pose(0.6, 0, 0), pose(0.6, 0, 0)}, 4.0), m.radius());
  EXPECT_TRUE(firstConflict(a, ahead).has_value());
}

/// A box turning inside a step: its end discs move on arcs, the disc motions straight, so
/// each disc is grown by the arc's sagitta |offset| (1 - cos(turn / 2)).
TEST(Motion, TurningCoverDiscsGrowByTheirSagitta) {
  const Model &m = *makeModel("unicycle_first_order_0");
  const Footprint &f = m.footprint();
  const double turn = 0.5;
  const Motion a = motionOf(m, f, path({pose(1, 1, 0), pose(1, 1, turn)}, 0.1), m.radius());
  ASSERT_EQ(a.cover.size(), 3u);
  const double offset = std::abs(f.cover().parts[0].offset.x());
  EXPECT_NEAR(a.cover[0].radius, f.coverRadius() + offset * (1 - std::cos(0.5 * turn)), 1e-12);
  EXPECT_NEAR(a.cover[1].radius, f.coverRadius(), 1e-12); // the middle disc does not move
}

/// Two 0.5 x 0.25 m boxes nose to tail, 0.056 m apart (db-CBS gen_p10_n16_0, robots 4 and
/// 15 at their starts): the end cover discs reach 0.067 m beyond each box, so the cover discs
/// overlap though the boxes do not. firstFootprintConflict lets the exact footprints decide
/// there: no conflict while they stand or part, the contact when one drives into the other.
TEST(Motion, NoseToTailBoxesAreJudgedByTheirFootprintsWhereTheirCoverDiscsMeet) {
  const Model &m = *makeModel("unicycle_first_order_0");
  const Footprint &f = m.footprint();
  const Motion rear = motionOf(m, f, path({pose(0, 0, 0)}, 0.1), m.radius());
  const Motion front = motionOf(m, f, path({pose(0.556, 0, 0)}, 0.1), m.radius());
  ASSERT_TRUE(rear.body && front.body);
  EXPECT_TRUE(firstConflict(rear, front).has_value());
  EXPECT_FALSE(firstFootprintConflict(rear, front).has_value());
  const Motion leaving = motionOf(m, f, path({pose(0.556, 0, 0), pose(1.556, 0, 0)}, 2.0), m.radius());
  EXPECT_FALSE(firstFootprintConflict(rear, leaving).has_value());
  // Backing into the rear box at 0.156 m/s: the boxes touch at t = 0.056 / 0.156.
  const Motion backing = motionOf(m, f, path({pose(0.556, 0, 0), pose(0.4, 0, 0)}, 1.0), m.radius());
  const auto c = firstFootprintConflict(rear, backing);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->time, 0.056 / 0.156, 1e-4);
  // Discs without a cover keep the closed form on their radii.
  const Motion a = line({0, 0, 0}, {0, 0, 0}, 0, 1, 0.3), b = line({0.5, 0, 0}, {0.5, 0, 0}, 0, 1, 0.3);
  EXPECT_TRUE(firstFootprintConflict(a, b).has_value());
}

/// keepOutDiscs shrinks a box keep-out's discs to what the robot's own discs at rest allow
/// (here its start, beside the keep-out nose to tail), keeps the others, and leaves a disc
/// robot's keep-outs alone.
TEST(Motion, KeepOutDiscsShrinkWhereTheyOverlapTheRobotAtRest) {
  const Model &m = *makeModel("unicycle_first_order_0");
  const Footprint &f = m.footprint();
  const Motion front = motionOf(m, f, path({pose(0.556, 0, 0)}, 0.1), m.radius());
  const Motion far = motionOf(m, f, path({pose(3, 3, 0)}, 0.1), m.radius());
  RestDiscs rest;
  rest.disc = false;
  rest.start = placedDiscs(m, f, m.radius(), pose(0, 0, 0));
  rest.goal = placedDiscs(m, f, m.radius(), pose(2, 2, 0));
  ASSERT_EQ(rest.start.size(), 3u);
  const double margin = 0.02, pad = 0.5 * (0.5 + 0.0) * 0.1;
  const std::vector<Motion> discs = keepOutDiscs({front, far}, 0.0, rest, margin, 0.5, 0.1);
  ASSERT_EQ(discs.size(), 6u);
  EXPECT_LT(discs[0].radius, f.coverRadius()); // the rear disc of the front box
  for (size_t d = 0; d < 3; ++d)
    for (const PlacedDisc &own : rest.start) {
      const double need = own.radius + discs[d].radius + margin, dist = (discs[d].pos[0] - own.centre).norm();
      EXPECT_LE(need * need + pad * pad, dist * dist + 1e-12);
    }
  for (size_t d = 3; d < 6; ++d)
    EXPECT_EQ(discs[d].radius, far.cover[d - 3].radius);
  // A disc robot closer to a disc and to a box than their radii and margin: as they are.
  RestDiscs disc;
  disc.start = {{Eigen::Vector3d::Zero(), 0.3}};
  const Motion box = motionOf(m, f, path({pose(-0.4, 0, 0)}, 0.1), m.radius());
  const std::vector<Motion> same =
      keepOutDiscs({line({0.61, 0, 0}, {0.61, 0, 0}, 0, 1, 0.3), box}, 0.0, disc, margin, 0.5, 0.1);
  ASSERT_EQ(same.size(), 4u);
  EXPECT_EQ(same[0].radius, 0.3);
  for (size_t d = 1; d < 4; ++d)
    EXPECT_EQ(same[d].radius, box.cover[d - 1].radius);
  // A box robot beside a disc robot: the disc is its exact footprint, as it is.
  const std::vector<Motion> exact =
      keepOutDiscs({line({0.3, 0, 0}, {0.3, 0, 0}, 0, 1, 0.1)}, 0.0, rest, margin, 0.5, 0.1);
  ASSERT_EQ(exact.size(), 1u);
  EXPECT_EQ(exact[0].radius, 0.1);
}

} // namespace
} // namespace karc
