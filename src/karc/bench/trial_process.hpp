// One trial of a sweep as a child process (runner.cpp runs them N at a time): `karc plan`
// started with its limits, and its row read from what it left behind (exit status, log,
// stats.json, the answer re-checked by the exact checker), statuses as in docs/bench.md.
#pragma once

#include "karc/bench/database.hpp"
#include "karc/bench/experiment.hpp"
#include "karc/util/sanitizer.hpp"

#include <filesystem>
#include <ostream>
#include <string>
#include <sys/resource.h>
#include <sys/types.h>
#include <vector>

namespace karc::bench {

/// The whole file ("" when it cannot be read).
std::string readText(const std::filesystem::path &p);

/// ASan and TSan reserve terabytes of shadow address space when a process starts, which no
/// address-space limit admits: sanitizer builds run trials without one (docs/hardening.md).
inline constexpr bool kTrialMemoryLimited = !kSanitizerBuild;

/// Start `args` (args[0]: the executable) as a child in its own process group (killed as a
/// whole), gone with the harness, stdout and stderr to `logPath`, stdin from /dev/null, its
/// address space limited to `memoryLimitMiB` (when kTrialMemoryLimited), no core files.
/// Returns its pid.
pid_t spawnTrial(std::vector<std::string> args, const std::string &logPath, double memoryLimitMiB);

/// How a trial's child ended.
struct TrialExit {
  int status = 0;      ///< wait status
  rusage usage{};      ///< the child's resource use
  bool killed = false; ///< killed by the sweep past its time limit and grace
  double wallTime = kNone;
};

/// The row of a finished trial: `row` (its identity) with the status, times, memory and
/// the planner's stats from what the child left in `dir` (log.txt, stats.json,
/// solution.yaml). An answer the planner called solved is checked again against `inst`;
/// one the checker rejects is counted invalid and said on `err` (clearing the progress
/// bar's line first when `progressBar`).
TrialRow finishedTrial(TrialRow row, const std::filesystem::path &dir, const TrialExit &exit, const Experiment &ex,
                       const Instance &inst, std::ostream *err, bool progressBar);

} // namespace karc::bench
