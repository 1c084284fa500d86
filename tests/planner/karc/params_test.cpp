// KarcParams: the derived budgets and the list --verbose prints.
#include "karc/planner/karc/params.hpp"

#include <gtest/gtest.h>

#include <set>

namespace karc {
namespace {

TEST(KarcParams, DerivedValues) {
  const KarcParams p;
  EXPECT_DOUBLE_EQ(p.localTolerance(0.1), 0.15);
  EXPECT_DOUBLE_EQ(p.localTolerance(0.5), p.maxLocalTolerance); // the quadrotors' tolerance is capped
  EXPECT_DOUBLE_EQ(p.prioritizedSeconds(2, 1.0), 30.0);
  EXPECT_DOUBLE_EQ(p.prioritizedSeconds(4, 2.0), 90.0);
  const Deadline run = p.budget.run(100.0);
  EXPECT_NEAR(run.remaining(), 99.75, 0.5);
  EXPECT_NEAR(p.budget.guides(run, 100.0).remaining(), 20.0, 0.5);
  EXPECT_NEAR(p.budget.guides(p.budget.run(1.0), 1.0).remaining(), 0.75, 0.5); // within the run
}

TEST(KarcParams, ListNamesEveryValueOnce) {
  const auto list = KarcParams{}.list();
  std::set<std::string> names;
  for (const auto &[k, v] : list) {
    EXPECT_TRUE(names.insert(k).second) << k;
    EXPECT_FALSE(v.empty()) << k;
  }
  EXPECT_GE(list.size(), 25u);
  EXPECT_TRUE(names.count("segment_length"));
  EXPECT_TRUE(names.count("subproblem_seed_salt"));
}

} // namespace
} // namespace karc
