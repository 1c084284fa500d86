// Benchmark experiments (docs/bench.md): a YAML file naming cases (built-in scenarios
// with robot counts and models, instance files or folders), planners with options, seeds
// and per-trial limits, expanded into a fixed, numbered list of trials.
#pragma once

#include "karc/io/instance.hpp"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace karc::bench {

/// One problem of the sweep. Built-in scenarios are generated; instance files are read.
struct Case {
  std::string name;     ///< unique in the experiment, e.g. open-cross-8-unicycle1
  std::string group;    ///< the chart it belongs to: scenario or folder, and model
  std::string scenario; ///< scenario name or instance folder/file stem
  std::string model;    ///< robots' model ("mixed" when they differ)
  std::string origin;   ///< the scenario call or instance path it came from
  int robots = 0;
  /// Straight-line bound: sum and max over robots of |goal - start| / v_max.
  double straightCost = 0.0, straightMakespan = 0.0;
  /// Why the case cannot be run (karc cannot load the instance); empty when it can.
  std::string error;
  /// A built-in scenario (its group's cases differ only in their robot count), not a file.
  bool generated = false;
  Instance instance; ///< the problem (valid when error is empty)
};

struct PlannerConfig {
  std::string label;   ///< unique name in results (default: the planner name)
  std::string planner; ///< `karc plan --planner` name
  /// Extra `karc plan` options, as option name (without dashes) -> value.
  std::map<std::string, std::string> options;
};

enum class TrialKind { Plan, FreeFlow };

/// One run of one planner on one problem with one seed. Free-flow trials plan robot
/// `robot` of the case alone with the same planner, options and seed; they belong to the
/// unit of their plan trial and run only when it is solved.
struct Trial {
  int index = 0;   ///< position in the experiment's trial list (ordering)
  int unit = 0;    ///< index of its plan trial among the plan trials (sharding)
  std::string key; ///< stable name: CASE.LABEL.sSEED[.rROBOT]
  TrialKind kind = TrialKind::Plan;
  int caseIndex = 0, plannerIndex = 0;
  unsigned seed = 0;
  int seedIndex = 0; ///< position of the seed in Experiment::seeds
  /// The trials a `give_up` decision links (one planner on a scenario's group of robot
  /// counts, or on one instance); shards keep a chain together when give_up is set.
  int chain = 0;
  int robot = -1; ///< free-flow trials only
};

struct Experiment {
  std::string name, description;
  std::string file;         ///< the experiment file, for messages
  double timeLimit = 0.0;   ///< seconds per trial, passed to the planner
  double grace = 5.0;       ///< seconds past the limit before a trial is killed
  double memoryLimit = 0.0; ///< MiB of address space per trial
  int threads = 0;          ///< per trial; 0: cores / jobs
  bool freeFlow = true;     ///< also plan each robot alone (free-flow reference)
  /// 0: run every trial. K > 0: a planner that solves none of a case's first K seeds is
  /// not run on its other seeds, nor on the larger robot counts of the same scenario and
  /// model (their trials are recorded as skipped).
  int giveUp = 0;
  std::vector<unsigned> seeds;
  std::vector<Case> cases;
  std::vector<PlannerConfig> planners;
  std::vector<Trial> trials;
  /// Canonical description of everything that determines the results (cases with a
  /// digest of their instance, planners, seeds, limits); a resumed or merged database
  /// must hold the same.
  std::string fingerprint;
};

/// Why `karc plan` would refuse the option `--name=value` (its name, type or range), or empty
/// when it takes it.
using OptionCheck = std::function<std::string(const std::string &name, const std::string &value)>;

/// Read and expand an experiment file; relative instance paths are resolved against the
/// file's folder. Every planner option is checked by `checkOption`; bad input throws
/// InputError naming the file, line and field.
Experiment loadExperiment(const std::string &path, const OptionCheck &checkOption);
Experiment parseExperiment(const std::string &yaml, const std::string &file, const std::string &baseDir,
                           const OptionCheck &checkOption);

const char *kindName(TrialKind k);

/// "I/N" -> {I, N}, 0 <= I < N; InputError otherwise.
std::pair<int, int> parseShard(const std::string &text);

} // namespace karc::bench
