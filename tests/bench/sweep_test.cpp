#include "karc/bench/export.hpp"
#include "karc/bench/report.hpp"
#include "karc/bench/runner.hpp"
#include "karc/bench/trial_process.hpp"

#include "build_kind.hpp"
#include "karc/check/checker.hpp"
#include "karc/io/error.hpp"
#include "karc/io/solution.hpp"
#include "text_util.hpp"

#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace karc::bench {
namespace {

namespace fs = std::filesystem;

std::string planOption(const std::string &name, const std::string &) {
  return name == "segments" ? "" : "no option --" + name;
}

using test::count;
using test::readAll;

/// The issue's tiny experiment: 2 cases x 2 planners x 2 seeds, with free flow.
constexpr const char *kTiny = R"(name: tiny
description: two small crosses, two planners, two seeds
time_limit: 30
threads: 1
seeds: 2
cases:
  - scenario: open-cross
    robots: [2, 4]
planners:
  - planner: karc
  - planner: decoupled-rrt
)";

fs::path tempDir(const std::string &name) {
  const fs::path d = fs::temp_directory_path() / ("karc_bench_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

SweepSummary sweep(const Experiment &ex, const std::string &text, const fs::path &dir, int shard = 0, int shards = 1,
                   const std::string &binary = KARC_BINARY) {
  SweepOptions o;
  o.outDir = dir.string();
  o.binary = binary;
  o.jobs = 2;
  o.shardIndex = shard;
  o.shardCount = shards;
  return runSweep(ex, text, o);
}

/// (key, status, cost, makespan) of every trial: what a rerun of the same seeds reproduces.
std::vector<std::tuple<std::string, std::string, std::string, std::string>> outcomes(const std::string &db) {
  std::vector<std::tuple<std::string, std::string, std::string, std::string>> v;
  for (const TrialRow &t : Database(db).trials())
    v.emplace_back(t.key, t.status, std::isnan(t.cost) ? "-" : formatDouble(t.cost),
                   std::isnan(t.makespan) ? "-" : formatDouble(t.makespan));
  return v;
}

/// The tiny experiment end to end (one test: the sweep is its expensive part): rows,
/// checked answers, free flow, CSV, OMPL logs, report, resume, refusal, shards.
TEST(TinySweep, EndToEnd) {
  const auto ex_ = std::make_unique<Experiment>(parseExperiment(kTiny, "tiny.yaml", ".", planOption));
  const auto dir_ = std::make_unique<fs::path>(tempDir("tiny"));
  const auto summary_ = std::make_unique<SweepSummary>(sweep(*ex_, kTiny, *dir_));
  ASSERT_FALSE(summary_->interrupted);
  EXPECT_EQ(summary_->ran, ex_->trials.size());
  EXPECT_EQ(ex_->trials.size(), 2u * 2u * ((1 + 2) + (1 + 4)));
  const Results r = readResults(summary_->database);
  ASSERT_EQ(r.trials.size(), ex_->trials.size());
  ASSERT_EQ(r.runs.size(), 1u);
  EXPECT_GT(r.runs[0].cores, 0);
  EXPECT_GT(r.runs[0].memoryMiB, 0.0);
  EXPECT_FALSE(r.runs[0].karcVersion.empty());
  EXPECT_FALSE(r.runs[0].finished.empty());
  EXPECT_EQ(r.name, "tiny");
  EXPECT_EQ(r.experiment, kTiny);
  size_t solvedPlans = 0;
  for (const TrialRow &t : r.trials) {
    ASSERT_EQ(t.status, "solved") << t.key << ": " << t.message;
    EXPECT_GT(t.cost, 0.0);
    EXPECT_GT(t.runtime, 0.0);
    EXPECT_GT(t.peakMemory, 1.0);
    // The stored answer is the one the database describes, and the checker accepts it.
    const Case &c = ex_->cases[t.caseName == "open-cross-2-unicycle1" ? 0 : 1];
    const fs::path sol = *dir_ / "trials" / t.key / "solution.yaml";
    if (t.kind == "plan") {
      ++solvedPlans;
      const CheckReport rep = checkSolution(c.instance, loadSolution(sol.string(), &c.instance));
      EXPECT_TRUE(rep.valid()) << t.key;
      EXPECT_DOUBLE_EQ(rep.cost, t.cost);
      EXPECT_DOUBLE_EQ(rep.makespan, t.makespan);
      // Free flow: as good as or better than planning with the others around.
      const FreeFlow &f = r.freeFlow.at(t.key);
      ASSERT_FALSE(std::isnan(f.cost)) << t.key;
      EXPECT_LE(f.makespan, f.cost);
      EXPECT_GE(f.cost, c.straightCost);
    } else
      EXPECT_EQ(loadSolution(sol.string()).result.size(), 1u);
  }
  EXPECT_EQ(solvedPlans, 8u);
  EXPECT_TRUE(r.cases.size() == 2 && r.cases[1].robots == 4 && r.cases[1].straightCost > 0);

  const std::string csv = toCsv({r});
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("experiment,key,kind,case,", 0), 0u);
  size_t rows = 0, plans = 0;
  while (std::getline(in, line)) {
    ++rows;
    if (line.find(",plan,") != std::string::npos) {
      ++plans;
      EXPECT_NE(line.find(",solved,"), std::string::npos) << line;
    }
  }
  EXPECT_EQ(rows, r.trials.size());
  EXPECT_EQ(plans, 8u);

  const auto logs = toOmplLogs(r);
  ASSERT_EQ(logs.size(), 2u);
  const std::string &log = logs.at("open-cross-4-unicycle1.log");
  // The fixed preamble of OMPL's format, then per planner its runs, each ending with "; ".
  for (const char *s : {"karc version ", "\nExperiment tiny.open-cross-4-unicycle1\n", "\nRunning on ",
                        "\nStarting at ", "\n30 seconds per run\n", "\n2 runs per planner\n",
                        "\n1 enum type\nstatus|solved|unsolved|timeout|memory|crash|invalid|skipped\n",
                        "\n2 planners\n", "\nkarc\n2 common properties\n", "\ndecoupled-rrt\n",
                        "\n14 properties for each run\ntime REAL\n", "\nstatus ENUM\n", "\n2 runs\n"})
    EXPECT_NE(log.find(s), std::string::npos) << s;
  size_t runLines = 0;
  std::istringstream lines(log);
  while (std::getline(lines, line))
    if (line.size() > 2 && line.substr(line.size() - 2) == "; ") {
      ++runLines;
      EXPECT_EQ(std::count(line.begin(), line.end(), ';'), 14) << line;
    }
  EXPECT_EQ(runLines, 4u);
  EXPECT_GT(std::count(log.begin(), log.end(), '\n'), 30);

  const std::string page = renderReport({r});
  test::expectStandalonePage(page, 4);
  EXPECT_NE(page.find("<h3>open-cross / unicycle1</h3>"), std::string::npos);
  EXPECT_EQ(count(page, "data-planner=\"karc\""), 4u);
  // Per case and planner a Table I row: 2 cases x 2 planners.
  EXPECT_EQ(count(page, "<tr><td title="), 4u);

  // Nothing left to do on a rerun; a different experiment is refused in the same folder.
  const SweepSummary again = sweep(*ex_, kTiny, *dir_);
  EXPECT_EQ(again.ran, 0u);
  EXPECT_EQ(again.alreadyDone, ex_->trials.size());
  EXPECT_EQ(Database(again.database).runs().size(), 2u);
  std::string other = kTiny;
  other.replace(other.find("seeds: 2"), 8, "seeds: 3");
  const Experiment ex = parseExperiment(other, "other.yaml", ".", planOption);
  try {
    sweep(ex, other, *dir_);
    FAIL() << "no error";
  } catch (const InputError &e) {
    EXPECT_NE(std::string(e.what()).find("results.db: experiment: holds results of a different experiment"),
              std::string::npos)
        << e.what();
  }

  const fs::path d = tempDir("shards");
  std::vector<std::string> dbs;
  size_t total = 0;
  for (int i = 0; i < 3; ++i) {
    const SweepSummary s = sweep(*ex_, kTiny, d, i, 3);
    EXPECT_EQ(fs::path(s.database).filename(), "shard-" + std::to_string(i) + "-of-3.db");
    EXPECT_EQ(s.ran, shardTrials(*ex_, i, 3).size());
    total += s.ran;
    dbs.push_back(s.database);
  }
  EXPECT_EQ(total, ex_->trials.size());
  const std::string merged = (d / "merged.db").string();
  size_t dup = 1;
  EXPECT_EQ(mergeDatabases(dbs, merged, &dup), ex_->trials.size());
  EXPECT_EQ(dup, 0u);
  // The same answers as the whole sweep; in a sanitizer build only the same statuses: there
  // the RRT planners reach their wall-clock budgets, which then decide (docs/hardening.md).
  if (karc::test::kSanitized) {
    std::vector<std::pair<std::string, std::string>> a, b;
    for (const auto &o : outcomes(merged))
      a.emplace_back(std::get<0>(o), std::get<1>(o));
    for (const auto &o : outcomes(summary_->database))
      b.emplace_back(std::get<0>(o), std::get<1>(o));
    EXPECT_EQ(a, b);
  } else {
    EXPECT_EQ(outcomes(merged), outcomes(summary_->database));
  }
  EXPECT_EQ(Database(merged).runs().size(), 3u);
  EXPECT_EQ(Database(merged).meta("fingerprint"), ex_->fingerprint);
  // A shard merged twice is counted once.
  EXPECT_EQ(mergeDatabases({dbs[0], dbs[0], dbs[1], dbs[2]}, merged, &dup), ex_->trials.size());
  EXPECT_EQ(dup, shardTrials(*ex_, 0, 3).size());
  fs::remove_all(*dir_);
  fs::remove_all(d);
}

// Options reach `karc plan` as --KEY=VALUE, so that a flag takes true or false (before, the
// flag and its value went as two arguments and every trial ended with exit 2).
TEST(TinySweep, FlagOptionsReachThePlanner) {
  constexpr const char *kFlags = R"(name: flags
time_limit: 30
threads: 1
seeds: 1
free_flow: false
cases:
  - scenario: open-cross
    robots: [2]
planners:
  - planner: karc
    label: karc-shorten
    options: {shorten-rrt: true, segments: 2}
  - planner: karc
    label: karc-plain
    options: {shorten-rrt: false}
)";
  const Experiment ex = parseExperiment(kFlags, "flags.yaml", ".", [](const std::string &k, const std::string &) {
    return k == "segments" || k == "shorten-rrt" ? "" : "no option --" + k;
  });
  const fs::path dir = tempDir("flags");
  const SweepSummary s = sweep(ex, kFlags, dir);
  for (const TrialRow &t : Database(s.database).trials())
    EXPECT_EQ(t.status, "solved") << t.key << ": " << t.message;
  EXPECT_EQ(Database(s.database).trials().size(), 2u);
}

