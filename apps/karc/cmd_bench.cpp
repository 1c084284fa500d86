// karc bench EXPERIMENT -o DIR [--jobs N] [--shard I/N] [--list]: run a benchmark sweep
// into a results database (docs/bench.md); karc bench merge DB... -o DB merges sweeps;
// karc bench export DB... --csv FILE --ompl DIR writes the CSV and OMPL benchmark logs.
// Exit 0 done, 1 done with invalid answers, 2 bad input, 130 interrupted (resumable).
#include "commands.hpp"
#include "karc/bench/export.hpp"
#include "karc/bench/runner.hpp"
#include "karc/io/error.hpp"
#include "karc/io/yaml_util.hpp"

#include <filesystem>
#include <iostream>
#include <memory>
#include <unistd.h>
#include <vector>

namespace karc::cli {

namespace fs = std::filesystem;

namespace {

/// Why `karc plan` would refuse `--name=value` (empty: it takes it): the experiment's planner
/// options are passed to it so, and checked here by its own option declarations, their types
/// and ranges, at load.
std::string planOptionError(const std::string &name, const std::string &value) {
  CLI::App probe;
  Runner ignored;
  addPlanCommand(probe, ignored);
  CLI::App *plan = probe.get_subcommand("plan");
  if (plan->get_option_no_throw("--" + name) == nullptr)
    return "`karc plan` has no option --" + name;
  try {
    // `karc plan probe.yaml -o probe.yaml --NAME=VALUE`, in CLI11's reversed order.
    probe.parse(std::vector<std::string>{"--" + name + "=" + value, "probe.yaml", "-o", "probe.yaml", "plan"});
  } catch (const CLI::ParseError &e) {
    return std::string("`karc plan` refuses it: ") + e.what();
  }
  return "";
}

std::string selfExecutable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw std::runtime_error("cannot find the karc executable (/proc/self/exe): " + ec.message());
  return p.string();
}

/// writeFileAtomic's failures (unwritable output) are bad input: exit 2, one line.
void writeOutput(const std::string &path, const std::string &content) {
  try {
    writeFileAtomic(path, content);
  } catch (const std::runtime_error &e) {
    throw InputError(e.what());
  }
}

void writeExports(const std::vector<std::string> &dbs, const std::string &csv, const std::string &omplDir) {
  std::vector<bench::Results> res;
  for (const std::string &d : dbs)
    res.push_back(bench::readResults(d));
  if (!csv.empty()) {
    writeOutput(csv, bench::toCsv(res));
    std::cout << "wrote " << csv << "\n";
  }
  if (!omplDir.empty()) {
    std::error_code ec;
    fs::create_directories(omplDir, ec);
    if (ec)
      inputError(omplDir, 0, "--ompl", "cannot create folder: " + ec.message());
    size_t n = 0;
    for (const bench::Results &r : res)
      for (const auto &[name, text] : bench::toOmplLogs(r)) {
        writeOutput((fs::path(omplDir) / name).string(), text);
        ++n;
      }
    std::cout << "wrote " << n << " OMPL benchmark logs to " << omplDir << "\n";
  }
}

} // namespace

