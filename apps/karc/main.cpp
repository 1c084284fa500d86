// karc: multi-robot kinodynamic planning from the command line (docs/cli.md).
#include "commands.hpp"
#include "karc/io/error.hpp"

#include <iostream>
#include <new>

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
