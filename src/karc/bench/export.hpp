// Reading a results database back, and its exports: CSV (one row per trial, with the
// free-flow and straight-line references) and OMPL benchmark logs (one per case, the
// format Planner Arena and ompl_benchmark_statistics.py read).
#pragma once

#include "karc/bench/database.hpp"

#include <map>
#include <string>
#include <vector>

namespace karc::bench {

/// Free-flow reference of a plan trial: its robots planned alone (planner/free_flow.hpp's
/// robotAlone) with the same planner, options and seed; cost = sum, makespan = max of their
/// durations (freeFlowTotals). NaN unless every
/// robot was solved alone (a one-robot case is its own reference).
struct FreeFlow {
  double cost = kNone, makespan = kNone;
};

struct Results {
  std::string path, name, experiment; ///< experiment: the YAML text it ran
  double timeLimit = 0.0, memoryLimit = 0.0;
  size_t expectedTrials = 0;
  std::vector<RunRow> runs;
  std::vector<CaseRow> cases;
  std::vector<PlannerRow> planners;
  std::vector<TrialRow> trials;
  std::map<std::string, FreeFlow> freeFlow; ///< by plan trial key

  const CaseRow *findCase(const std::string &name) const;
  const PlannerRow *findPlanner(const std::string &label) const;
};

/// Read a results database (InputError when missing or not one).
Results readResults(const std::string &path);

std::string toCsv(const std::vector<Results> &results);
/// File name -> content, one OMPL benchmark log per case with plan trials.
std::map<std::string, std::string> toOmplLogs(const Results &r);

} // namespace karc::bench
