// karc scenario NAME --robots N [--model M] -o FILE: write a benchmark scenario as a
// problem file; karc scenario --list prints the scenario names. Exit 2 on bad input.
#include "commands.hpp"
#include "karc/io/error.hpp"
#include "karc/scenario/scenarios.hpp"

#include <iostream>
#include <memory>

namespace karc::cli {

void addScenarioCommand(CLI::App &app, Runner &run) {
  struct Opts {
    std::string name, model, output;
    int robots = 0;
    bool list = false;
  };
  auto o = std::make_shared<Opts>();
  auto *sub = app.add_subcommand("scenario", "Write one of the benchmark scenarios as a problem file");
  std::string names;
  for (const auto &n : scenarioNames())
    names += (names.empty() ? "" : ", ") + n;
  sub->add_option("name", o->name, "scenario: " + names);
  auto *robots = sub->add_option("-n,--robots", o->robots, "number of robots");
  sub->add_option("-m,--model", o->model, "robot model (default: the scenario's)");
  sub->add_option("-o,--output", o->output, "problem file to write (YAML)");
  sub->add_flag("--list", o->list, "print the scenario names and exit");
  sub->callback([o, robots, &run] {
    run = [o, counted = robots->count() > 0] {
      if (o->list) {
        for (const auto &n : scenarioNames())
          std::cout << n << "\n";
        return 0;
      }
      if (o->name.empty())
        inputError("scenario", 0, "", "missing scenario name (see karc scenario --list)");
      if (o->output.empty())
        inputError("scenario", 0, "--output", "missing output file (-o FILE)");
      if (!counted)
        inputError("scenario " + o->name, 0, "--robots", "missing robot count (--robots N)");
      checkWritable(o->output, "--output");
      const Instance inst = makeScenario(o->name, o->robots, o->model);
      try {
        writeFileAtomic(o->output, instanceToYaml(inst));
      } catch (const std::runtime_error &e) {
        throw InputError(e.what());
      }
      std::cout << inst.name << ": " << inst.robots.size() << " robots, " << inst.env.obstacles.size()
                << " obstacles -> " << o->output << "\n";
      return 0;
    };
  });
}

} // namespace karc::cli
