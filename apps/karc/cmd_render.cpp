// karc render INSTANCE [SOLUTION] -o FILE: draw an instance, and a solution with the
// checker's verdict marked on it. The output extension picks the renderer. Exit 2 on bad input.
#include "commands.hpp"
#include "karc/check/checker.hpp"
#include "karc/io/error.hpp"
#include "karc/io/instance.hpp"
#include "karc/io/solution.hpp"
#include "karc/render/html.hpp"
#include "karc/render/svg.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

namespace karc::cli {

void addRenderCommand(CLI::App &app, Runner &run) {
  struct Opts {
    std::string instance, solution, output;
  };
  auto o = std::make_shared<Opts>();
  auto *sub = app.add_subcommand("render", "Draw an instance and optionally a solution (SVG picture, or HTML viewer)");
  sub->add_option("instance", o->instance, "problem file (YAML)")->required();
  auto *solution = sub->add_option("solution", o->solution, "solution file (YAML)");
  sub->add_option("-o,--output", o->output, "FILE.svg (picture) or FILE.html (animated viewer)")->required();
  sub->callback([o, solution, &run] {
    run = [o, given = solution->count() > 0] {
      if (given && o->solution.empty())
        inputError("''", 0, "SOLUTION", "empty file name (give a solution file or leave it out)");
      std::string ext = std::filesystem::path(o->output).extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
      if (ext != ".svg" && ext != ".html")
        inputError(o->output, 0, "--output", "unknown output format '" + ext + "' (expected .svg or .html)");
      for (const std::string *in : {&o->instance, &o->solution})
        if (!in->empty() && sameFile(o->output, *in))
          inputError(o->output, 0, "--output", "is an input file (" + *in + "); choose another output file");
      checkWritable(o->output, "--output");
      const Instance inst = loadInstance(o->instance);
      std::optional<Solution> sol;
      std::optional<CheckReport> rep;
      if (!o->solution.empty()) {
        sol = loadSolution(o->solution, &inst);
        rep = checkSolution(inst, *sol);
      }
      std::string doc;
      if (ext == ".html") {
        if (!sol)
          inputError(o->output, 0, "--output", "the HTML viewer plays a solution: give INSTANCE and SOLUTION");
        doc = renderHtml(inst, *sol, *rep);
      } else
        doc = renderSvg(inst, sol ? &*sol : nullptr, rep ? &*rep : nullptr);
      try {
        writeFileAtomic(o->output, doc);
      } catch (const std::runtime_error &e) {
        throw InputError(e.what());
      }
      std::cout << "wrote " << o->output;
      if (rep)
        std::cout << " (" << (rep->valid() ? "valid" : "invalid") << ": " << rep->violations.size() << " violations)";
      std::cout << "\n";
      return 0;
    };
  });
}

} // namespace karc::cli