TEST(SweepMerge, RefusesDifferentExperimentsAndKeepsTheExistingOutput) {
  const fs::path d = tempDir("merge");
  const std::string a = kTiny;
  std::string b = kTiny;
  b.replace(b.find("seeds: 2"), 8, "seeds: 1");
  Database((d / "a.db").string()).initialize(parseExperiment(a, "a.yaml", ".", planOption), a);
  Database((d / "b.db").string()).initialize(parseExperiment(b, "b.yaml", ".", planOption), b);
  std::ofstream(d / "out.db") << "precious";
  EXPECT_THROW(mergeDatabases({(d / "a.db").string(), (d / "b.db").string()}, (d / "out.db").string(), nullptr),
               InputError);
  EXPECT_EQ(readAll(d / "out.db"), "precious");
  EXPECT_THROW(mergeDatabases({(d / "missing.db").string()}, (d / "out.db").string(), nullptr), InputError);
  EXPECT_THROW(readResults((d / "out.db").string()), InputError);
  fs::remove_all(d);
}

/// Trials over their limits: the fake planners of fake_planner.cpp, run by this binary.
TEST(SweepLimits, TimeoutMemoryAndCrashAreRecordedAsSuch) {
  std::string text = R"(name: faults
time_limit: 5
grace: 0.5
memory_limit: 1024
threads: 1
seeds: [7]
cases:
  - scenario: open-cross
    robots: 2
planners:
  - planner: karc
    label: sleep
  - planner: karc
    label: hog
  - planner: karc
    label: segv
  - planner: karc
)";
  // Without the address-space limit (sanitizer builds) the hog would take the machine's memory.
  const std::string hog = "  - planner: karc\n    label: hog\n";
  if (!kTrialMemoryLimited)
    text.erase(text.find(hog), hog.size());
  Experiment ex = parseExperiment(text, "faults.yaml", ".", planOption);
  for (PlannerConfig &p : ex.planners)
    if (p.label != "karc")
      p.planner = p.label;
  const fs::path d = tempDir("faults");
  ::setenv("KARC_TEST_FAKE_PLAN", "1", 1);
  char self[4096] = {};
  ASSERT_GT(::readlink("/proc/self/exe", self, sizeof self - 1), 0);
  const SweepSummary s = sweep(ex, text, d, 0, 1, self);
  ::unsetenv("KARC_TEST_FAKE_PLAN");
  std::map<std::string, TrialRow> by;
  std::map<std::string, size_t> freeFlow;
  for (const TrialRow &t : Database(s.database).trials())
    if (t.kind == "plan")
      by[t.planner] = t;
    else
      ++freeFlow[t.planner + " " + t.status];
  ASSERT_EQ(by.size(), kTrialMemoryLimited ? 4u : 3u);
  // Robots alone are planned only where the plan trial was solved.
  std::map<std::string, size_t> expected{{"karc solved", 2}, {"segv skipped", 2}, {"sleep skipped", 2}};
  if (kTrialMemoryLimited)
    expected["hog skipped"] = 2;
  EXPECT_EQ(freeFlow, expected);
  EXPECT_EQ(by["sleep"].status, "timeout");
  EXPECT_GE(by["sleep"].wallTime, 5.5);
  EXPECT_LT(by["sleep"].wallTime, 30.0);
  if (kTrialMemoryLimited)
    EXPECT_EQ(by["hog"].status, "memory") << by["hog"].message;
  EXPECT_EQ(by["segv"].status, "crash");
  EXPECT_EQ(by["segv"].signal, SIGSEGV);
  EXPECT_NE(by["segv"].message.find("signal 11"), std::string::npos);
  EXPECT_EQ(by["karc"].status, "solved") << by["karc"].message;
  fs::remove_all(d);
}

