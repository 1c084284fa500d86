#include "karc/planner/improve/raise.hpp"

#include "karc/check/checker.hpp"
#include "karc/check/motion.hpp"
#include "karc/core/query.hpp"
#include "karc/engine/optimize/routes.hpp"
#include "karc/planner/improve/replan.hpp"
#include "karc/util/log.hpp"

#include <algorithm>
#include <string>

namespace karc {

namespace {

/// The plan alone must be at least this much shorter (s) for the robot to be worth raising.
constexpr double kMinGain = 1e-3;

/// No raise, and why (on -vv).
std::nullopt_t refused(int robot, const std::string &why) {
  if (logEnabled(LogLevel::Debug))
    logLine(LogLevel::Debug, "[improve] robot " + std::to_string(robot) + " not raised: " + why);
  return std::nullopt;
}

/// Robot i among `others` from its guide: as the rounds plan it (replanRobot), or where its
/// corridor holds no timed path, along a timed route through the whole workspace
/// (routes.hpp: it may back into a side corridor and wait there); nullopt and both reasons
/// in `why` when neither finds a plan.
std::optional<Trajectory> planAfter(const Instance &inst, int i, const GuidePath &guide,
                                    const std::vector<Motion> &others, double beta, const Deadline &deadline,
                                    std::string &why) {
  std::string near;
  if (std::optional<Trajectory> t = replanRobot(inst, i, guide, others, beta, deadline, &near))
    return t;
  RouteProblem rp;
  rp.env = &inst.env;
  rp.robots = {queryOf(inst, i)};
  rp.warm = {guide.states};
  rp.keepOuts = others;
  rp.beta = beta;
  rp.maxOrders = 1;
  rp.deadline = deadline;
  RouteResult route = planRoutes(rp);
  if (route.success)
    return std::move(route.trajs.front());
  why = near + "; timed route: " + route.status;
  return std::nullopt;
}

} // namespace

int makespanRobot(const Solution &sol) {
  int s = 0;
  for (size_t i = 1; i < sol.result.size(); ++i)
    if (sol.result[i].duration() > sol.result[static_cast<size_t>(s)].duration())
      s = static_cast<int>(i);
  return s;
}

std::optional<RaisedPlan> raisePriority(const Instance &inst, const Solution &sol, int robot,
                                        const std::vector<std::optional<GuidePath>> &guides, double beta,
                                        const Deadline &deadline) {
  const auto s = static_cast<size_t>(robot);
  const size_t n = inst.robots.size();
  if (!guides[s])
    return refused(robot, "no guide path");
  const std::optional<Trajectory> alone = replanRobot(inst, robot, *guides[s], {}, beta, deadline);
  if (!alone || alone->duration() > sol.result[s].duration() - kMinGain)
    return refused(robot, alone ? "its plan alone is not shorter" : "no plan alone");
  // In its way: every robot its plan alone would meet as the plan stands.
  const Motion aloneMotion = motionOf(inst.robots[s], *alone);
  std::vector<Motion> current;
  for (size_t j = 0; j < n; ++j)
    current.push_back(motionOf(inst.robots[j], sol.result[j]));
  std::vector<int> inWay;
  for (size_t j = 0; j < n; ++j)
    if (j != s && firstConflict(aloneMotion, current[j]))
      inWay.push_back(static_cast<int>(j));
  if (inWay.empty())
    return refused(robot, "nobody is in its way"); // planning it again among all is replan.hpp's work
  for (int j : inWay)
    if (!guides[static_cast<size_t>(j)])
      return refused(robot, "robot " + std::to_string(j) + " has no guide path");
  // A robot in the way that finds no plan after it, not even along a route, keeps its
  // trajectory and becomes one of its keep-outs, and the raise starts again over the rest:
  // the raised robot may still gain on them (on the cluttered cross 16, ending the raise at
  // the first such robot left the makespan robot where it was on 3 seeds of 10).
  while (!inWay.empty() && !deadline.expired()) {
    std::vector<Motion> keepOuts;
    for (size_t j = 0; j < n; ++j)
      if (j != s && std::find(inWay.begin(), inWay.end(), static_cast<int>(j)) == inWay.end())
        keepOuts.push_back(current[j]);
    // Planned among the others rather than kept alone: measured on the cluttered cross 16,
    // its plan alone kept as it is made the robots in its way slower (makespan 19.1 against 18.6).
    std::optional<Trajectory> first = replanRobot(inst, robot, *guides[s], keepOuts, beta, deadline);
    if (!first || first->duration() > sol.result[s].duration() - kMinGain)
      return refused(robot, first ? "not shorter among the others" : "no plan among the others");
    RaisedPlan out{sol, inWay};
    out.solution.result[s] = std::move(*first);
    std::optional<int> failed;
    for (int j : inWay) {
      std::string why;
      std::optional<Trajectory> t =
          planAfter(inst, j, *guides[static_cast<size_t>(j)], othersOf(inst, out.solution, j), beta, deadline, why);
      if (!t) {
        failed = j;
        if (logEnabled(LogLevel::Debug))
          logLine(LogLevel::Debug, "[improve] robot " + std::to_string(robot) + ": robot " + std::to_string(j) +
                                       " found no plan after it (" + why + "), kept in its way");
        break;
      }
      out.solution.result[static_cast<size_t>(j)] = std::move(*t);
    }
    if (!failed) {
      out.solution.updateCost();
      if (const CheckReport rep = checkSolution(inst, out.solution); !rep.valid())
        return refused(robot, "the checker refused the plan: " + describe(rep.violations.front()));
      return out;
    }
    inWay.erase(std::find(inWay.begin(), inWay.end(), *failed));
  }
  return refused(robot, inWay.empty() ? "no robot in its way found a plan after it" : "out of time");
}

} // namespace karc
