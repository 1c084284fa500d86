// The library's one logger: levelled lines on stderr, so that stdout stays clean for a
// program's output (as OMPL's console messages). Planners and engines log progress at Info
// and details at Debug; `karc plan --verbose` enables Info, `-vv` Debug.
#pragma once

#include <string>

namespace karc {

enum class LogLevel { Error, Warn, Info, Debug };

/// Lines above `level` are dropped; the default is Warn. Global, thread-safe.
void setLogLevel(LogLevel level);
LogLevel logLevel();
inline bool logEnabled(LogLevel level) { return level <= logLevel(); }

/// One whole line on stderr (lines of several threads do not interleave) when `level`
/// is enabled.
void logLine(LogLevel level, const std::string &line);

} // namespace karc
