// PlanOptions::progress: reports arrive on the thread that called solve(), in order, and a
// callback that sets the cancel flag stops the run (docs/library.md).
#include "karc/check/checker.hpp"
#include "karc/planner/planner.hpp"
#include "karc/scenario/scenarios.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace karc {
namespace {

TEST(PlannerProgress, KarcReportsGuidesThenEverySegmentOnTheCallingThread) {
  const Instance inst = makeScenario("open-cross", 4);
  std::vector<PlanProgress> reports;
  bool elsewhere = false;
  const auto caller = std::this_thread::get_id();
  PlanOptions opts;
  opts.timeLimit = 120;
  opts.seed = 1;
  opts.threads = 2;
  opts.progress = [&](const PlanProgress &p) {
    elsewhere |= std::this_thread::get_id() != caller;
    reports.push_back(p);
  };
  const PlanResult r = makePlanner("karc")->solve(inst, opts);
  ASSERT_TRUE(r.solution.solved);
  EXPECT_TRUE(checkSolution(inst, r.solution).valid());
  EXPECT_FALSE(elsewhere);
  ASSERT_GE(reports.size(), 2u);
  EXPECT_EQ(reports.front().phase, "guides");
  EXPECT_EQ(reports.front().fraction, 0.0);
  for (size_t k = 1; k < reports.size(); ++k) {
    EXPECT_EQ(reports[k].phase, "segment");
    EXPECT_GT(reports[k].fraction, reports[k - 1].fraction);
    EXPECT_GE(reports[k].elapsed, reports[k - 1].elapsed);
    EXPECT_FALSE(reports[k].message.empty());
  }
  EXPECT_EQ(reports.back().fraction, 1.0);
  EXPECT_EQ(r.stats["segments"].get<int>(), static_cast<int>(reports.size()) - 1);
}

TEST(PlannerProgress, CancellingFromTheCallbackStopsEveryReportingPlanner) {
  // 600 s limits: a planner that ignored the flag would keep the test waiting.
  const Instance inst = makeScenario("open-cross", 8);
  for (const std::string name : {"karc", "prioritized-opt", "kcbs", "cbmpc"}) {
    std::atomic<bool> cancel{false};
    int calls = 0;
    PlanOptions opts;
    opts.timeLimit = 600;
    opts.seed = 1;
    opts.cancel = &cancel;
    opts.progress = [&](const PlanProgress &) {
      ++calls;
      cancel = true;
    };
    const PlanResult r = makePlanner(name)->solve(inst, opts);
    EXPECT_GE(calls, 1) << name;
    EXPECT_EQ(r.solution.solved, checkSolution(inst, r.solution).valid()) << name;
  }
}

} // namespace
} // namespace karc