/// give_up: a planner that solves none of a case's first K seeds is not run on the rest of
/// them nor on the larger robot counts; one that solves one of them goes on. The same trials
/// run at any --jobs, and two shards merged hold what the unsharded run holds.
TEST(SweepGiveUp, PlannersThatFailTheFirstSeedsAreNotRunFurther) {
  const std::string text = R"(name: give-up
time_limit: 30
threads: 1
free_flow: false
give_up: 2
seeds: 3
cases:
  - scenario: open-cross
    robots: [4, 2]
planners:
  - planner: karc
    label: fail
  - planner: karc
    label: odd
)";
  Experiment ex = parseExperiment(text, "give-up.yaml", ".", planOption);
  for (PlannerConfig &p : ex.planners)
    p.planner = p.label;
  char self[4096] = {};
  ASSERT_GT(::readlink("/proc/self/exe", self, sizeof self - 1), 0);
  ::setenv("KARC_TEST_FAKE_PLAN", "1", 1);
  const fs::path d = tempDir("give_up");
  SweepOptions o;
  o.binary = self;
  std::vector<std::vector<std::tuple<std::string, std::string, std::string, std::string>>> runs;
  for (int jobs : {1, 2}) {
    o.outDir = (d / ("jobs" + std::to_string(jobs))).string();
    o.jobs = jobs;
    runs.push_back(outcomes(runSweep(ex, text, o).database));
  }
  o.jobs = 2;
  std::vector<std::string> shards;
  for (int i = 0; i < 2; ++i) {
    o.outDir = (d / "shards").string();
    o.shardIndex = i;
    o.shardCount = 2;
    shards.push_back(runSweep(ex, text, o).database);
  }
  ::unsetenv("KARC_TEST_FAKE_PLAN");
  mergeDatabases(shards, (d / "merged.db").string(), nullptr);
  runs.push_back(outcomes((d / "merged.db").string()));
  std::map<std::string, std::string> status;
  for (const auto &[key, st, cost, makespan] : runs[0])
    status[key] = st;
  const std::map<std::string, std::string> expected{
      {"open-cross-2-unicycle1.fail.s1", "unsolved"}, {"open-cross-2-unicycle1.fail.s2", "unsolved"},
      {"open-cross-2-unicycle1.fail.s3", "skipped"},  {"open-cross-4-unicycle1.fail.s1", "skipped"},
      {"open-cross-4-unicycle1.fail.s2", "skipped"},  {"open-cross-4-unicycle1.fail.s3", "skipped"},
      {"open-cross-2-unicycle1.odd.s1", "solved"},    {"open-cross-2-unicycle1.odd.s2", "unsolved"},
      {"open-cross-2-unicycle1.odd.s3", "solved"},    {"open-cross-4-unicycle1.odd.s1", "solved"},
      {"open-cross-4-unicycle1.odd.s2", "unsolved"},  {"open-cross-4-unicycle1.odd.s3", "solved"}};
  EXPECT_EQ(status, expected);
  auto sorted = [](auto v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  EXPECT_EQ(sorted(runs[1]), sorted(runs[0]));
  EXPECT_EQ(sorted(runs[2]), sorted(runs[0]));
  for (const TrialRow &t : Database((d / "jobs1" / "results.db").string()).trials())
    if (t.status == "skipped")
      EXPECT_NE(t.message.find("given up (none of the first 2 seeds solved on open-cross-2-unicycle1)"),
                std::string::npos)
          << t.message;
  // The report counts given-up trials apart from the ones that ran.
  const std::string html = renderReport({readResults((d / "jobs1" / "results.db").string())});
  EXPECT_NE(html.find("1 not run (given up), 2 unsolved"), std::string::npos);
  EXPECT_NE(html.find("3 not run (given up)"), std::string::npos);
  fs::remove_all(d);
}

