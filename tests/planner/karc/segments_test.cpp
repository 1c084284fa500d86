// K-ARC's segment context: segment count, equal-arc cuts, sub-goal separation, queries
// and warm starts, on hand-made guides.
#include "karc/planner/karc/segments.hpp"

#include "karc/engine/optimize/prioritized.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace karc {
namespace {

std::vector<Eigen::Vector3d> line(Eigen::Vector3d a, Eigen::Vector3d b, int points) {
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < points; ++k)
    out.push_back(a + (b - a) * (static_cast<double>(k) / (points - 1)));
  return out;
}

/// A unicycle1 guide along the positions (heading along x).
GuidePath guide(const std::vector<Eigen::Vector3d> &pos) {
  GuidePath g;
  double len = 0;
  for (size_t k = 0; k < pos.size(); ++k) {
    Vec x(3);
    x << pos[k].x(), pos[k].y(), 0.0;
    g.states.push_back(x);
    g.times.push_back(0.1 * static_cast<double>(k));
    if (k)
      len += (pos[k] - pos[k - 1]).norm();
  }
  g.length = len;
  return g;
}

Instance twoRobots(const std::vector<Eigen::Vector3d> &a, const std::vector<Eigen::Vector3d> &b) {
  Instance inst;
  inst.env.dim = 2;
  inst.env.min = Eigen::Vector3d(-1, -1, 0);
  inst.env.max = Eigen::Vector3d(6, 6, 0);
  for (const auto *p : {&a, &b}) {
    RobotSpec r;
    r.type = "unicycle1";
    r.model = makeModel("unicycle1");
    r.radius = r.model->radius();
    r.start = guide(*p).states.front();
    r.goal = guide(*p).states.back();
    inst.robots.push_back(r);
  }
  return inst;
}

TEST(KarcSegments, EqualTimeCutsOnTheLongestGuidesClock) {
  std::vector<double> times;
  for (int k = 0; k <= 10; ++k)
    times.push_back(0.1 * k);
  EXPECT_EQ(equalTimeCuts(times, 2, 1.0), (std::vector<size_t>{0, 5, 10}));
  EXPECT_EQ(equalTimeCuts(times, 4, 2.0), (std::vector<size_t>{0, 5, 10, 10, 10}));
  EXPECT_EQ(equalTimeCuts(times, 3, 3.0), (std::vector<size_t>{0, 10, 10, 10}));
}

// By time, the robot with the shorter guide reaches its goal at an earlier sub-goal and
// stays there; by count its sub-goals are spread along its own guide.
TEST(KarcSegments, ByTimeAShortGuideEndsEarly) {
  const auto a = line({0, 0, 0}, {4, 0, 0}, 41), b = line({0, 3, 0}, {2, 3, 0}, 21);
  const Instance inst = twoRobots(a, b);
  const KarcParams p;
  const Segments byTime(inst, {guide(a), guide(b)}, 2, p, SegmentBy::Time);
  EXPECT_EQ(byTime.cut(0, 1), 20u);
  EXPECT_EQ(byTime.cut(1, 1), 20u);
  EXPECT_EQ(byTime.cut(1, 2), 20u);
  const Segments byCount(inst, {guide(a), guide(b)}, 2, p, SegmentBy::Count);
  EXPECT_EQ(byCount.cut(0, 1), 20u);
  EXPECT_EQ(byCount.cut(1, 1), 10u);
}

TEST(KarcSegments, CountFromLengthOrRequest) {
  const KarcParams p;
  EXPECT_EQ(segmentCount(7.0, 0, p), 2);
  EXPECT_EQ(segmentCount(0.5, 0, p), 1);
  EXPECT_EQ(segmentCount(1000.0, 0, p), p.maxSegments);
  EXPECT_EQ(segmentCount(7.0, 5, p), 5);
}

// Issue 16: one segment of 800 m was one optimisation of 16,000 steps, beyond any deadline.
TEST(KarcSegments, LongGuidesAreSplitToFitOneOptimisation) {
  const auto a = line({0, 0, 0}, {800, 0, 0}, 16001), b = line({0, 3, 0}, {4, 3, 0}, 81);
  const Instance inst = twoRobots(a, b);
  const int fit = segmentsThatFit(inst, {guide(a), guide(b)});
  // 16,001 guide states -> about 20,800 steps; three segments must fit in 2000.
  EXPECT_EQ(fit, static_cast<int>(std::ceil(3.0 * stepsForWarmStart(*inst.robots[0].model, 16001) / 2000)));
  EXPECT_GE(fit, 30);
  EXPECT_EQ(segmentsThatFit(inst, {guide(b), guide(b)}), 1);
}

TEST(KarcSegments, EqualArcCuts) {
  const auto pos = line({0, 0, 0}, {4, 0, 0}, 41); // 0.1 m apart
  const auto cuts = equalArcCuts(pos, 4);
  ASSERT_EQ(cuts.size(), 5u);
  EXPECT_EQ(cuts, (std::vector<size_t>{0, 10, 20, 30, 40}));
  // A path that stands still for a while: cuts stay ordered and end at the last state.
  auto still = pos;
  still.insert(still.begin() + 5, 10, pos[5]);
  const auto c2 = equalArcCuts(still, 3);
  EXPECT_TRUE(std::is_sorted(c2.begin(), c2.end()));
  EXPECT_EQ(c2.back(), still.size() - 1);
}

