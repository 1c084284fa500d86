#include "karc/util/log.hpp"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace karc {

namespace {
std::atomic<LogLevel> g_level{LogLevel::Warn};
std::mutex g_mutex;
} // namespace

void setLogLevel(LogLevel level) { g_level.store(level); }
LogLevel logLevel() { return g_level.load(); }

void logLine(LogLevel level, const std::string &line) {
  if (!logEnabled(level))
    return;
  const std::lock_guard lock(g_mutex);
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fputc('\n', stderr);
  std::fflush(stderr);
}

} // namespace karc
