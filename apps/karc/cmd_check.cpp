// karc check INSTANCE SOLUTION: exit 0 valid, 1 invalid (violations listed), 2 unreadable.
#include "commands.hpp"
#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"
#include "karc/io/solution.hpp"

#include <iostream>
#include <memory>

namespace karc::cli {

void addCheckCommand(CLI::App &app, Runner &run) {
  struct Opts {
    std::string instance, solution;
    bool quiet = false;
  };
  auto o = std::make_shared<Opts>();
  auto *sub = app.add_subcommand("check", "Check a solution against its instance with the exact checker");
  sub->add_option("instance", o->instance, "problem file (YAML)")->required();
  sub->add_option("solution", o->solution, "solution file (YAML)")->required();
  sub->add_flag("-q,--quiet", o->quiet, "print only the verdict line");
  sub->callback([o, &run] {
    run = [o] {
      const Instance inst = loadInstance(o->instance);
      const Solution sol = loadSolution(o->solution, &inst);
      const CheckReport rep = checkSolution(inst, sol);
      if (!o->quiet)
        for (const auto &v : rep.violations)
          std::cout << describe(v) << "\n";
      std::cout << (rep.valid() ? "valid" : "invalid") << ": " << rep.violations.size() << " violations, cost "
                << rep.cost << ", makespan " << rep.makespan << "\n";
      return rep.valid() ? 0 : 1;
    };
  });
}

} // namespace karc::cli
