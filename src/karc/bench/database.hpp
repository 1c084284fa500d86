// The results database of a sweep (SQLite, schema in docs/bench.md): the experiment, the
// runs that filled it (machine, karc version, shard), its cases and planners, and one row
// per finished trial. Rows are written one transaction each, so an interrupted sweep keeps
// every finished trial and resumes with the missing ones.
#pragma once

#include "karc/bench/experiment.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

struct sqlite3;

namespace karc::bench {

inline constexpr double kNone = std::numeric_limits<double>::quiet_NaN(); ///< a missing value (NULL)

/// Trial outcomes (docs/bench.md): solved (answer accepted by the checker), unsolved
/// (the planner stopped before the limit without an answer), timeout, memory (over the
/// memory limit), crash (killed by a signal or an internal error), invalid (the planner
/// said solved but the checker rejects the answer), skipped (a free-flow trial whose plan
/// trial was not solved: not run).
inline const std::vector<std::string> kStatuses = {"solved", "unsolved", "timeout", "memory",
                                                   "crash",  "invalid",  "skipped"};

struct TrialRow {
  int index = 0;
  std::string key, kind, caseName, planner; ///< planner: the configuration's label
  unsigned seed = 0;
  int robot = -1;
  std::string status;
  double runtime = kNone;                ///< the planner's runtime (s), or the wall time when it reported none
  double wallTime = kNone;               ///< the child process from start to exit (s)
  double cpuTime = kNone;                ///< user + system CPU time of the child (s)
  double firstSolution = kNone;          ///< time to the first solution (s), solved trials
  double cost = kNone, makespan = kNone; ///< solved trials
  double conflicts = kNone;              ///< conflicts the planner found, where it counts them
  double peakMemory = kNone;             ///< peak resident memory of the child (MiB)
  int exitCode = -1, signal = 0;
  std::string message; ///< why it failed (first checker violation, signal, last error line)
  std::string stats;   ///< the planner's statistics (JSON text)
  int runId = 0;
};

struct RunRow {
  int id = 0;
  std::string started, finished, host, cpu, os, karcVersion, shard;
  int cores = 0, jobs = 0, threads = 0;
  double memoryMiB = 0;
  double loadStart = kNone, loadEnd = kNone; ///< 1-minute load average when it started and ended
};

struct CaseRow {
  std::string name, group, scenario, model, origin, error;
  int robots = 0;
  double straightCost = kNone, straightMakespan = kNone;
};

struct PlannerRow {
  std::string label, planner, options; ///< options: JSON object
};

class Database {
public:
  enum class Mode { Write, Read };
  /// Open the database at `path`: Write creates it when missing, Read only reads an
  /// existing karc database. InputError when it is not one (nothing is changed then).
  explicit Database(const std::string &path, Mode mode = Mode::Write);
  ~Database();
  Database(const Database &) = delete;
  Database &operator=(const Database &) = delete;

  /// Store the experiment, its cases and planners in a new database, or check that an
  /// existing one holds the same experiment (InputError otherwise).
  void initialize(const Experiment &ex, const std::string &experimentText);
  int beginRun(const RunRow &run);
  void endRun(int id, double loadEnd);
  void record(const TrialRow &row);

  std::set<std::string> doneKeys() const;
  std::string meta(const std::string &key) const;
  std::vector<RunRow> runs() const;
  std::vector<CaseRow> cases() const;
  std::vector<PlannerRow> planners() const;
  std::vector<TrialRow> trials() const;
  const std::string &path() const { return path_; }
  /// Run SQL that returns no rows (InputError naming the database on failure).
  void exec(const std::string &sql) const;

private:
  sqlite3 *db_ = nullptr;
  std::string path_;
};

/// Merge sweeps of one experiment (shards, resumed parts) into `output`, written whole or
/// not at all. A trial present in several inputs is kept once (the first). Returns the
/// number of trial rows; InputError when the inputs hold different experiments.
size_t mergeDatabases(const std::vector<std::string> &inputs, const std::string &output, size_t *duplicates);

} // namespace karc::bench
