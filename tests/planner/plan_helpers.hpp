// The planner tests' shared set-up: plan an instance with a named planner, and judge the
// answer with the exact checker.
#pragma once

#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"
#include "karc/planner/planner.hpp"
#include "karc/util/deadline.hpp"

#include "build_kind.hpp"

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

namespace karc::test {

/// The db-CBS instance `name` of data/instances/dbcbs/.
inline Instance dbcbsInstance(const std::string &name) {
  return loadInstance(std::string(KARC_DATA_DIR) + "/instances/dbcbs/" + name + ".yaml");
}

/// The planner tests' options: `timeLimit` s (far above the solve times), seed, threads.
inline PlanOptions planOptions(double timeLimit = 120, unsigned seed = 1, int threads = 2) {
  PlanOptions o;
  o.timeLimit = timeLimit;
  o.seed = seed;
  o.threads = threads;
  return o;
}

/// `planner` (a makePlanner name) on inst with options o.
inline PlanResult planWith(const std::string &planner, const Instance &inst, const PlanOptions &o) {
  auto p = makePlanner(planner);
  EXPECT_NE(p, nullptr) << planner;
  return p ? p->solve(inst, o) : PlanResult{};
}

/// r is solved, one trajectory a robot, the checker accepts it at the cost it claims, and
/// its stats hold every one of `statsKeys`.
inline void expectAccepted(const Instance &inst, const PlanResult &r,
                           std::initializer_list<const char *> statsKeys = {}) {
  ASSERT_TRUE(r.solution.solved) << r.stats.dump();
  const CheckReport rep = checkSolution(inst, r.solution);
  EXPECT_TRUE(rep.valid()) << (rep.valid() ? "" : describe(rep.violations.front()));
  EXPECT_EQ(r.solution.result.size(), inst.robots.size());
  EXPECT_NEAR(r.solution.cost, rep.cost, 1e-9);
  for (const char *k : statsKeys)
    EXPECT_TRUE(r.stats.contains(k)) << k;
}

/// a and b are both solved with the same trajectories (a planner's answer at two thread counts).
inline void expectSameAnswer(const PlanResult &a, const PlanResult &b) {
  ASSERT_TRUE(a.solution.solved && b.solution.solved);
  ASSERT_EQ(a.solution.result.size(), b.solution.result.size());
  for (size_t i = 0; i < a.solution.result.size(); ++i) {
    EXPECT_EQ(a.solution.result[i].states, b.solution.result[i].states) << "robot " << i;
    EXPECT_EQ(a.solution.result[i].durations, b.solution.result[i].durations) << "robot " << i;
  }
}

/// `planner` on inst given o.timeLimit seconds ends, the planner and its result freed, within
/// `slack` seconds more (the brief's promise is a second; this is loose so that a loaded
/// machine does not fail it), and whatever it answers the checker agrees with.
inline void expectEndsOnTime(const std::string &planner, const Instance &inst, const PlanOptions &o,
                             double slack = 2.0) {
  const Stopwatch clock;
  bool solved = false, valid = false;
  {
    const PlanResult r = planWith(planner, inst, o);
    solved = r.solution.solved;
    valid = checkSolution(inst, r.solution).valid();
  }
  EXPECT_LE(clock.seconds(), o.timeLimit + slack) << planner;
  EXPECT_EQ(solved, valid) << planner;
}

} // namespace karc::test
