// The CBS high level on a hand-made problem with a known search: two first-order unicycles
// on perpendicular straight roadmaps (SIPP as the low level) meet at the crossing; one
// constraint, on either robot, lets it wait until the other has passed.
#include "karc/planner/cbs/constraint_tree.hpp"

#include "karc/check/checker.hpp"
#include "karc/engine/sipp/sipp.hpp"
#include "karc/io/instance.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace karc {
namespace {

Vec state(double x, double y, double th) {
  Vec s(3);
  s << x, y, th;
  return s;
}

/// A straight roadmap from start to goal: a vertex every 0.5 m, one second of full speed between them.
Roadmap line(const Instance &inst, int robot) {
  const RobotSpec &r = inst.robots[static_cast<size_t>(robot)];
  const Eigen::Vector3d a = r.model->position(r.start), b = r.model->position(r.goal);
  const int n = static_cast<int>(std::round((b - a).norm() / 0.5));
  std::vector<Vec> states;
  std::vector<RoadmapMotion> motions;
  Vec fwd(2);
  fwd << 0.5, 0.0;
  for (int k = 0; k <= n; ++k) {
    const Eigen::Vector3d p = a + (b - a) * k / n;
    states.push_back(state(p.x(), p.y(), r.start[2]));
    if (k < n)
      motions.push_back({k, k + 1, std::vector<Vec>(10, fwd), std::vector<double>(10, 0.1)});
  }
  return buildRoadmap(inst.env, *r.model, r.radius, states, motions);
}

class LineSipp final : public LowLevel {
public:
  explicit LineSipp(const Instance &inst) : inst_(inst) {
    for (int i = 0; i < static_cast<int>(inst.robots.size()); ++i)
      roadmaps_.push_back(line(inst, i));
  }
  std::optional<std::vector<Trajectory>> plan(const std::vector<int> &robots,
                                              const std::vector<const Constraint *> &constraints,
                                              const std::vector<const Trajectory *> &,
                                              const std::vector<const Motion *> &, const Deadline &deadline) override {
    SippProblem p;
    p.env = &inst_.env;
    p.roadmap = &roadmaps_[static_cast<size_t>(robots.front())];
    p.query = queryOf(inst_, robots.front());
    for (const Constraint *c : constraints)
      for (const KeepOut &k : constraintDiscs(*c))
        p.keepOuts.push_back(k);
    p.deadline = deadline;
    SippResult r = planSipp(p);
    if (!r.success)
      return std::nullopt;
    return std::vector<Trajectory>{r.traj};
  }

private:
  const Instance &inst_;
  std::vector<Roadmap> roadmaps_;
};

Instance crossing() {
  return parseInstance(R"(
environment:
  min: [0, 0]
  max: [6, 6]
  obstacles: []
robots:
  - {type: unicycle1, start: [1, 3, 0], goal: [5, 3, 0]}
  - {type: unicycle1, start: [3, 1, 1.5707963267948966], goal: [3, 5, 1.5707963267948966]}
)",
                       "crossing");
}

TEST(ConstraintTree, CrossingNeedsOneConstraint) {
  const Instance inst = crossing();
  LineSipp low(inst);
  for (int threads : {1, 2}) {
    CbsOptions o;
    o.threads = threads;
    const CbsResult r = searchConstraintTree(inst, low, o);
    ASSERT_TRUE(r.success) << r.status;
    // Root (both straight, meeting at t = 4 s) and its cheaper child (one robot waits).
    EXPECT_EQ(r.stats.expanded, 2);
    EXPECT_EQ(r.stats.generated, 3);
    EXPECT_EQ(r.stats.conflictsFound, 1);
    EXPECT_EQ(r.stats.lowLevelCalls, 4);
    Solution sol;
    sol.result = r.trajs;
    const CheckReport rep = checkSolution(inst, sol);
    EXPECT_TRUE(rep.valid()) << (rep.valid() ? "" : describe(rep.violations.front()));
    // One robot drives straight through (8 s), the other waits for it.
    EXPECT_NEAR(std::min(r.trajs[0].duration(), r.trajs[1].duration()), 8.0, 1e-6);
    EXPECT_GT(std::max(r.trajs[0].duration(), r.trajs[1].duration()), 8.5);
  }
}

TEST(ConstraintTree, ConstraintCoversTheOtherRobotsMotion) {
  const Instance inst = crossing();
  LineSipp low(inst);
  const auto t0 = low.plan({0}, {}, {}, {}, Deadline(5.0)), t1 = low.plan({1}, {}, {}, {}, Deadline(5.0));
  ASSERT_TRUE(t0 && t1);
  const Model &m = *inst.robots[0].model;
  const Motion a = motionOf(m, t0->front(), 0.28), b = motionOf(m, t1->front(), 0.28);
  const auto c = firstConflict(a, b);
  ASSERT_TRUE(c);
  const Constraint k = constraintFor(0, a, 1, b, *c);
  EXPECT_EQ(k.robot, 0);
  EXPECT_NEAR(k.keepOut.start(), c->time - kConstraintPad, 1e-12);
  EXPECT_GT(k.keepOut.end(), c->time + kConstraintPad);
  // Every instant of the other robot's motion in the interval lies inside one of the discs.
  const auto discs = constraintDiscs(k);
  for (double t = k.keepOut.start(); t <= k.keepOut.end(); t += 0.013) {
    bool inside = false;
    for (const KeepOut &d : discs)
      inside = inside || (d.t0 <= t && t <= d.t1 && (b.at(t) - d.center).norm() + 0.28 <= d.radius + 1e-12);
    EXPECT_TRUE(inside) << "t=" << t;
  }
}

} // namespace
} // namespace karc
