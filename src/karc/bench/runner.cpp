#include "karc/bench/runner.hpp"

#include "karc/bench/machine.hpp"
#include "karc/bench/report_text.hpp"
#include "karc/bench/trial_process.hpp"
#include "karc/io/error.hpp"
#include "karc/io/instance.hpp"
#include "karc/planner/free_flow.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <deque>
#include <filesystem>
#include <limits>
#include <sstream>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>

namespace karc::bench {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

volatile std::sig_atomic_t gStop = 0;
extern "C" void onStopSignal(int) { gStop = 1; }

/// SIGINT/SIGTERM set gStop while a sweep runs; the previous handlers come back after.
class StopSignals {
public:
  StopSignals() {
    gStop = 0;
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &oldInt_);
    sigaction(SIGTERM, &sa, &oldTerm_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &oldInt_, nullptr);
    sigaction(SIGTERM, &oldTerm_, nullptr);
  }

private:
  struct sigaction oldInt_ {
  }, oldTerm_{};
};

std::string duration(double s) {
  const long t = std::lround(std::max(0.0, s));
  std::ostringstream ss;
  if (t >= 3600)
    ss << t / 3600 << "h" << (t % 3600) / 60 << "m";
  else if (t >= 60)
    ss << t / 60 << "m" << t % 60 << "s";
  else
    ss << t << "s";
  return ss.str();
}

/// Write `content` unless the file already holds exactly that.
void writeIfChanged(const fs::path &p, const std::string &content) {
  std::error_code ec;
  if (fs::is_regular_file(p, ec) && readText(p) == content)
    return;
  writeFileAtomic(p.string(), content);
}

struct Running {
  Trial trial;
  pid_t pid = 0;
  Clock::time_point start;
  bool killed = false;
};

class Sweep {
public:
  Sweep(const Experiment &ex, const SweepOptions &o) : ex_(ex), o_(o), smaller_(smallerCases(ex)) {}

