#include "karc/bench/machine.hpp"

#include "karc/git_revision.hpp"

#include <ctime>
#include <fstream>
#include <limits>
#include <sys/utsname.h>
#include <thread>
#include <unistd.h>

namespace karc::bench {

namespace {
/// The value of the first "key ... : value" line of a /proc file.
std::string procField(const char *file, const std::string &key) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) {
      const size_t colon = line.find(':');
      if (colon == std::string::npos)
        continue;
      const size_t a = line.find_first_not_of(" \t", colon + 1);
      return a == std::string::npos ? "" : line.substr(a);
    }
  return "";
}
} // namespace

Machine describeMachine() {
  Machine m;
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) == 0)
    m.host = host;
  m.cpu = procField("/proc/cpuinfo", "model name");
  m.cores = static_cast<int>(std::thread::hardware_concurrency());
  const std::string mem = procField("/proc/meminfo", "MemTotal"); // "24576000 kB"
  if (!mem.empty())
    m.memoryMiB = std::stod(mem) / 1024.0;
  utsname u{};
  if (::uname(&u) == 0)
    m.os = std::string(u.sysname) + " " + u.release + " " + u.machine;
  return m;
}

double loadAverage() {
  std::ifstream in("/proc/loadavg");
  double l = 0;
  return in >> l ? l : std::numeric_limits<double>::quiet_NaN();
}

std::string karcRevision() { return KARC_GIT_REVISION; }

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

} // namespace karc::bench
