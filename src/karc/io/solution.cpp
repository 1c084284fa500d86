#include "karc/io/solution.hpp"

#include "karc/io/yaml_util.hpp"

#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace karc {

Solution parseSolution(const std::string &text, const std::string &source, const Instance *inst) {
  const yaml::Ctx c{source};
  const YAML::Node root = yaml::parse(text, source);
  if (root.IsNull())
    c.fail(root, "document", "empty file (expected a map with key result)");
  if (!root.IsMap())
    c.fail(root, "document", "expected a map with key result");
  Solution sol;
  try {
    if (root["planner"])
      sol.planner = c.string(root["planner"], "planner");
    if (root["solved"])
      sol.solved = c.boolean(root["solved"], "solved");
    const YAML::Node res = c.require(root, "result", "result");
    if (!res.IsSequence())
      c.fail(res, "result", "expected a list with one entry per robot");
    if (res.size() > kMaxRobots)
      c.fail(res, "result",
             std::to_string(res.size()) + " entries, at most " + std::to_string(kMaxRobots) + " are accepted");
    size_t totalStates = 0;
    if (inst && res.size() != inst->robots.size())
      c.fail(res, "result",
             "has " + std::to_string(res.size()) + " entries but the instance has " +
                 std::to_string(inst->robots.size()) + " robots");
    for (size_t i = 0; i < res.size(); ++i) {
      const std::string f = "result[" + std::to_string(i) + "]";
      const YAML::Node r = res[i];
      Trajectory t;
      const YAML::Node sn = c.require(r, "states", f + ".states");
      if (!sn.IsSequence() || sn.size() == 0)
        c.fail(sn, f + ".states", "expected a non-empty list of states");
      totalStates += sn.size();
      if (totalStates > kMaxSolutionStates)
        c.fail(sn, f + ".states",
               "more than " + std::to_string(kMaxSolutionStates) + " states in all trajectories together");
      const Model *m = inst ? inst->robots[i].model.get() : nullptr;
      for (size_t k = 0; k < sn.size(); ++k) {
        const std::string fk = f + ".states[" + std::to_string(k) + "]";
        t.states.push_back(c.vector(sn[k], fk));
        if (m && t.states.back().size() != m->stateDim())
          c.fail(sn[k], fk, "expected " + std::to_string(m->stateDim()) + " numbers");
      }
      const YAML::Node an = r["actions"];
      if (an && !an.IsNull()) {
        if (!an.IsSequence())
          c.fail(an, f + ".actions", "expected a list of controls");
        for (size_t k = 0; k < an.size(); ++k) {
          const std::string fk = f + ".actions[" + std::to_string(k) + "]";
          t.actions.push_back(c.vector(an[k], fk));
          if (m && t.actions.back().size() != m->controlDim())
            c.fail(an[k], fk, "expected " + std::to_string(m->controlDim()) + " numbers");
        }
      }
      if (t.actions.size() + 1 != t.states.size())
        c.fail(an ? an : r, f + ".actions",
               "expected " + std::to_string(t.states.size() - 1) + " controls for " + std::to_string(t.states.size()) +
                   " states, got " + std::to_string(t.actions.size()));
      if (const YAML::Node dn = r["durations"]; dn && !dn.IsNull()) {
        const Vec d = c.vector(dn, f + ".durations");
        if (static_cast<size_t>(d.size()) != t.actions.size())
          c.fail(dn, f + ".durations",
                 "expected " + std::to_string(t.actions.size()) + " durations, got " + std::to_string(d.size()));
        t.durations.assign(d.data(), d.data() + d.size());
      } else {
        t.durations.assign(t.actions.size(), kMaxStepDuration);
      }
      sol.result.push_back(std::move(t));
    }
  } catch (const YAML::Exception &e) {
    inputError(source, e.mark.line + 1, "", e.msg);
  }
  sol.updateCost();
  return sol;
}

Solution loadSolution(const std::string &path, const Instance *inst) {
  return parseSolution(yaml::readFile(path), path, inst);
}

std::string solutionToYaml(const Solution &sol) {
  std::ostringstream s;
  s << "planner: " << yaml::quote(sol.planner.empty() ? "unknown" : sol.planner) << "\n";
  s << "solved: " << (sol.solved ? "true" : "false") << "\n";
  s << "cost: " << formatDouble(sol.cost) << "\nmakespan: " << formatDouble(sol.makespan) << "\nresult:\n";
  for (const auto &t : sol.result) {
    s << "  - states:\n";
    for (const auto &x : t.states)
      s << "      - " << yaml::flow(x) << "\n";
    s << "    actions:" << (t.actions.empty() ? " []" : "") << "\n";
    for (const auto &u : t.actions)
      s << "      - " << yaml::flow(u) << "\n";
    s << "    durations: [";
    for (size_t k = 0; k < t.durations.size(); ++k)
      s << (k ? ", " : "") << formatDouble(t.durations[k]);
    s << "]\n";
  }
  return s.str();
}

void saveSolution(const Solution &sol, const std::string &path) { writeFileAtomic(path, solutionToYaml(sol)); }

SolutionSave saveSolutionOrRescue(const Solution &sol, const std::string &path) {
  SolutionSave out;
  try {
    saveSolution(sol, path);
    out.saved = true;
    return out;
  } catch (const std::runtime_error &e) {
    out.error = e.what();
  }
  try {
    const std::filesystem::path rescue =
        std::filesystem::temp_directory_path() / ("karc-solution-" + std::to_string(::getpid()) + ".yaml");
    saveSolution(sol, rescue.string());
    out.rescue = rescue.string();
  } catch (const std::exception &) {
    out.rescue.clear();
  }
  return out;
}

} // namespace karc
