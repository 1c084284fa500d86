// A misbehaving `karc plan` for the sweep tests, made only for them: when the runner under
// test executes this test binary with KARC_TEST_FAKE_PLAN set, it acts before main() on
// the planner name it is given: "sleep" never returns, "hog" allocates until the memory
// limit stops it (and exits as karc does then), "segv" crashes, "fail" gives up at once
// (exit 1), "odd" is K-ARC on odd seeds and fails on even ones; any real planner name
// runs the real karc binary with the same arguments.
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

std::vector<std::string> commandLine() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::vector<std::string> args;
  for (std::string a; std::getline(in, a, '\0');)
    args.push_back(a);
  return args;
}

[[maybe_unused]] const bool kFake = [] {
  if (!std::getenv("KARC_TEST_FAKE_PLAN"))
    return false;
  std::vector<std::string> args = commandLine();
  std::string planner;
  long seed = 0;
  for (size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == "--planner")
      planner = args[i + 1];
    else if (args[i] == "--seed")
      seed = std::strtol(args[i + 1].c_str(), nullptr, 10);
  if (planner == "fail" || (planner == "odd" && seed % 2 == 0)) {
    std::cerr << "no solution\n";
    std::_Exit(1);
  }
  if (planner == "odd")
    for (size_t i = 0; i + 1 < args.size(); ++i)
      if (args[i] == "--planner")
        args[i + 1] = "karc";
  if (planner == "sleep") {
    for (;;)
      ::pause();
  }
  if (planner == "hog") {
    std::vector<std::unique_ptr<char[]>> blocks;
    try {
      for (;;) {
        blocks.emplace_back(new char[64 << 20]);
        std::memset(blocks.back().get(), 1, 4096);
      }
    } catch (const std::bad_alloc &) {
      blocks.clear();
      std::cerr << "error: out of memory\n";
      std::_Exit(4);
    }
  }
  if (planner == "segv") {
    // The default action, not a sanitizer's handler (which would report and abort instead).
    std::signal(SIGSEGV, SIG_DFL);
    std::raise(SIGSEGV);
  }
  args[0] = KARC_BINARY;
  std::vector<char *> argv;
  for (std::string &a : args)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(KARC_BINARY, argv.data());
  std::_Exit(127);
}();

} // namespace
