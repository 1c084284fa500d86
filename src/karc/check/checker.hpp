// The solution checker: the one judge of every planner, test and benchmark
// (docs/formats.md, "The checker"). It is exact: obstacle clearance is tested along each
// straight Euler motion, and robot-robot clearance in continuous time (check/motion.hpp).
#pragma once

#include "karc/check/footprint_check.hpp"
#include "karc/check/motion.hpp"
#include "karc/core/instance.hpp"
#include "karc/core/query.hpp"
#include "karc/core/trajectory.hpp"

#include <string>
#include <vector>

namespace karc {

/// Tolerance on the Euler equation x[k+1] = x[k] + f(x[k], u[k]) dt (max norm).
inline constexpr double kDynamicsTolerance = 1e-3;

/// What a violation is about; its name (kindName) is what reports and viewers print.
enum class ViolationKind { Start, Goal, Length, Duration, Dynamics, Control, State, Workspace, Obstacle, Collision };
/// "start", "goal", "length", "duration", "dynamics", "control", "state", "workspace",
/// "obstacle", "collision".
const char *kindName(ViolationKind k);

struct Violation {
  ViolationKind kind = ViolationKind::State;
  int robot = -1;
  int other = -1;    ///< the other robot (collision) or obstacle index (obstacle)
  int step = -1;     ///< step index k (motion from state k to k+1), or state index; for a
                     ///< collision, the step of `robot` under way when it begins
  double time = 0.0; ///< seconds from the start
  std::string message;
};

/// Everything about one trajectory that does not involve other robots: start, goal
/// region, step durations, Euler dynamics, bounds, workspace, obstacles along the motion.
std::vector<Violation> checkTrajectory(const Environment &env, const RobotQuery &q, const Trajectory &traj,
                                       int robot = 0, double t0 = 0.0);

/// Clearance of `motion` from fixed `others` (keep-outs) in continuous time.
std::vector<Violation> checkKeepOuts(const Motion &motion, const std::vector<Motion> &others, int robot = 0);

struct CheckReport {
  std::vector<Violation> violations;
  double cost = 0.0, makespan = 0.0;
  bool valid() const { return violations.empty(); }
};

/// The whole solution: every robot alone, then every pair over [0, makespan].
CheckReport checkSolution(const Instance &inst, const Solution &sol);

/// What checkSolution tests that involves `robot`: its trajectory alone and its
/// separation from every other robot, by the same rules. When sol without `robot` is
/// valid (say, robot's trajectory was replaced in a valid plan), sol is valid exactly when
/// this finds nothing, in n - 1 pair tests instead of n (n - 1) / 2.
CheckReport checkRobotInSolution(const Instance &inst, const Solution &sol, int robot);

/// "robot 2 step 14 t=1.400: kind: message"
std::string describe(const Violation &v);

} // namespace karc