void addBenchCommand(CLI::App &app, Runner &run) {
  struct Opts {
    std::string experiment, output, shard = "0/1";
    int jobs = 0;
    bool list = false;
    std::vector<std::string> inputs;
    std::string mergeOut, csv, ompl;
  };
  auto o = std::make_shared<Opts>();
  auto *sub = app.add_subcommand("bench", "Run a benchmark experiment into a results database (docs/bench.md)");
  sub->add_option("experiment", o->experiment, "experiment file (YAML)");
  sub->add_option("-o,--output", o->output, "output folder (results.db, trials/, cases/, exports)");
  sub->add_option("-j,--jobs", o->jobs,
                  "trials at a time (0: cores); each gets cores/N threads unless the "
                  "experiment sets threads")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  sub->add_option("--shard", o->shard, "run every N-th trial starting at I (0 <= I < N) into shard-I-of-N.db")
      ->capture_default_str();
  sub->add_flag("--list", o->list, "print the trials (of the shard) and exit");

  auto *merge = sub->add_subcommand("merge", "Merge results databases of one experiment (shards) into one");
  merge->add_option("databases", o->inputs, "results databases")->required();
  merge->add_option("-o,--output", o->mergeOut, "database to write")->required();

  auto *exp = sub->add_subcommand("export", "Write results as CSV and as OMPL benchmark logs (Planner Arena)");
  exp->add_option("databases", o->inputs, "results databases")->required();
  exp->add_option("--csv", o->csv, "CSV file to write, one row per trial");
  exp->add_option("--ompl", o->ompl, "folder to write one OMPL benchmark log per case into");

  merge->callback([o, &run] {
    run = [o] {
      size_t dup = 0;
      const size_t rows = bench::mergeDatabases(o->inputs, o->mergeOut, &dup);
      std::cout << "merged " << o->inputs.size() << " databases: " << rows << " trials";
      if (dup)
        std::cout << " (" << dup << " present twice, kept once)";
      std::cout << " -> " << o->mergeOut << "\n";
      return 0;
    };
  });
  exp->callback([o, &run] {
    run = [o] {
      if (o->csv.empty() && o->ompl.empty())
        inputError("export", 0, "", "nothing to write: give --csv FILE and/or --ompl DIR");
      writeExports(o->inputs, o->csv, o->ompl);
      return 0;
    };
  });
  sub->callback([o, sub, &run] {
    if (!sub->get_subcommands().empty())
      return;
    run = [o] {
      if (o->experiment.empty())
        inputError("bench", 0, "", "missing experiment file (karc bench EXPERIMENT -o DIR)");
      const auto [shard, shards] = bench::parseShard(o->shard);
      const std::string text = yaml::readFile(o->experiment);
      const bench::Experiment ex =
          bench::parseExperiment(text, o->experiment, fs::path(o->experiment).parent_path().string(), planOptionError);
      if (o->list) {
        for (const bench::Trial &t : bench::shardTrials(ex, shard, shards)) {
          const bench::Case &c = ex.cases[static_cast<size_t>(t.caseIndex)];
          std::cout << t.index << "\t" << t.key << "\t" << bench::kindName(t.kind) << "\t" << c.name << "\t"
                    << ex.planners[static_cast<size_t>(t.plannerIndex)].label << "\t" << t.seed << "\n";
        }
        for (const bench::Case &c : ex.cases)
          if (!c.error.empty())
            std::cerr << "skipped " << c.name << ": " << c.error << "\n";
        return 0;
      }
      if (o->output.empty())
        inputError("bench", 0, "--output", "missing output folder (-o DIR)");
      for (const bench::Case &c : ex.cases)
        if (!c.error.empty())
          std::cerr << "skipped case " << c.name << " (karc cannot load it): " << c.error << "\n";
      bench::SweepOptions so;
      so.outDir = o->output;
      so.binary = selfExecutable();
      so.jobs = o->jobs;
      so.shardIndex = shard;
      so.shardCount = shards;
      so.progressBar = ::isatty(STDERR_FILENO);
      so.out = &std::cout;
      so.err = &std::cerr;
      const bench::SweepSummary sum = bench::runSweep(ex, text, so);
      std::cout << (sum.interrupted ? "interrupted: " : "done: ") << sum.ran << " trials run now";
      for (const auto &[status, n] : sum.byStatus)
        std::cout << ", " << n << " " << status;
      std::cout << "; " << sum.alreadyDone << " from before -> " << sum.database << "\n";
      if (sum.interrupted) {
        std::cout << "run the same command again to resume\n";
        return 130;
      }
      if (shards == 1)
        writeExports({sum.database}, (fs::path(o->output) / "results.csv").string(),
                     (fs::path(o->output) / "ompl").string());
      const size_t invalid = sum.byStatus.count("invalid") ? sum.byStatus.at("invalid") : 0;
      if (invalid)
        std::cerr << "error: " << invalid << " answers the planners called solved were rejected by the checker "
                  << "(status invalid, see above)\n";
      return invalid ? 1 : 0;
    };
  });
}

} // namespace karc::cli
