// The Python module `karc` (docs/python.md): problems loaded from files, built from Python
// data or generated (the paper's scenarios), every planner of the library with the GIL
// released and Ctrl-C cancelling the run, the checker and the two renderers. Bad input raises
// karc.InputError with the command line's one-line message.
#include "convert.hpp"
#include "plan.hpp"

#include "karc/karc.hpp"
#include "karc/render/html.hpp"
#include "karc/render/svg.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <filesystem>
#include <optional>

namespace py = pybind11;

namespace karc {
namespace {

using python::PySolution;

void render(const Instance &inst, const PySolution *sol, const std::string &path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".svg" && ext != ".html")
    inputError(path, 0, "path", "unknown output format '" + ext + "' (expected .svg or .html)");
  std::optional<CheckReport> report;
  if (sol)
    report = checkSolution(inst, sol->solution);
  std::string doc;
  if (ext == ".html") {
    if (!sol)
      inputError(path, 0, "path", "the HTML viewer plays a solution: give one");
    doc = renderHtml(inst, sol->solution, *report);
  } else
    doc = renderSvg(inst, sol ? &sol->solution : nullptr, report ? &*report : nullptr);
  checkWritable(path, "path");
  writeFileAtomic(path, doc);
}

std::string joined(const std::vector<std::string> &names) {
  std::string out;
  for (const auto &n : names)
    out += (out.empty() ? "" : ", ") + n;
  return out;
}

} // namespace
} // namespace karc