  SweepSummary run(const std::string &experimentText) {
    SweepSummary sum;
    std::error_code ec;
    fs::create_directories(fs::path(o_.outDir) / "cases", ec);
    if (ec)
      inputError(o_.outDir, 0, "--output", "cannot create folder: " + ec.message());
    sum.database = (fs::path(o_.outDir) / databaseName(o_.shardIndex, o_.shardCount)).string();
    Database db(sum.database);
    db.initialize(ex_, experimentText);

    // Plan trials in order; free-flow trials wait for their plan trial (by unit) and
    // run only when it is solved, else they are recorded as skipped.
    const std::vector<Trial> mine = shardTrials(ex_, o_.shardIndex, o_.shardCount);
    for (const TrialRow &t : db.trials())
      status_[t.key] = t.status;
    std::deque<Trial> plans, ready;
    std::map<int, std::vector<Trial>> waiting;
    std::map<int, std::string> planKey;
    size_t missing = 0;
    for (const Trial &t : mine) {
      if (t.kind == TrialKind::Plan)
        planKey[t.unit] = t.key;
      if (status_.count(t.key))
        continue;
      ++missing;
      if (t.kind == TrialKind::Plan)
        plans.push_back(t);
      else
        waiting[t.unit].push_back(t);
    }
    sum.shardTrials = mine.size();
    sum.alreadyDone = mine.size() - missing;
    std::deque<Trial> all(plans.begin(), plans.end());
    for (const auto &[u, v] : waiting)
      all.insert(all.end(), v.begin(), v.end());
    writeInstances(all);

    const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    const int jobs = o_.jobs > 0 ? o_.jobs : cores;
    threads_ = ex_.threads > 0 ? ex_.threads : std::max(1, cores / jobs);
    const Machine m = describeMachine();
    RunRow run;
    run.started = utcNow();
    run.host = m.host;
    run.cpu = m.cpu;
    run.cores = m.cores;
    run.memoryMiB = m.memoryMiB;
    run.os = m.os;
    run.karcVersion = karcRevision();
    run.shard = std::to_string(o_.shardIndex) + "/" + std::to_string(o_.shardCount);
    run.jobs = jobs;
    run.threads = threads_;
    run.loadStart = loadAverage();
    const int runId = db.beginRun(run);
    if (o_.out)
      *o_.out << ex_.name << ": " << mine.size() << " trials in this shard, " << sum.alreadyDone << " already done, "
              << missing << " to run (" << jobs << " at a time, " << threads_ << " thread(s) each) -> " << sum.database
              << std::endl;
    if (o_.err && run.loadStart > 0.5 * cores)
      *o_.err << "warning: load average " << report::fix(run.loadStart) << " on " << cores
              << " cores: other work is running, runtimes will be upper bounds" << std::endl;

    const StopSignals signals;
    std::vector<Running> running;
    const Clock::time_point t0 = Clock::now();
    Clock::time_point lastBar{};
    const size_t total = missing;
    auto record = [&](TrialRow row) {
      row.runId = runId;
      db.record(row);
      status_[row.key] = row.status;
      ++sum.ran;
      ++sum.byStatus[row.status];
      report(row, sum.ran, total);
    };
    // A unit's plan trial is known: queue its free-flow trials or record them as skipped.
    auto release = [&](int unit, const std::string &status) {
      auto it = waiting.find(unit);
      if (it == waiting.end())
        return;
      for (const Trial &f : it->second)
        if (status == "solved")
          ready.push_back(f);
        else
          record(skipped(f, status));
      waiting.erase(it);
    };
    for (const auto &[unit, key] : planKey)
      if (status_.count(key))
        release(unit, status_[key]);
    size_t scanned = std::numeric_limits<size_t>::max(); // outcomes known at the last idle scan
    while ((!plans.empty() || !ready.empty() || !running.empty()) && !gStop) {
      while (static_cast<int>(running.size()) < jobs) {
        if (!ready.empty()) {
          running.push_back(start(ready.front()));
          ready.pop_front();
          continue;
        }
        // The first plan trial that may start; those given up are recorded at once. A scan
        // that started nothing is repeated only once another outcome is recorded.
        if (status_.size() == scanned)
          break;
        bool started = false;
        for (auto it = plans.begin(); it != plans.end() && !started;) {
          const Gate g = gate(*it);
          if (g.verdict == Verdict::Wait) {
            ++it;
            continue;
          }
          const Trial t = *it;
          it = plans.erase(it);
          if (g.verdict == Verdict::Run) {
            running.push_back(start(t));
            started = true;
          } else {
            record(givenUp(t, g.decidedBy));
            release(t.unit, "skipped");
          }
        }
        if (!started) {
          scanned = status_.size();
          break;
        }
      }
      bool reaped = false;
      for (size_t i = 0; i < running.size();) {
        int st = 0;
        rusage ru{};
        const pid_t r = ::wait4(running[i].pid, &st, WNOHANG, &ru);
        if (r == running[i].pid) {
          const TrialRow row = finish(running[i], st, ru);
          record(row);
          if (running[i].trial.kind == TrialKind::Plan)
            release(running[i].trial.unit, row.status);
          running.erase(running.begin() + static_cast<long>(i));
          reaped = true;
          continue;
        }
        const double age = std::chrono::duration<double>(Clock::now() - running[i].start).count();
        if (!running[i].killed && age > ex_.timeLimit + ex_.grace) {
          ::kill(-running[i].pid, SIGKILL);
          running[i].killed = true;
        }
        ++i;
      }
      if (o_.progressBar && o_.err && Clock::now() - lastBar > std::chrono::milliseconds(500)) {
        drawBar(sum, total, t0);
        lastBar = Clock::now();
      }
      if (!reaped)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (gStop) {
      for (Running &r : running)
        ::kill(-r.pid, SIGKILL);
      for (Running &r : running)
        ::waitpid(r.pid, nullptr, 0);
      sum.interrupted = true;
    }
    db.endRun(runId, loadAverage());
    if (o_.progressBar && o_.err)
      *o_.err << "\r\033[K" << std::flush;
    return sum;
  }

private:
  fs::path caseFile(const Trial &t) const {
    const Case &c = ex_.cases[static_cast<size_t>(t.caseIndex)];
    return fs::path(o_.outDir) / "cases" /
           (t.kind == TrialKind::Plan ? c.name + ".yaml" : c.name + ".r" + std::to_string(t.robot) + ".yaml");
  }
  fs::path trialDir(const Trial &t) const { return fs::path(o_.outDir) / "trials" / t.key; }

  const Instance &instanceOf(const Trial &t) {
    const Case &c = ex_.cases[static_cast<size_t>(t.caseIndex)];
    if (t.kind == TrialKind::Plan)
      return c.instance;
    const std::string k = c.name + "#" + std::to_string(t.robot);
    auto it = solo_.find(k);
    if (it == solo_.end())
      it = solo_.emplace(k, robotAlone(c.instance, t.robot)).first;
    return it->second;
  }

  void writeInstances(const std::deque<Trial> &todo) {
    std::set<std::string> written;
    for (const Trial &t : todo) {
      const fs::path p = caseFile(t);
      if (written.insert(p.string()).second)
        writeIfChanged(p, instanceToYaml(instanceOf(t)));
    }
  }

  Running start(const Trial &t) {
    const PlannerConfig &pc = ex_.planners[static_cast<size_t>(t.plannerIndex)];
    const fs::path dir = trialDir(t);
    std::error_code ec;
    fs::remove_all(dir, ec);
    fs::create_directories(dir, ec);
    std::vector<std::string> args = {o_.binary,
                                     "plan",
                                     caseFile(t).string(),
                                     "--planner",
                                     pc.planner,
                                     "--seed",
                                     std::to_string(t.seed),
                                     "--time-limit",
                                     formatDouble(ex_.timeLimit),
                                     "--threads",
                                     std::to_string(threads_)};
    // One argument each, so that a flag takes its value too (--shorten-rrt=true).
    for (const auto &[k, v] : pc.options)
      args.push_back("--" + k + "=" + v);
    args.insert(args.end(), {"-o", (dir / "solution.yaml").string(), "--stats", (dir / "stats.json").string()});
    Running r;
    r.trial = t;
    r.start = Clock::now();
    r.pid = spawnTrial(std::move(args), (dir / "log.txt").string(), ex_.memoryLimit);
    return r;
  }

  TrialRow rowOf(const Trial &t) const {
    TrialRow row;
    row.index = t.index;
    row.key = t.key;
    row.kind = kindName(t.kind);
    row.caseName = ex_.cases[static_cast<size_t>(t.caseIndex)].name;
    row.planner = ex_.planners[static_cast<size_t>(t.plannerIndex)].label;
    row.seed = t.seed;
    row.robot = t.robot;
    return row;
  }

  enum class Verdict { Run, Wait, GiveUp };
  struct Gate {
    Verdict verdict = Verdict::Run;
    int decidedBy = -1; ///< the case whose first seeds all failed (GiveUp)
  };

  std::string planKeyOf(int caseIndex, int plannerIndex, size_t seedIndex) const {
    return ex_.cases[static_cast<size_t>(caseIndex)].name + "." +
           ex_.planners[static_cast<size_t>(plannerIndex)].label + ".s" + std::to_string(ex_.seeds[seedIndex]);
  }

  /// Per case, the generated case of the same group with the most robots below its own, or -1.
  static std::vector<int> smallerCases(const Experiment &ex) {
    std::vector<int> below(ex.cases.size(), -1);
    for (size_t c = 0; c < ex.cases.size(); ++c)
      for (size_t i = 0; i < ex.cases.size() && ex.cases[c].generated; ++i) {
        const Case &o = ex.cases[i];
        const int best = below[c];
        if (o.generated && o.error.empty() && o.group == ex.cases[c].group && o.robots < ex.cases[c].robots &&
            (best < 0 || o.robots > ex.cases[static_cast<size_t>(best)].robots))
          below[c] = static_cast<int>(i);
      }
    return below;
  }
  int smallerCase(int caseIndex) const { return smaller_[static_cast<size_t>(caseIndex)]; }

  /// give_up: whether the planner goes on after this case and the smaller ones of its
  /// group (Wait while one of their first K seeds has not finished).
  Gate caseVerdict(int caseIndex, int plannerIndex) const {
    if (const int below = smallerCase(caseIndex); below >= 0)
      if (const Gate g = caseVerdict(below, plannerIndex); g.verdict != Verdict::Run)
        return g;
    bool all = true;
    for (size_t j = 0; j < static_cast<size_t>(ex_.giveUp); ++j) {
      const auto it = status_.find(planKeyOf(caseIndex, plannerIndex, j));
      if (it == status_.end())
        all = false;
      else if (it->second == "solved")
        return {};
    }
    return all ? Gate{Verdict::GiveUp, caseIndex} : Gate{Verdict::Wait};
  }

  /// Whether a plan trial runs now, waits for the trials its give_up decision needs, or
  /// is given up. Decided by recorded outcomes only, so the same trials run at any --jobs.
  Gate gate(const Trial &t) const {
    if (ex_.giveUp <= 0)
      return {};
    if (t.seedIndex >= ex_.giveUp)
      return caseVerdict(t.caseIndex, t.plannerIndex);
    const int below = smallerCase(t.caseIndex);
    return below < 0 ? Gate{} : caseVerdict(below, t.plannerIndex);
  }

  /// A plan trial not run: its planner solved none of the first seeds of this case or of
  /// a smaller one of its group.
  TrialRow givenUp(const Trial &t, int decidedBy) const {
    TrialRow row = rowOf(t);
    row.status = "skipped";
    row.message = "not run: given up (none of the first " + std::to_string(ex_.giveUp) + " seeds solved on " +
                  ex_.cases[static_cast<size_t>(decidedBy)].name + ")";
    return row;
  }

  /// A free-flow trial not run: its plan trial was not solved, so no ratio needs it.
  TrialRow skipped(const Trial &t, const std::string &planStatus) const {
    TrialRow row = rowOf(t);
    row.status = "skipped";
    row.message = "not run: the plan trial ended " + planStatus;
    return row;
  }

  TrialRow finish(const Running &r, int st, const rusage &ru) {
    const TrialExit exit{st, ru, r.killed, std::chrono::duration<double>(Clock::now() - r.start).count()};
    return finishedTrial(rowOf(r.trial), trialDir(r.trial), exit, ex_, instanceOf(r.trial), o_.err, o_.progressBar);
  }

  void report(const TrialRow &row, size_t ran, size_t total) {
    if (o_.progressBar || !o_.out)
      return;
    std::ostringstream line;
    line << "[" << ran << "/" << total << "] " << row.key << ": " << row.status << " in " << report::fix(row.runtime)
         << " s";
    if (row.status == "solved")
      line << ", cost " << report::fix(row.cost) << ", makespan " << report::fix(row.makespan);
    else if (!row.message.empty())
      line << " (" << row.message << ")";
    *o_.out << line.str() << std::endl;
  }

  void drawBar(const SweepSummary &sum, size_t total, Clock::time_point t0) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    auto n = [&](const char *k) { return sum.byStatus.count(k) ? sum.byStatus.at(k) : size_t{0}; };
    const size_t solved = n("solved"), skippedTrials = n("skipped");
    constexpr int kWidth = 30;
    const int filled = total ? static_cast<int>(kWidth * sum.ran / total) : kWidth;
    std::string bar(static_cast<size_t>(filled), '#');
    bar.resize(kWidth, '.');
    *o_.err << "\r\033[K[" << bar << "] " << sum.ran << "/" << total << "  solved " << solved << "  failed "
            << sum.ran - solved - skippedTrials << "  elapsed " << duration(elapsed);
    if (sum.ran > 0 && sum.ran < total)
      *o_.err << "  left ~" << duration(elapsed / static_cast<double>(sum.ran) * static_cast<double>(total - sum.ran));
    *o_.err << std::flush;
  }

  const Experiment &ex_;
  const SweepOptions &o_;
  int threads_ = 1;
  std::map<std::string, Instance> solo_;
  const std::vector<int> smaller_;            ///< smallerCases(ex_)
  std::map<std::string, std::string> status_; ///< key -> status of every recorded trial
};

} // namespace

std::string databaseName(int shardIndex, int shardCount) {
  return shardCount <= 1 ? "results.db"
                         : "shard-" + std::to_string(shardIndex) + "-of-" + std::to_string(shardCount) + ".db";
}

std::vector<Trial> shardTrials(const Experiment &ex, int shardIndex, int shardCount) {
  std::vector<Trial> out;
  for (const Trial &t : ex.trials)
    if ((ex.giveUp > 0 ? t.chain : t.unit) % shardCount == shardIndex)
      out.push_back(t);
  return out;
}

SweepSummary runSweep(const Experiment &ex, const std::string &experimentText, const SweepOptions &opts) {
  Sweep s(ex, opts);
  return s.run(experimentText);
}

} // namespace karc::bench
