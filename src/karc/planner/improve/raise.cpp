#include "karc/planner/improve/raise.hpp"

#include "karc/check/checker.hpp"
#include "karc/check/motion.hpp"
#include "karc/planner/improve/replan.hpp"

#include <algorithm>

namespace karc {

namespace {

/// The plan alone must be at least this much shorter (s) for the robot to be worth raising.
constexpr double kMinGain = 1e-3;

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
    return std::nullopt;
  const std::optional<Trajectory> alone = replanRobot(inst, robot, *guides[s], {}, beta, deadline);
  if (!alone || alone->duration() > sol.result[s].duration() - kMinGain)
    return std::nullopt;
  // In its way: every robot its plan alone would meet as the plan stands.
  const Motion aloneMotion = motionOf(inst.robots[s], *alone);
  RaisedPlan out{sol, {}};
  std::vector<Motion> keepOuts;
  for (size_t j = 0; j < n; ++j) {
    if (j == s)
      continue;
    const Motion m = motionOf(inst.robots[j], sol.result[j]);
    if (firstConflict(aloneMotion, m))
      out.replannedAfter.push_back(static_cast<int>(j));
    else
      keepOuts.push_back(m);
  }
  if (out.replannedAfter.empty())
    return std::nullopt; // nobody holds it: planning it again among all of them is replan.hpp's work
  for (int j : out.replannedAfter)
    if (!guides[static_cast<size_t>(j)])
      return std::nullopt;
  std::optional<Trajectory> first = replanRobot(inst, robot, *guides[s], keepOuts, beta, deadline);
  if (!first || first->duration() > sol.result[s].duration() - kMinGain)
    return std::nullopt;
  out.solution.result[s] = std::move(*first);
  for (int j : out.replannedAfter) {
    std::optional<Trajectory> t =
        replanRobot(inst, j, *guides[static_cast<size_t>(j)], othersOf(inst, out.solution, j), beta, deadline);
    if (!t)
      return std::nullopt;
    out.solution.result[static_cast<size_t>(j)] = std::move(*t);
  }
  out.solution.updateCost();
  if (!checkSolution(inst, out.solution).valid())
    return std::nullopt;
  return out;
}

} // namespace karc
