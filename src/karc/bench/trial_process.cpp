// One trial of a sweep as a child process (trial_process.hpp).
#include "karc/bench/trial_process.hpp"

#include "karc/bench/report_text.hpp"
#include "karc/check/checker.hpp"
#include "karc/io/error.hpp"
#include "karc/io/solution.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace karc::bench {

namespace fs = std::filesystem;

std::string readText(const fs::path &p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

pid_t spawnTrial(std::vector<std::string> args, const std::string &logPath, double memoryLimitMiB) {
  std::vector<char *> argv;
  for (std::string &a : args)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  const rlim_t bytes = static_cast<rlim_t>(memoryLimitMiB * 1024.0 * 1024.0);
  const pid_t pid = ::fork();
  if (pid < 0)
    throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // The child: its own process group (killed as a whole), gone with the harness,
    // output to the trial's log, the memory limit, no core files.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    const int fd = ::open(logPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = ::open("/dev/null", O_RDONLY);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    if (null >= 0)
      ::dup2(null, 0);
    const rlimit mem{bytes, bytes}, core{0, 0};
    if (kTrialMemoryLimited)
      ::setrlimit(RLIMIT_AS, &mem);
    ::setrlimit(RLIMIT_CORE, &core);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  return pid;
}

namespace {

/// The last non-empty line of a log, for messages.
std::string lastLine(const std::string &log) {
  size_t end = log.find_last_not_of("\n\r ");
  if (end == std::string::npos)
    return "";
  const size_t start = log.rfind('\n', end);
  std::string s =
      log.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1) + 1);
  return s.size() > 300 ? s.substr(0, 300) + "..." : s;
}

/// The planner said solved: check its answer again, here, with the exact checker.
void recheck(const Instance &inst, const fs::path &solution, const nlohmann::json &stats, TrialRow &row,
             std::ostream *err, bool progressBar) {
  try {
    const Solution sol = loadSolution(solution.string(), &inst);
    const CheckReport rep = checkSolution(inst, sol);
    row.cost = rep.cost;
    row.makespan = rep.makespan;
    if (rep.valid()) {
      row.status = "solved";
      row.firstSolution =
          stats.is_object() && stats.contains("first_solution_time") && stats["first_solution_time"].is_number()
              ? stats["first_solution_time"].get<double>()
              : row.runtime;
      return;
    }
    row.status = "invalid";
    row.message = std::to_string(rep.violations.size()) + " violations, first: " + describe(rep.violations.front());
  } catch (const InputError &e) {
    row.status = "invalid";
    row.message = std::string("unreadable solution: ") + e.what();
  }
  row.cost = row.makespan = kNone;
  if (err)
    *err << (progressBar ? "\r\033[K" : "") << "INVALID ANSWER: " << row.key << ": " << row.message
         << " (the planner reported it solved; kept in " << solution.string() << ")" << std::endl;
}

} // namespace

TrialRow finishedTrial(TrialRow row, const fs::path &dir, const TrialExit &exit, const Experiment &ex,
                       const Instance &inst, std::ostream *err, bool progressBar) {
  const int st = exit.status;
  const rusage &ru = exit.usage;
  row.wallTime = exit.wallTime;
  row.peakMemory = static_cast<double>(ru.ru_maxrss) / 1024.0;
  row.cpuTime = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  const std::string log = readText(dir / "log.txt");
  nlohmann::json stats;
  std::error_code ec;
  if (fs::is_regular_file(dir / "stats.json", ec)) {
    try {
      stats = nlohmann::json::parse(readText(dir / "stats.json"));
      row.stats = stats.dump();
    } catch (const nlohmann::json::exception &) {
    }
  }
  auto number = [&](const char *k) {
    return stats.is_object() && stats.contains(k) && stats[k].is_number() ? stats[k].get<double>() : kNone;
  };
  row.runtime = std::isnan(number("runtime")) ? row.wallTime : number("runtime");
  row.conflicts = std::isnan(number("conflicts")) ? number("conflicts_found") : number("conflicts");
  const bool outOfMemory = log.find("out of memory") != std::string::npos || log.find("bad_alloc") != std::string::npos;

  if (exit.killed) {
    row.status = "timeout";
    row.message = "killed " + report::fix(ex.grace, 1) + " s after the time limit";
  } else if (WIFSIGNALED(st)) {
    row.signal = WTERMSIG(st);
    row.status = outOfMemory ? "memory" : "crash";
    row.message = std::string("signal ") + std::to_string(row.signal) + " (" + strsignal(row.signal) + ")";
    if (!lastLine(log).empty())
      row.message += ": " + lastLine(log);
  } else {
    row.exitCode = WEXITSTATUS(st);
    if (row.exitCode == 0)
      recheck(inst, dir / "solution.yaml", stats, row, err, progressBar);
    else if (row.exitCode == 1) {
      const double slack = std::min(1.0, 0.1 * ex.timeLimit);
      row.status = row.runtime >= ex.timeLimit - slack ? "timeout" : "unsolved";
      if (stats.is_object() && stats.contains("failure") && stats["failure"].is_string())
        row.message = stats["failure"].get<std::string>();
    } else {
      row.status = row.exitCode == 4 || outOfMemory ? "memory" : "crash";
      row.message = "exit " + std::to_string(row.exitCode) + ": " + lastLine(log);
    }
  }
  if (row.status != "solved")
    row.firstSolution = kNone;
  return row;
}

} // namespace karc::bench