TEST(KarcSegments, ParallelLanesKeepTheirCuts) {
  const auto a = line({0, 0, 0}, {4, 0, 0}, 41), b = line({0, 3, 0}, {4, 3, 0}, 41);
  std::vector<std::vector<size_t>> cuts = {equalArcCuts(a, 2), equalArcCuts(b, 2)};
  EXPECT_EQ(separateSubgoals({0.25, 0.25}, {a, b}, 0.3, KarcParams{}, cuts), 0);
  EXPECT_EQ(cuts[1][1], 20u);
}

/// Every inner sub-goal apart from the others' (r + r + subgoalGap) and off the pieces of
/// guide the others travel in the same segment (r + r + tol + subgoalPathGap).
void expectSeparated(const std::vector<std::vector<Eigen::Vector3d>> &pos, const std::vector<std::vector<size_t>> &orig,
                     const std::vector<std::vector<size_t>> &cuts, double r, double tol, const KarcParams &p) {
  for (size_t j = 1; j + 1 < cuts[0].size(); ++j)
    for (size_t i = 0; i < pos.size(); ++i)
      for (size_t o = 0; o < pos.size(); ++o) {
        if (o == i)
          continue;
        const Eigen::Vector3d g = pos[i][cuts[i][j]];
        EXPECT_GE((g - pos[o][cuts[o][j]]).norm(), 2 * r + p.subgoalGap) << i << " " << o;
        for (size_t q = orig[o][j - 1]; q <= orig[o][j]; ++q)
          EXPECT_GE((g - pos[o][q]).norm(), 2 * r + tol + p.subgoalPathGap - 1e-12) << i << " " << o << " " << q;
      }
}

// Two robots swapping on one lane meet in the middle; crossing lanes cross at the cuts.
// Both sub-goals slide, within their neighbouring cuts, until they are clear.
TEST(KarcSegments, SwappingRobotsGetSeparatedSubgoals) {
  const std::vector<std::vector<Eigen::Vector3d>> pos = {line({0, 0, 0}, {4, 0, 0}, 41),
                                                         line({4, 0.1, 0}, {0, 0.1, 0}, 41)};
  const std::vector<std::vector<size_t>> orig = {equalArcCuts(pos[0], 2), equalArcCuts(pos[1], 2)};
  auto cuts = orig;
  const KarcParams p;
  EXPECT_EQ(separateSubgoals({0.25, 0.25}, pos, 0.3, p, cuts), 2);
  for (const auto &c : cuts) {
    EXPECT_GT(c[1], c[0]);
    EXPECT_LT(c[1], c[2]);
  }
  expectSeparated(pos, orig, cuts, 0.25, 0.3, p);
}

TEST(KarcSegments, SubgoalsLeaveTheOthersPath) {
  const std::vector<std::vector<Eigen::Vector3d>> pos = {line({0, 2, 0}, {4, 2, 0}, 41),
                                                         line({2, 0, 0}, {2, 4, 0}, 41)};
  const std::vector<std::vector<size_t>> orig = {equalArcCuts(pos[0], 2), equalArcCuts(pos[1], 2)};
  auto cuts = orig;
  const KarcParams p;
  EXPECT_EQ(separateSubgoals({0.25, 0.25}, pos, 0.3, p, cuts), 2);
  expectSeparated(pos, orig, cuts, 0.25, 0.3, p);
}

TEST(KarcSegments, QueriesAndWarmStarts) {
  const auto a = line({0, 0, 0}, {4, 0, 0}, 41), b = line({0, 3, 0}, {4, 3, 0}, 41);
  Instance inst = twoRobots(a, b);
  const KarcParams p;
  const Segments seg(inst, {guide(a), guide(b)}, 2, p);
  EXPECT_EQ(seg.count(), 2);
  EXPECT_FALSE(seg.isLast(0));
  EXPECT_TRUE(seg.isLast(1));
  EXPECT_DOUBLE_EQ(seg.tolerance(), p.localTolerance(inst.goalTolerance));
  Vec start(3);
  start << 0.5, 0.1, 0.0;
  const RobotQuery q0 = seg.query(0, start, 0);
  EXPECT_EQ(q0.start, start);
  EXPECT_NEAR(q0.goal[0], 2.0, 1e-12); // the sub-goal at half the guide
  EXPECT_DOUBLE_EQ(q0.goalTolerance, seg.tolerance());
  const RobotQuery q1 = seg.query(0, start, 1);
  EXPECT_EQ(q1.goal, inst.robots[0].goal);
  EXPECT_DOUBLE_EQ(q1.goalTolerance, inst.goalTolerance);
  const auto w = seg.warm(1, start, 0, 1);
  EXPECT_EQ(w.size(), 41u);
  EXPECT_EQ(w.front(), start);
  EXPECT_EQ(seg.warm(1, start, 1, 1).size(), 21u);
}

} // namespace
} // namespace karc