PYBIND11_MODULE(karc, m) {
  using namespace karc;
  using namespace karc::python;
  using namespace pybind11::literals;
  m.doc() =
      "karc: multi-robot kinodynamic planning (K-ARC, K-CBS, CB-MPC and naive baselines).\n\n"
      "  inst = karc.scenario(\"open-cross\", robots=8)        # or karc.load_instance(path), karc.Instance(...)\n"
      "  sol = karc.plan(inst, planner=\"karc\", time_limit=60, seed=1)\n"
      "  report = karc.check(inst, sol)                       # report.valid, report.violations\n"
      "  karc.render(inst, sol, \"plan.html\")\n\n"
      "Bad input raises karc.InputError with the command line's one-line message; Ctrl-C\n"
      "during karc.plan stops the planner and raises KeyboardInterrupt. docs/python.md.";

  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  py::class_<Instance>(m, "Instance",
                       "A planning problem: a workspace box with obstacles and robots with their models, "
                       "starts and goals (docs/formats.md).")
      .def(py::init(&makeInstance), "min"_a, "max"_a, "robots"_a, "obstacles"_a = py::list(), "goal_tolerance"_a = 0.2,
           "name"_a = "instance",
           "Instance(min, max, robots, obstacles=[], goal_tolerance=0.2, name='instance')\n\n"
           "Builds a problem from Python data with the keys of the problem file format:\n"
           "  min, max    the workspace box, 2 or 3 numbers each (list, tuple or numpy array)\n"
           "  robots      a list of dicts {'type': model name, 'start': state, 'goal': state}\n"
           "              and optionally 'radius' (a disc footprint); karc.model_names()\n"
           "  obstacles   a list of dicts {'type': 'box' or 'sphere', 'center': [...], 'size': [...]}\n"
           "The problem is checked as a file would be; karc.InputError names the field.")
      .def_readonly("name", &Instance::name)
      .def_readonly("goal_tolerance", &Instance::goalTolerance)
      .def_property_readonly(
          "robots",
          [](const Instance &inst) {
            py::list out;
            for (const auto &r : inst.robots)
              out.append(py::dict("type"_a = r.type, "start"_a = vectorOf(r.start, r.start.size()),
                                  "goal"_a = vectorOf(r.goal, r.goal.size()), "radius"_a = r.radius));
            return out;
          },
          "The robots: a list of dicts with type, start and goal (numpy arrays) and radius.")
      .def_property_readonly(
          "min", [](const Instance &inst) { return vectorOf(inst.env.min, inst.env.dim); },
          "Lower corner of the workspace (numpy array of 2 or 3 numbers).")
      .def_property_readonly(
          "max", [](const Instance &inst) { return vectorOf(inst.env.max, inst.env.dim); },
          "Upper corner of the workspace.")
      .def("to_yaml", &instanceToYaml, "The problem in the problem file format (what load_instance reads).")
      .def(
          "save", [](const Instance &inst, const std::string &path) { writeFileAtomic(path, instanceToYaml(inst)); },
          "path"_a, "Write the problem file (whole or not at all).")
      .def(
          "__len__", [](const Instance &inst) { return inst.robots.size(); }, "The number of robots.")
      .def("__repr__", [](const Instance &inst) {
        return "<karc.Instance '" + inst.name + "': " + std::to_string(inst.robots.size()) + " robots, " +
               std::to_string(inst.env.obstacles.size()) + " obstacles, " + std::to_string(inst.env.dim) + "D>";
      });

  py::class_<Trajectory>(m, "Trajectory",
                         "One robot's motion: states[k+1] = states[k] + f(states[k], actions[k]) * durations[k].")
      .def(py::init([](const py::array_t<double, py::array::c_style | py::array::forcecast> &states,
                       const py::array_t<double, py::array::c_style | py::array::forcecast> &actions,
                       const std::vector<double> &durations) {
             Trajectory t;
             t.states = rowsOf(states, "states");
             t.actions = rowsOf(actions, "actions");
             t.durations = durations;
             return t;
           }),
           "states"_a, "actions"_a, "durations"_a,
           "Trajectory(states, actions, durations): T+1 states and T actions (2-D arrays, one row each), "
           "T durations in seconds.")
      .def_property_readonly(
          "states",
          [](const Trajectory &t) { return matrixOf(t.states, t.states.empty() ? 0 : t.states.front().size()); },
          "numpy array (T+1, state dimension)")
      .def_property_readonly(
          "actions",
          [](const Trajectory &t) { return matrixOf(t.actions, t.actions.empty() ? 0 : t.actions.front().size()); },
          "numpy array (T, control dimension)")
      .def_property_readonly(
          "durations", [](const Trajectory &t) { return py::array_t<double>(t.durations.size(), t.durations.data()); },
          "numpy array (T,): seconds each action is held")
      .def_property_readonly("duration", &Trajectory::duration, "Seconds from start to end.");

  py::class_<PySolution>(m, "Solution",
                         "A multi-robot solution: one trajectory per robot, with the planner's verdict and stats.")
      .def(py::init([](std::vector<Trajectory> trajectories) {
             PySolution s;
             s.solution.result = std::move(trajectories);
             s.solution.updateCost();
             return s;
           }),
           "trajectories"_a, "Solution(trajectories): your own trajectories, one per robot, to check or render.")
      .def_property_readonly(
          "solved", [](const PySolution &s) { return s.solution.solved; },
          "True when the planner found trajectories and the checker accepted them.")
      .def_property_readonly(
          "planner", [](const PySolution &s) { return s.solution.planner; }, "The planner's name.")
      .def_property_readonly(
          "cost", [](const PySolution &s) { return s.solution.cost; }, "Sum of the trajectories' durations (s).")
      .def_property_readonly(
          "makespan", [](const PySolution &s) { return s.solution.makespan; }, "Longest trajectory duration (s).")
      .def_property_readonly(
          "trajectories", [](const PySolution &s) { return s.solution.result; },
          "One karc.Trajectory per robot (empty when not solved).")
      .def_property_readonly(
          "stats", [](const PySolution &s) { return toPython(s.stats); },
          "The planner's statistics as a dict (what `karc plan --stats` writes).")
      .def(
          "to_yaml", [](const PySolution &s) { return solutionToYaml(s.solution); },
          "The solution in the solution file format (what load_solution reads).")
      .def(
          "save", [](const PySolution &s, const std::string &path) { saveSolution(s.solution, path); }, "path"_a,
          "Write the solution file (whole or not at all).")
      .def("__repr__", [](const PySolution &s) {
        return "<karc.Solution " + s.solution.planner + ": " + (s.solution.solved ? "solved" : "not solved") +
               ", cost " + formatDouble(s.solution.cost) + ", makespan " + formatDouble(s.solution.makespan) + ">";
      });

  py::class_<Violation>(m, "Violation", "One thing the checker found wrong with a solution.")
      .def_property_readonly(
          "kind", [](const Violation &v) { return std::string(kindName(v.kind)); },
          "start, goal, length, duration, dynamics, control, state, workspace, obstacle or collision")
      .def_property_readonly(
          "robots",
          [](const Violation &v) {
            std::vector<int> out;
            if (v.robot >= 0)
              out.push_back(v.robot);
            if (v.kind == ViolationKind::Collision && v.other >= 0)
              out.push_back(v.other);
            return out;
          },
          "The robots involved: one, or the two of a collision.")
      .def_property_readonly(
          "obstacle",
          [](const Violation &v) -> std::optional<int> {
            if (v.kind == ViolationKind::Obstacle && v.other >= 0)
              return v.other;
            return std::nullopt;
          },
          "For an obstacle violation, the obstacle's index; otherwise None.")
      .def_readonly("step", &Violation::step, "The step (or state) index it happens at, -1 when none.")
      .def_readonly("time", &Violation::time, "Seconds from the start.")
      .def_readonly("message", &Violation::message)
      .def("__str__", &describe)
      .def("__repr__", [](const Violation &v) { return "<karc.Violation " + describe(v) + ">"; });

  py::class_<CheckReport>(m, "CheckResult", "The checker's verdict on a solution.")
      .def_property_readonly("valid", &CheckReport::valid, "True when there is no violation.")
      .def_readonly("violations", &CheckReport::violations, "A list of karc.Violation.")
      .def_readonly("cost", &CheckReport::cost)
      .def_readonly("makespan", &CheckReport::makespan)
      .def("__bool__", &CheckReport::valid)
      .def("__repr__", [](const CheckReport &r) {
        return std::string("<karc.CheckResult ") + (r.valid() ? "valid" : "invalid") + ", " +
               std::to_string(r.violations.size()) + " violations>";
      });

  py::class_<PlanProgress>(m, "Progress", "A planner's report of where its run stands (karc.plan's progress).")
      .def_readonly("phase", &PlanProgress::phase, "The planner's phase (docs/library.md lists them).")
      .def_readonly("elapsed", &PlanProgress::elapsed, "Seconds since the run began.")
      .def_readonly("fraction", &PlanProgress::fraction,
                    "Share of the run's work done, from 0 to 1; -1 when the planner cannot tell.")
      .def_readonly("message", &PlanProgress::message, "One line, as `karc plan --verbose` prints it.")
      .def("__repr__", [](const PlanProgress &p) {
        return "<karc.Progress " + p.phase + " " + formatDouble(p.elapsed) + " s: " + p.message + ">";
      });

  m.def("load_instance", &loadInstance, "path"_a,
        "load_instance(path) -> Instance\n\nReads a problem file (db-CBS / dynobench YAML, docs/formats.md).");
  m.def(
      "load_solution",
      [](const std::string &path, const Instance *inst) {
        return PySolution{loadSolution(path, inst), {}};
      },
      "path"_a, "instance"_a = nullptr,
      "load_solution(path, instance=None) -> Solution\n\nReads a solution file; with the instance, also checks it "
      "has one trajectory per robot of the right dimensions.");
  m.def(
      "scenario",
      [](const std::string &name, int robots, const std::string &model) { return makeScenario(name, robots, model); },
      "name"_a, "robots"_a = 8, "model"_a = "",
      ("scenario(name, robots=8, model='') -> Instance\n\nOne of the paper's benchmark scenarios "
       "(docs/scenarios.md): " +
       joined(scenarioNames()) + "; model '' is the scenario's own.")
          .c_str());
  m.def("plan", &plan, "instance"_a, "planner"_a = "karc", "time_limit"_a = 60.0, "seed"_a = 1, "threads"_a = 0,
        "segments"_a = 0, "kcbs_low_level"_a = "sipp", "merge_bound"_a = 0, "focal"_a = 1.0,
        "effort_weight"_a = kDefaultEffortWeight, "improve"_a = kDefaultImproveRounds, "shorten_rrt"_a = true,
        "replan_slowest"_a = true, "guides"_a = "independent", "segment_by"_a = "count", "progress"_a = py::none(),
        ("plan(instance, planner='karc', time_limit=60, seed=1, threads=0, segments=0, kcbs_low_level='sipp', "
         "merge_bound=0, focal=1.0, effort_weight=1.0, improve=8, shorten_rrt=True, replan_slowest=True, "
         "guides='independent', segment_by='count', progress=None) -> Solution\n\n"
         "Plans every robot of the instance, as `karc plan` does (docs/karc.md, docs/planners.md):\n"
         "  planner         " +
         joined(plannerNames()) +
         "\n"
         "  time_limit      wall-clock seconds (0.001 to 1e7)\n"
         "  seed            same seed, same answer, whatever the thread count\n"
         "  threads         worker threads, 0: all cores\n"
         "  segments        K-ARC's m, 0: its default\n"
         "  kcbs_low_level  K-CBS: 'sipp' or 'rrt'; merge_bound, focal: K-CBS and CB-MPC\n"
         "  effort_weight   optimiser effort weight beta (0 to 100): 0 plans for time alone\n"
         "  improve         rounds of anytime improvement after the first solution (0 to 100)\n"
         "  shorten_rrt     K-ARC: re-optimise RRT-level subproblem answers before splicing\n"
         "  replan_slowest  K-ARC: plan the slowest robots of the assembled plan again\n"
         "  guides          K-ARC: 'independent' or 'coordinated' guide paths (--guides)\n"
         "  segment_by      K-ARC: 'count' or 'time' segments (--segment-by)\n"
         "  progress        None, or a function called with a karc.Progress at the planner's\n"
         "                  milestones, on this thread; an exception it raises stops the run\n"
         "The GIL is released while planning; Ctrl-C stops the planner and raises\n"
         "KeyboardInterrupt. The result's solved is True only when the checker accepted the\n"
         "trajectories; stats is the planner's statistics dict.")
            .c_str());
  m.def(
      "check", [](const Instance &inst, const PySolution &sol) { return checkSolution(inst, sol.solution); },
      "instance"_a, "solution"_a,
      "check(instance, solution) -> CheckResult\n\nThe exact checker (docs/formats.md): .valid and .violations, "
      "each with kind, robots, time and message.");
  m.def("render", &render, "instance"_a, "solution"_a, "path"_a,
        "render(instance, solution, path)\n\nWrites path.svg (a picture; solution may be None) or path.html (the "
        "animated viewer, docs/viewer.md), with the checker's verdict marked.");
  m.def("planner_names", &plannerNames, "The planners karc.plan accepts.");
  m.def("scenario_names", &scenarioNames, "The scenarios karc.scenario builds.");
  m.def("model_names", &modelNames, "The robot models a problem may name.");
}
