// What a benchmark records about where it ran: host, CPU model, cores, memory, OS and
// the karc revision (git describe of the source tree it was built from).
#pragma once

#include <string>

namespace karc::bench {

struct Machine {
  std::string host, cpu, os;
  int cores = 0;
  double memoryMiB = 0.0;
};

Machine describeMachine();
/// The 1-minute load average (NaN where unknown): a benchmark on a busy machine says so.
double loadAverage();
/// `git describe --always --dirty` at build time, "unknown" outside a git checkout.
std::string karcRevision();
/// The current time as 2026-12-16T08:30:00Z.
std::string utcNow();

} // namespace karc::bench
