#include "karc/bench/export.hpp"

#include "karc/io/error.hpp"
#include "karc/planner/free_flow.hpp"

#include <algorithm>
#include <sstream>

namespace karc::bench {

const CaseRow *Results::findCase(const std::string &name) const {
  for (const CaseRow &c : cases)
    if (c.name == name)
      return &c;
  return nullptr;
}

const PlannerRow *Results::findPlanner(const std::string &label) const {
  for (const PlannerRow &p : planners)
    if (p.label == label)
      return &p;
  return nullptr;
}

Results readResults(const std::string &path) {
  const Database db(path, Database::Mode::Read);
  Results r;
  r.path = path;
  if (db.meta("fingerprint").empty())
    inputError(path, 0, "", "not a karc results database (no experiment in it)");
  r.name = db.meta("name");
  r.experiment = db.meta("experiment");
  r.timeLimit = std::stod(db.meta("time_limit"));
  r.memoryLimit = std::stod(db.meta("memory_limit_mib"));
  r.expectedTrials = std::stoul(db.meta("trials"));
  r.runs = db.runs();
  r.cases = db.cases();
  r.planners = db.planners();
  r.trials = db.trials();

  // Free flow: the solo trials share the plan trial's key plus ".rROBOT".
  std::map<std::string, std::vector<const TrialRow *>> solo;
  for (const TrialRow &t : r.trials)
    if (t.kind == "free_flow")
      solo[t.key.substr(0, t.key.rfind('.'))].push_back(&t);
  for (const TrialRow &t : r.trials) {
    if (t.kind != "plan")
      continue;
    const CaseRow *c = r.findCase(t.caseName);
    FreeFlow f;
    if (c && c->robots == 1) {
      if (t.status == "solved")
        f = {t.cost, t.makespan};
    } else if (c) {
      const auto &v = solo[t.key];
      const bool all = static_cast<int>(v.size()) == c->robots &&
                       std::all_of(v.begin(), v.end(), [](const TrialRow *s) { return s->status == "solved"; });
      if (all) {
        // A robot alone: its trial's cost is its trajectory's duration.
        std::vector<double> durations;
        for (const TrialRow *s : v)
          durations.push_back(s->cost);
        const FreeFlowTotals totals = freeFlowTotals(durations);
        f = {totals.cost, totals.makespan};
      }
    }
    r.freeFlow[t.key] = f;
  }
  return r;
}

namespace {

std::string num(double v) { return std::isnan(v) ? "" : formatDouble(v); }

std::string csvField(const std::string &s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos)
    return s;
  std::string q = "\"";
  for (char c : s)
    q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// OMPL log values are whitespace-free tokens.
std::string token(std::string s) {
  std::replace_if(
      s.begin(), s.end(), [](unsigned char c) { return std::isspace(c); }, '_');
  return s.empty() ? "-" : s;
}

} // namespace

std::string toCsv(const std::vector<Results> &results) {
  std::ostringstream out;
  out << "experiment,key,kind,case,group,scenario,model,robots,planner_label,planner,options,seed,robot,status,"
         "runtime,wall_time,cpu_time,first_solution_time,cost,makespan,conflicts,peak_memory_mib,free_flow_cost,"
         "free_flow_makespan,straight_cost,straight_makespan,exit_code,signal,message\n";
  for (const Results &r : results)
    for (const TrialRow &t : r.trials) {
      const CaseRow *c = r.findCase(t.caseName);
      const PlannerRow *p = r.findPlanner(t.planner);
      const FreeFlow f = t.kind == "plan" ? r.freeFlow.at(t.key) : FreeFlow{};
      const bool plan = t.kind == "plan";
      out << csvField(r.name) << ',' << csvField(t.key) << ',' << t.kind << ',' << csvField(t.caseName) << ','
          << csvField(c ? c->group : "") << ',' << csvField(c ? c->scenario : "") << ',' << csvField(c ? c->model : "")
          << ',' << (plan ? (c ? c->robots : 0) : 1) << ',' << csvField(t.planner) << ','
          << csvField(p ? p->planner : "") << ',' << csvField(p ? p->options : "") << ',' << t.seed << ','
          << (t.robot >= 0 ? std::to_string(t.robot) : "") << ',' << t.status << ',' << num(t.runtime) << ','
          << num(t.wallTime) << ',' << num(t.cpuTime) << ',' << num(t.firstSolution) << ',' << num(t.cost) << ','
          << num(t.makespan) << ',' << num(t.conflicts) << ',' << num(t.peakMemory) << ',' << num(f.cost) << ','
          << num(f.makespan) << ',' << num(plan && c ? c->straightCost : kNone) << ','
          << num(plan && c ? c->straightMakespan : kNone) << ',' << t.exitCode << ',' << t.signal << ','
          << csvField(t.message) << '\n';
    }
  return out.str();
}

std::map<std::string, std::string> toOmplLogs(const Results &r) {
  std::map<std::string, std::string> logs;
  const RunRow first = r.runs.empty() ? RunRow{} : r.runs.front();
  for (const CaseRow &c : r.cases) {
    std::map<std::string, std::vector<const TrialRow *>> byPlanner;
    double total = 0;
    size_t runsPerPlanner = 0;
    for (const TrialRow &t : r.trials)
      if (t.kind == "plan" && t.caseName == c.name && t.status != "skipped") { // given-up trials never ran
        byPlanner[t.planner].push_back(&t);
        total += std::isnan(t.wallTime) ? 0.0 : t.wallTime;
      }
    if (byPlanner.empty())
      continue;
    for (const auto &[k, v] : byPlanner)
      runsPerPlanner = std::max(runsPerPlanner, v.size());
    std::ostringstream o;
    o << "karc version " << token(first.karcVersion) << "\n";
    o << "Experiment " << token(r.name + "." + c.name) << "\n";
    o << "3 experiment properties\n";
    o << "robots INTEGER=" << c.robots << "\n";
    o << "straight_line_cost REAL=" << num(c.straightCost) << "\n";
    o << "straight_line_makespan REAL=" << num(c.straightMakespan) << "\n";
    o << "Running on " << token(first.host) << "\n";
    o << "Starting at " << first.started << "\n";
    o << "<<<|\n" << c.origin << "\nmodel " << c.model << ", group " << c.group << "\n|>>>\n";
    o << "<<<|\n" << first.cpu << ", " << first.cores << " cores, " << num(first.memoryMiB) << " MiB\n|>>>\n";
    o << "0 is the random seed\n";
    o << num(r.timeLimit) << " seconds per run\n";
    o << num(r.memoryLimit) << " MB per run\n";
    o << runsPerPlanner << " runs per planner\n";
    o << num(total) << " seconds spent to collect the data\n";
    o << "1 enum type\nstatus";
    for (const std::string &s : kStatuses)
      o << "|" << s;
    o << "\n" << byPlanner.size() << " planners\n";
    for (const PlannerRow &p : r.planners) {
      auto it = byPlanner.find(p.label);
      if (it == byPlanner.end())
        continue;
      o << p.label << "\n2 common properties\n";
      o << "planner = " << token(p.planner) << "\noptions = " << token(p.options) << "\n";
      o << "14 properties for each run\n"
           "time REAL\nmemory REAL\nsolved BOOLEAN\ncorrect solution BOOLEAN\nstatus ENUM\nseed INTEGER\n"
           "time to first solution REAL\ncost REAL\nmakespan REAL\nconflicts INTEGER\nfree flow cost REAL\n"
           "free flow makespan REAL\nwall time REAL\ncpu time REAL\n";
      o << it->second.size() << " runs\n";
      for (const TrialRow *t : it->second) {
        const FreeFlow &f = r.freeFlow.at(t->key);
        const long status = std::find(kStatuses.begin(), kStatuses.end(), t->status) - kStatuses.begin();
        const bool solved = t->status == "solved";
        o << num(t->runtime) << "; " << num(t->peakMemory) << "; " << (solved ? 1 : 0) << "; "
          << (solved                   ? "1"
              : t->status == "invalid" ? "0"
                                       : "")
          << "; " << status << "; " << t->seed << "; " << num(t->firstSolution) << "; " << num(t->cost) << "; "
          << num(t->makespan) << "; " << num(t->conflicts) << "; " << num(f.cost) << "; " << num(f.makespan) << "; "
          << num(t->wallTime) << "; " << num(t->cpuTime) << "; \n";
      }
      o << ".\n";
    }
    logs[c.name + ".log"] = o.str();
  }
  return logs;
}

} // namespace karc::bench
