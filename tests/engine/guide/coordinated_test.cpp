// Coordinated guides (the K-ARC paper's design choice 1): re-timed in index order among the
// guides before them, they are kinematically conflict-free where the corridor search finds
// a way; a guide already clear of the others is kept as it is.
#include "karc/engine/guide/coordinated.hpp"

#include "karc/check/motion.hpp"
#include "karc/engine/guide/guide.hpp"
#include "karc/scenario/scenarios.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

std::vector<GuidePath> independent(const Instance &inst) {
  std::vector<GuidePath> out;
  for (auto &g : planGuides(inst, 1, Deadline(30.0), 1)) {
    EXPECT_TRUE(g);
    out.push_back(*g);
  }
  return out;
}

std::vector<Motion> motions(const Instance &inst, const std::vector<GuidePath> &gs) {
  std::vector<Motion> out;
  for (size_t i = 0; i < gs.size(); ++i) {
    const RobotSpec &r = inst.robots[i];
    out.push_back(motionOf(*r.model, r.shape(), gs[i].states, gs[i].times, r.radius));
  }
  return out;
}

TEST(CoordinatedGuides, OpenCross8BecomesConflictFree) {
  const Instance inst = makeScenario("open-cross", 8, "unicycle1");
  const std::vector<GuidePath> own = independent(inst);
  ASSERT_TRUE(firstConflict(motions(inst, own)).has_value());
  std::vector<GuidePath> gs = own;
  const int retimed = coordinateGuides(inst, gs, Deadline(30.0));
  EXPECT_GE(retimed, 1);
  EXPECT_FALSE(firstConflict(motions(inst, gs)).has_value());
  // The first robot has priority over every other; each guide still goes from start to goal.
  EXPECT_EQ(gs[0].states, own[0].states);
  for (size_t i = 0; i < gs.size(); ++i) {
    const Model &m = *inst.robots[i].model;
    EXPECT_EQ(gs[i].states.front(), inst.robots[i].start) << "robot " << i;
    EXPECT_LT((m.position(gs[i].states.back()) - m.position(inst.robots[i].goal)).norm(), inst.goalTolerance)
        << "robot " << i;
    EXPECT_EQ(gs[i].times.size(), gs[i].states.size());
    EXPECT_GT(gs[i].length, 0.0);
  }
  std::vector<GuidePath> again = own;
  EXPECT_EQ(coordinateGuides(inst, again, Deadline(30.0)), retimed);
  for (size_t i = 0; i < gs.size(); ++i)
    EXPECT_EQ(again[i].states, gs[i].states) << "robot " << i;
}

TEST(CoordinatedGuides, GuidesClearOfEachOtherStayAsTheyAre) {
  // Two robots of the cross, the two that cross nobody else's lane before their goals.
  Instance inst = makeScenario("open-cross", 2, "unicycle1");
  inst.robots[1].start.y() += 2.0;
  inst.robots[1].goal.y() += 2.0;
  const std::vector<GuidePath> own = independent(inst);
  ASSERT_FALSE(firstConflict(motions(inst, own)).has_value());
  std::vector<GuidePath> gs = own;
  EXPECT_EQ(coordinateGuides(inst, gs, Deadline(30.0)), 0);
  for (size_t i = 0; i < gs.size(); ++i)
    EXPECT_EQ(gs[i].states, own[i].states);
}

} // namespace
} // namespace karc
