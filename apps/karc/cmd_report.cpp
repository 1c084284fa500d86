// karc report DB... -o report.html: the self-contained benchmark report (docs/bench.md).
// Exit 0 written, 2 bad input (missing or foreign database, unwritable output).
#include "commands.hpp"
#include "karc/bench/report.hpp"
#include "karc/io/error.hpp"

#include <iostream>
#include <memory>

namespace karc::cli {

void addReportCommand(CLI::App &app, Runner &run) {
  struct Opts {
    std::vector<std::string> inputs;
    std::string output;
  };
  auto o = std::make_shared<Opts>();
  auto *sub = app.add_subcommand("report", "Write the HTML report (SVG charts, tables) of benchmark databases");
  sub->add_option("databases", o->inputs, "results databases (karc bench)")->required();
  sub->add_option("-o,--output", o->output, "HTML file to write")->required();
  sub->callback([o, &run] {
    run = [o] {
      std::vector<bench::Results> res;
      size_t trials = 0;
      for (const std::string &d : o->inputs) {
        res.push_back(bench::readResults(d));
        trials += res.back().trials.size();
      }
      try {
        writeFileAtomic(o->output, bench::renderReport(res));
      } catch (const std::runtime_error &e) {
        throw InputError(e.what());
      }
      std::cout << "wrote " << o->output << " (" << res.size() << " experiment(s), " << trials << " trials)\n";
      return 0;
    };
  });
}

} // namespace karc::cli