/// `karc bench` itself, interrupted with SIGINT after its first trials, then resumed.
TEST(SweepCli, InterruptedSweepResumesWithOnlyWhatWasMissing) {
  const fs::path d = tempDir("resume");
  const fs::path exp = d / "tiny.yaml";
  std::ofstream(exp) << kTiny;
  const fs::path out = d / "out", db = out / "results.db";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open((d / "first.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execl(KARC_BINARY, KARC_BINARY, "bench", exp.c_str(), "-o", out.c_str(), "--jobs", "1", nullptr);
    ::_exit(127);
  }
  size_t before = 0;
  for (int i = 0; i < 3000 && before < 3; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::error_code ec;
    if (fs::exists(db, ec))
      before = Database(db.string()).trials().size();
  }
  ::kill(pid, SIGINT);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130) << readAll(d / "first.txt");
  const size_t kept = Database(db.string()).trials().size();
  EXPECT_GE(kept, 3u);
  EXPECT_LT(kept, 32u) << "the sweep finished before it could be interrupted";
  EXPECT_NE(readAll(d / "first.txt").find("interrupted: "), std::string::npos);

  const std::string cmd = std::string(KARC_BINARY) + " bench '" + exp.string() + "' -o '" + out.string() +
                          "' --jobs 2 >'" + (d / "second.txt").string() + "' 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << readAll(d / "second.txt");
  const std::string second = readAll(d / "second.txt");
  EXPECT_NE(second.find(std::to_string(kept) + " already done, " + std::to_string(32 - kept) + " to run"),
            std::string::npos)
      << second;
  const Database done(db.string());
  const auto trials = done.trials();
  ASSERT_EQ(trials.size(), 32u);
  const auto runs = done.runs();
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_TRUE(runs[0].finished.size() > 0);
  size_t inSecond = 0;
  for (const TrialRow &t : trials) {
    inSecond += t.runId == runs[1].id;
    EXPECT_EQ(t.status, "solved") << t.key;
  }
  EXPECT_EQ(inSecond, 32 - kept);
  EXPECT_TRUE(fs::is_regular_file(out / "results.csv"));
  EXPECT_TRUE(fs::is_regular_file(out / "ompl" / "open-cross-2-unicycle1.log"));
  fs::remove_all(d);
}

} // namespace
} // namespace karc::bench
