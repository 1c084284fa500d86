// K-ARC's statistics: the JSON keys docs/karc.md lists, and counters that parallel
// workers increment.
#include "karc/planner/karc/stats.hpp"

#include "karc/util/parallel.hpp"

#include <gtest/gtest.h>

namespace karc {
namespace {

TEST(KarcStats, SolvedByLevelAndAdaptations) {
  KarcStats s({"a", "b"});
  s.solved(0, 0);
  s.solved(1, 2);
  s.solved(1, 25); // the last bin collects the rest
  const nlohmann::json j = s.toJson();
  EXPECT_EQ(j["solved_by"]["a"], 1);
  EXPECT_EQ(j["solved_by"]["b"], 2);
  EXPECT_EQ(j["conflicts_resolved"], 3);
  ASSERT_EQ(j["solved_after_adaptations"].size(), KarcStats::kAdaptBins);
  EXPECT_EQ(j["solved_after_adaptations"][0], 1);
  EXPECT_EQ(j["solved_after_adaptations"][2], 1);
  EXPECT_EQ(j["solved_after_adaptations"][KarcStats::kAdaptBins - 1], 1);
  EXPECT_FALSE(j.contains("failure"));
  s.failure = "time limit";
  EXPECT_EQ(s.toJson()["failure"], "time limit");
  for (const char *key : {"segments", "subgoals_moved", "threads", "conflicts_found", "subproblems_attempted",
                          "adaptations", "optimizations", "timed_warm_starts", "holds", "brakes",
                          "fixed_duration_resolves", "phases", "budgets_reached"})
    EXPECT_TRUE(j.contains(key)) << key;
}

TEST(KarcStats, CountersFromParallelWorkers) {
  KarcStats s;
  parallelFor(1000, 4, [&](int) {
    ++s.optimizations;
    s.timedWarmStarts += 2;
  });
  EXPECT_EQ(s.toJson()["optimizations"], 1000);
  EXPECT_EQ(s.toJson()["timed_warm_starts"], 2000);
}

} // namespace
} // namespace karc
