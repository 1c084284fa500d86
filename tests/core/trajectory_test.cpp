// Trajectory's own operations: slices that append back into the whole.
#include "karc/core/trajectory.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

TEST(Trajectory, SlicesAppendBackIntoTheWhole) {
  const auto model = makeModel("unicycle1");
  Trajectory t;
  t.states = {model->restState({0, 0, 0}, 0.0)};
  for (int k = 0; k < 10; ++k)
    t.push(*model, vec({0.5, 0.1 * k}), 0.1 + 0.01 * k);
  const Trajectory head = t.slice(0, 4), tail = t.slice(4, 10);
  EXPECT_EQ(head.steps(), 4u);
  EXPECT_EQ(head.states.size(), 5u);
  EXPECT_EQ(head.states.back(), t.states[4]);
  EXPECT_EQ(tail.states.front(), t.states[4]);
  EXPECT_DOUBLE_EQ(tail.durations.front(), t.durations[4]);
  Trajectory joined = head;
  joined.append(tail);
  EXPECT_EQ(joined.states, t.states);
  EXPECT_EQ(joined.actions, t.actions);
  EXPECT_EQ(joined.durations, t.durations);
  const Trajectory none = t.slice(3, 3);
  EXPECT_EQ(none.steps(), 0u);
  EXPECT_EQ(none.states, std::vector<Vec>{t.states[3]});
}

} // namespace
} // namespace karc
