// K-ARC's statistics (`--stats`, docs/karc.md "Statistics"): counters of one run. The
// counters are atomic: single-robot planning runs on parallelFor workers.
#pragma once

#include "karc/util/deadline.hpp"

#include <array>
#include <atomic>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace karc {

/// A wall-clock sub-budget `sub` of the run's deadline `run` is used up while the run's is
/// not: the step it bounded may have ended on the clock rather than on its work limit.
inline bool budgetReached(const Deadline &sub, const Deadline &run) { return sub.expired() && !run.expired(); }

struct KarcStats {
  /// Subproblems solved after 0, 1, ... widenings; the last bin counts the rest.
  static constexpr size_t kAdaptBins = 10;

  int segments = 1;
  int subgoalsMoved = 0;
  /// With coordinated guides (PlanOptions::guides): guides re-timed among the others; -1: independent guides.
  int guidesCoordinated = -1;
  int threads = 1;
  std::atomic<int> conflicts{0}, subproblems{0}, adaptations{0}, optimizations{0}, timedWarmStarts{0}, holds{0},
      brakes{0}, resolves{0};
  /// Members of RRT-level answers re-optimised shorter before splicing (shortenMembers).
  std::atomic<int> shortened{0};
  /// Subproblems solved per hierarchy level (names: levelNames).
  std::vector<std::string> levelNames;
  std::vector<int> solvedBy;
  std::array<int, kAdaptBins> solvedAfter{};
  /// Wall-clock sub-budgets used up (budgetReached; docs/karc.md, "Determinism"): failed
  /// optimisations of one robot whose optimizeBudget had passed, single-robot RRT fallbacks
  /// whose rrtBudget had passed, and per hierarchy level the attempts whose level budget
  /// (or the prioritised level's group-guide budget) had passed. While all are 0, a faster
  /// machine gives the same answer, but for the wall-clock budgets these do not count (the
  /// guide paths' and the car guide's forward-only search: docs/karc.md lists them).
  std::atomic<int> optimizeBudgetsReached{0}, rrtBudgetsReached{0};
  std::vector<int> levelBudgetsReached;
  /// Seconds per phase (guide, optimize, conflicts, subproblems, timing); main thread only.
  std::map<std::string, double> phases;
  std::string failure;

  explicit KarcStats(std::vector<std::string> levels = {});
  /// A subproblem solved by `level` after `adaptations` widenings.
  void solved(int level, int adaptations);
  nlohmann::json toJson() const;
};

} // namespace karc
