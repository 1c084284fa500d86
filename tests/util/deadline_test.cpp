#include "karc/util/deadline.hpp"

#include <gtest/gtest.h>

#include <atomic>

namespace karc {
namespace {

TEST(Deadline, CancelFlagExpiresItAndItsSubDeadlines) {
  std::atomic<bool> cancel{false};
  const Deadline run(600.0, &cancel);
  const Deadline part = run.sub(60.0);
  EXPECT_FALSE(run.expired());
  EXPECT_FALSE(part.expired());
  cancel = true;
  EXPECT_TRUE(run.expired());
  EXPECT_TRUE(part.expired());
  EXPECT_EQ(part.remaining(), 0.0);
  EXPECT_FALSE(Deadline(600.0).expired());
}

} // namespace
} // namespace karc
