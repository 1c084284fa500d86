// What kind of build the tests run in. Sanitizer builds (docs/hardening.md) run karc 5-10
// times slower at -O1 with their checks, so the few tests whose verdict depends on speed
// (a plan found within the test's limit, a process ended within a margin of its limit)
// allow for it there; the sanitizer run is for its reports, the Release suite for speed.
#pragma once

#include "karc/util/sanitizer.hpp"

#include <gtest/gtest.h>

namespace karc::test {

inline constexpr bool kSanitized = kSanitizerBuild;
/// How much longer the speed-dependent margins are.
inline constexpr double kSlowdown = kSanitized ? 10.0 : 1.0;

} // namespace karc::test

/// In a sanitizer build, a plan result that is not solved ends the test as skipped (the
/// planner ran to its limit under the sanitizer, which reports anything it found); in
/// other builds it changes nothing and the test's own assertions judge the result.
#define KARC_SKIP_UNSOLVED_IF_SANITIZED(result)                                                                        \
  do {                                                                                                                 \
    if (::karc::test::kSanitized && !(result).solution.solved)                                                         \
      GTEST_SKIP() << "not solved within the limit under the sanitizer's slowdown: " << (result).stats.dump();         \
  } while (false)
