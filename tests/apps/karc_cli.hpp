// Running the real `karc` executable from a test: exit code, stdout, stderr, wall time.
#pragma once

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace karc::test {

struct KarcRun {
  int rc = -1; ///< exit code, -1 when killed by a signal
  std::string out, err;
  double seconds = 0.0;
};

inline std::string slurp(const std::filesystem::path &p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Run `karc ARGS` (ARGS already shell-quoted); stdout and stderr pass through files in `dir`.
inline KarcRun runKarc(const std::filesystem::path &dir, const std::string &args) {
  const std::filesystem::path out = dir / "stdout", err = dir / "stderr";
  const std::string cmd =
      std::string("'") + KARC_BINARY + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  KarcRun r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

} // namespace karc::test
