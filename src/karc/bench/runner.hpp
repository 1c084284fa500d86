// The sweep runner: every trial in its own child process (`karc plan`, exec'ed with an
// address-space limit and killed past its time limit), N at a time, each answer re-checked
// by the checker, each finished trial written to the database at once so that an
// interrupted sweep resumes with what is missing.
#pragma once

#include "karc/bench/database.hpp"
#include "karc/bench/experiment.hpp"

#include <ostream>
#include <string>

namespace karc::bench {

struct SweepOptions {
  std::string outDir;
  /// The karc executable each trial runs as `BINARY plan INSTANCE ...`.
  std::string binary;
  int jobs = 0; ///< trials at a time; 0: cores
  int shardIndex = 0, shardCount = 1;
  /// A progress bar redrawn in place (a terminal) instead of one line per trial.
  bool progressBar = false;
  std::ostream *out = nullptr; ///< progress lines and the summary (nothing when null)
  std::ostream *err = nullptr; ///< the progress bar and loud warnings (invalid answers)
};

struct SweepSummary {
  std::string database;
  size_t shardTrials = 0; ///< trials of this shard
  size_t alreadyDone = 0; ///< found in the database at start (resumed)
  size_t ran = 0;
  std::map<std::string, size_t> byStatus; ///< of the trials run now
  bool interrupted = false;
};

/// results.db, or shard-I-of-N.db for a shard.
std::string databaseName(int shardIndex, int shardCount);

/// The trials of shard I/N: every N-th plan trial starting at I, each with its free-flow trials
/// (with give_up: every N-th chain, so that a shard holds the trials its decisions need).
std::vector<Trial> shardTrials(const Experiment &ex, int shardIndex, int shardCount);

/// Run the missing trials of the shard into OUTDIR/databaseName(...). SIGINT and SIGTERM
/// stop the sweep: running trials are ended and not recorded, and summary.interrupted is set.
SweepSummary runSweep(const Experiment &ex, const std::string &experimentText, const SweepOptions &opts);

} // namespace karc::bench
