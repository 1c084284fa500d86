// K-ARC's statistics (`--stats`, docs/karc.md "Statistics"): counters of one run. The
// counters are atomic: single-robot planning runs on parallelFor workers.
#pragma once

#include <array>
#include <atomic>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace karc {

struct KarcStats {
  /// Subproblems solved after 0, 1, ... widenings; the last bin counts the rest.
  static constexpr size_t kAdaptBins = 10;

  int segments = 1;
  int subgoalsMoved = 0;
  int threads = 1;
  std::atomic<int> conflicts{0}, subproblems{0}, adaptations{0}, optimizations{0}, timedWarmStarts{0}, holds{0},
      resolves{0};
  /// Members of RRT-level answers re-optimised shorter before splicing (shortenMembers).
  std::atomic<int> shortened{0};
  /// Subproblems solved per hierarchy level (names: levelNames).
  std::vector<std::string> levelNames;
  std::vector<int> solvedBy;
  std::array<int, kAdaptBins> solvedAfter{};
  /// Seconds per phase (guide, optimize, conflicts, subproblems, timing); main thread only.
  std::map<std::string, double> phases;
  std::string failure;

  explicit KarcStats(std::vector<std::string> levels = {});
  /// A subproblem solved by `level` after `adaptations` widenings.
  void solved(int level, int adaptations);
  nlohmann::json toJson() const;
};

} // namespace karc
