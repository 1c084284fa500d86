// karc: multi-robot kinodynamic planning from the command line (docs/cli.md).
#include "commands.hpp"
#include "karc/io/error.hpp"

#include <iostream>
#include <new>
#include <utility>

int main(int argc, char **argv) {
  CLI::App app{"karc: multi-robot kinodynamic planning (K-ARC and baselines)"};
  app.require_subcommand(1);
  karc::cli::Runner run;
  karc::cli::addCheckCommand(app, run);
  karc::cli::addPlanCommand(app, run);
  karc::cli::addScenarioCommand(app, run);
  karc::cli::addRenderCommand(app, run);
  karc::cli::addBenchCommand(app, run);
  karc::cli::addReportCommand(app, run);
  // CLI11 would only say that a subcommand is required.
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const CLI::App *sub : std::as_const(app).get_subcommands(std::function<bool(const CLI::App *)>{})) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      known |= sub->get_name() == argv[1];
    }
    if (!known) {
      std::cerr << "error: unknown command '" << argv[1] << "' (commands: " << names << ")\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    return run ? run() : 2;
  } catch (const karc::InputError &e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc &) {
    // Its own exit code, so that `karc bench` records the trial as over its memory limit.
    std::cerr << "error: out of memory\n";
    return 4;
  } catch (const std::exception &e) {
    std::cerr << "error: " << e.what() << "\n";
    return 3;
  }
}
