// Free-time trajectory optimisation (K-ARC Eq. 2), see optimizer.hpp and docs/optimizer.md:
// warm start, pruned clearance constraints, IPOPT solve, Euler replay, exact check, and
// safety passes that add the constraints the check shows missing.
#include "karc/engine/optimize/optimizer.hpp"

#include "karc/check/checker.hpp"
#include "karc/engine/optimize/trajectory_nlp.hpp"

#ifdef KARC_KKT_SOLVER
#include "karc/engine/optimize/kkt/ma57_seam.hpp"
#endif

#include <coin/IpIpoptApplication.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>
#include <thread>
#include <tuple>

namespace karc {

namespace {

using detail::ClearanceRow;
using detail::NlpSetup;
using detail::ObstacleRow;

/// The goal constraint asks for this fraction of the tolerance (room for replay drift).
constexpr double kGoalShrink = 0.95;
/// Finite state and workspace bounds are tightened by this (relative) amount so that the
/// Euler replay, which differs from the NLP states by the remaining dynamics residual,
/// stays inside the checker's 1e-9 bound tolerance.
constexpr double kBoundShrink = 1e-5;
/// Constraint pairs are kept when the warm start comes this close to violating them.
constexpr double kWarmSlack = 0.3;
/// Knots next to a kept (knot, obstacle) pair are kept too (the path bends around obstacles).
constexpr int kWarmDilation = 2;
/// Safety passes add pairs the solution comes this close to violating.
constexpr double kSafetySlack = 0.1;
constexpr int kMaxPasses = 4;
/// Keep-out knots are matched over warm dt * [1 - w, 1 + w].
constexpr double kTimeWindow = 0.3;

std::string returnName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
  case Ipopt::Solve_Succeeded:
    return "Solve_Succeeded";
  case Ipopt::Solved_To_Acceptable_Level:
    return "Solved_To_Acceptable_Level";
  case Ipopt::Infeasible_Problem_Detected:
    return "Infeasible_Problem_Detected";
  case Ipopt::Search_Direction_Becomes_Too_Small:
    return "Search_Direction_Becomes_Too_Small";
  case Ipopt::Diverging_Iterates:
    return "Diverging_Iterates";
  case Ipopt::User_Requested_Stop:
    return "User_Requested_Stop";
  case Ipopt::Feasible_Point_Found:
    return "Feasible_Point_Found";
  case Ipopt::Maximum_Iterations_Exceeded:
    return "Maximum_Iterations_Exceeded";
  case Ipopt::Restoration_Failed:
    return "Restoration_Failed";
  case Ipopt::Error_In_Step_Computation:
    return "Error_In_Step_Computation";
  case Ipopt::Maximum_CpuTime_Exceeded:
    return "Maximum_CpuTime_Exceeded";
  case Ipopt::Not_Enough_Degrees_Of_Freedom:
    return "Not_Enough_Degrees_Of_Freedom";
  case Ipopt::Invalid_Problem_Definition:
    return "Invalid_Problem_Definition";
  case Ipopt::Invalid_Option:
    return "Invalid_Option";
  case Ipopt::Invalid_Number_Detected:
    return "Invalid_Number_Detected";
  case Ipopt::Unrecoverable_Exception:
    return "Unrecoverable_Exception";
  case Ipopt::NonIpopt_Exception_Thrown:
    return "NonIpopt_Exception_Thrown";
  case Ipopt::Insufficient_Memory:
    return "Insufficient_Memory";
  case Ipopt::Internal_Error:
    return "Internal_Error";
  }
  return "Unknown_Ipopt_Status";
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

double maxMotionSpeed(const Motion &m) {
  double v = 0.0;
  for (size_t i = 1; i < m.pos.size(); ++i)
    if (m.times[i] > m.times[i - 1])
      v = std::max(v, (m.pos[i] - m.pos[i - 1]).norm() / (m.times[i] - m.times[i - 1]));
  return v;
}

double pointSegmentDistance(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

/// Smallest distance from p to where m is during [ta, tb].
double distanceDuring(const Motion &m, const Eigen::Vector3d &p, double ta, double tb) {
  Eigen::Vector3d prev = m.at(ta);
  double best = (prev - p).norm();
  for (size_t i = 0; i < m.times.size(); ++i)
    if (m.times[i] > ta && m.times[i] < tb) {
      best = std::min(best, pointSegmentDistance(p, prev, m.pos[i]));
      prev = m.pos[i];
    }
  return std::min(best, pointSegmentDistance(p, prev, m.at(tb)));
}

/// The query's state sequence with angles unwrapped (consecutive differences wrapped) and
/// the first angle moved next to the start's.
std::vector<Vec> unwrap(const Model &model, const std::vector<Vec> &xs, const Vec &start) {
  std::vector<Vec> out;
  out.reserve(xs.size());
  for (const Vec &x : xs) {
    const Vec &ref = out.empty() ? start : out.back();
    Vec y = x;
    for (int i : model.angleIndices())
      y[i] = ref[i] + wrapAngle(x[i] - ref[i]);
    out.push_back(y);
  }
  return out;
}

/// count states, linearly interpolated at uniform parameters of the sequence's index.
std::vector<Vec> resample(const std::vector<Vec> &xs, int count) {
  if (static_cast<int>(xs.size()) == count)
    return xs;
  std::vector<Vec> out;
  const double last = static_cast<double>(xs.size() - 1);
  for (int k = 0; k < count; ++k) {
    const double s = count > 1 ? last * k / (count - 1) : 0.0;
    const size_t i = std::min(static_cast<size_t>(s), xs.size() - 1);
    if (i + 1 >= xs.size()) {
      out.push_back(xs.back());
      continue;
    }
    const double a = s - static_cast<double>(i);
    out.push_back((1 - a) * xs[i] + a * xs[i + 1]);
  }
  return out;
}

/// Least-squares control for x -> xn in one Euler step (exact for control-affine f).
Vec fitControl(const Model &model, const Vec &x, const Vec &xn, double dt) {
  Vec u0 = Vec::Zero(model.controlDim());
  for (int c = 0; c < model.controlDim(); ++c) {
    const double lo = model.controlLower()[c], hi = model.controlUpper()[c];
    if (std::isfinite(lo) && std::isfinite(hi))
      u0[c] = 0.5 * (lo + hi);
  }
  u0 = model.clampControl(u0);
  Mat fx, fu;
  model.jacobians(x, u0, fx, fu);
  const Vec r = (xn - x) / dt - model.dynamics(x, u0);
  return model.clampControl(u0 + fu.completeOrthogonalDecomposition().solve(r));
}

struct Context {
  Context(const OptimizeProblem &problem, const Model &m) : p(problem), model(m) {}
  const OptimizeProblem &p;
  const Model &model;
  int T = 0, n = 0, m = 0, wd = 0;
  double vmax = 0.0;
  double obstacleClearance = 0.0; ///< sd(p_k) required at knots (a disc footprint)
  /// Discs covering a footprint that is not one disc, and the sd(q_k) each needs at knots.
  std::vector<FootprintPart> discs;
  std::vector<double> discClearance;
  std::vector<double> keepOutSpeed; ///< max speed of each keep-out motion
  std::vector<Motion> motions;      ///< keep-outs as the NLP sees them
  /// Rows already present, (kind, knot, source, sub) -> index in obstacleRows/clearanceRows.
  std::map<std::tuple<int, int, int, int>, size_t> present;
  /// Obstacles equal to an earlier one: their rows would repeat its rows.
  std::vector<bool> duplicate;
};

std::vector<bool> duplicates(const std::vector<Obstacle> &obs) {
  using Key = std::tuple<int, double, double, double, double, double, double, double>;
  std::map<Key, size_t> first;
  std::vector<bool> dup(obs.size(), false);
  for (size_t o = 0; o < obs.size(); ++o) {
    const Obstacle &b = obs[o];
    const Key key{static_cast<int>(b.type),
                  b.center.x(),
                  b.center.y(),
                  b.center.z(),
                  b.half.x(),
                  b.half.y(),
                  b.half.z(),
                  b.radius};
    dup[o] = !first.emplace(key, o).second;
  }
  return dup;
}

enum Kind { KObstacle, KMoving, KPostEnd, KTimed };

// Every clearance row asks the knots for sqrt(D^2 + (L/2)^2) where a straight relative motion
// of length L between two knots must stay D apart: a segment whose ends are that far from a
// point (or convex set) keeps D from it everywhere.

ClearanceRow movingRow(const Context &c, int k, int j) {
  // Relative motion between knots: L <= (v_i + v_j) dt (straight when the keep-out has no
  // knot inside the step; the exact check and strengthen() cover the other case).
  ClearanceRow r;
  r.knot = k;
  r.motion = j;
  r.base = c.p.query.radius + c.motions[static_cast<size_t>(j)].radius + c.p.margin;
  r.rate = 0.5 * (c.vmax + c.keepOutSpeed[static_cast<size_t>(j)]);
  return r;
}

ClearanceRow postEndRow(const Context &c, int j, int i) {
  // After x_T the robot stays put while keep-out j goes on along its segments.
  const Motion &mo = c.motions[static_cast<size_t>(j)];
  double seg = 0.0;
  if (i > 0)
    seg = std::max(seg, (mo.pos[static_cast<size_t>(i)] - mo.pos[static_cast<size_t>(i - 1)]).norm());
  if (static_cast<size_t>(i) + 1 < mo.pos.size())
    seg = std::max(seg, (mo.pos[static_cast<size_t>(i) + 1] - mo.pos[static_cast<size_t>(i)]).norm());
  ClearanceRow r;
  r.knot = c.T;
  r.point = mo.pos[static_cast<size_t>(i)];
  const double d = c.p.query.radius + mo.radius + c.p.margin;
  r.base = std::sqrt(d * d + 0.25 * seg * seg);
  return r;
}

ClearanceRow timedRow(const Context &c, int k, int j) {
  // A fixed disc: the relative motion is the robot's own straight step, L <= v_i dt.
  const TimedKeepOut &t = c.p.timedKeepOuts[static_cast<size_t>(j)];
  ClearanceRow r;
  r.knot = k;
  r.point = t.center;
  r.base = c.p.query.radius + t.radius + c.p.margin;
  r.rate = 0.5 * c.vmax;
  return r;
}

/// Adds every row the states xs come within `slack` of violating; keep-out times are matched
/// over step durations [dtLo, dtHi]. Returns the number added.
int addRows(Context &c, NlpSetup &s, const std::vector<Vec> &xs, double dtLo, double dtHi, double slack, int dilation) {
  int added = 0;
  const auto &obs = c.p.env->obstacles;
  const double t0 = c.p.t0;
  auto addClearance = [&](std::tuple<int, int, int, int> key, const ClearanceRow &r) {
    if (c.present.try_emplace(key, s.clearanceRows.size()).second) {
      s.clearanceRows.push_back(r);
      ++added;
    }
  };
  // Disc -1: the footprint centre (a disc footprint); otherwise each disc of its cover.
  const int firstDisc = c.discs.empty() ? -1 : 0, endDisc = c.discs.empty() ? 0 : static_cast<int>(c.discs.size());
  for (size_t o = 0; o < obs.size(); ++o) {
    if (c.duplicate[o])
      continue;
    for (int disc = firstDisc; disc < endDisc; ++disc) {
      const double need = disc < 0 ? c.obstacleClearance : c.discClearance[static_cast<size_t>(disc)];
      std::vector<bool> near(static_cast<size_t>(c.T + 1), false);
      for (int k = 1; k <= c.T; ++k) {
        const Vec &x = xs[static_cast<size_t>(k)];
        Eigen::Vector3d q = c.model.position(x);
        if (disc >= 0) {
          const FootprintPart &part = c.discs[static_cast<size_t>(disc)];
          q = partPose(part, q, part.angle >= 0 ? x[part.angle] : 0.0).centre;
        }
        near[static_cast<size_t>(k)] = obs[o].signedDistance(q) < need + slack;
      }
      for (int k = 1; k <= c.T; ++k) {
        bool use = false;
        for (int d = -dilation; d <= dilation && !use; ++d)
          use = k + d >= 1 && k + d <= c.T && near[static_cast<size_t>(k + d)];
        if (use && c.present.try_emplace({KObstacle, k, static_cast<int>(o), disc}, s.obstacleRows.size()).second) {
          s.obstacleRows.push_back({k, static_cast<int>(o), need, disc});
          ++added;
        }
      }
    }
  }
  for (size_t j = 0; j < c.motions.size(); ++j) {
    const Motion &mo = c.motions[j];
    const int ji = static_cast<int>(j);
    for (int k = 1; k <= c.T; ++k) {
      const ClearanceRow r = movingRow(c, k, ji);
      const double d = distanceDuring(mo, c.model.position(xs[static_cast<size_t>(k)]), t0 + k * dtLo, t0 + k * dtHi);
      if (d < clearanceNeed(r, dtHi) + slack)
        addClearance({KMoving, k, ji, 0}, r);
    }
    const Eigen::Vector3d pT = c.model.position(xs.back());
    for (size_t i = 0; i < mo.pos.size(); ++i) {
      if (mo.times[i] < t0 + c.T * dtLo)
        continue;
      const ClearanceRow r = postEndRow(c, ji, static_cast<int>(i));
      if ((pT - r.point).norm() < r.base + slack)
        addClearance({KPostEnd, c.T, ji, static_cast<int>(i)}, r);
    }
  }
  for (size_t j = 0; j < c.p.timedKeepOuts.size(); ++j) {
    const TimedKeepOut &t = c.p.timedKeepOuts[j];
    for (int k = 1; k <= c.T; ++k) {
      // Knot k's steps [t_k - dt, t_k + dt] can overlap [t.t0, t.t1]; after the end the robot stays.
      const double lo = t0 + k * dtLo - dtHi, hi = k == c.T ? 1e300 : t0 + k * dtHi + dtHi;
      if (hi < t.t0 || lo > t.t1)
        continue;
      const ClearanceRow r = timedRow(c, k, static_cast<int>(j));
      if ((c.model.position(xs[static_cast<size_t>(k)]) - t.center).norm() < clearanceNeed(r, dtHi) + slack)
        addClearance({KTimed, k, static_cast<int>(j), 0}, r);
    }
  }
  return added;
}

/// A conflict with a moving keep-out between knots k and k+1 that the knot rows did not
/// prevent (the keep-out turned inside the step): ask both knots for the missing distance more.
int strengthen(Context &c, NlpSetup &s, int keepOut, double time, double distance, double dt) {
  const int k = std::clamp(static_cast<int>(std::floor((time - c.p.t0) / dt)), 0, c.T - 1);
  const double deficit = c.p.query.radius + c.motions[static_cast<size_t>(keepOut)].radius - distance + c.p.margin;
  int changed = 0;
  for (int knot : {k, k + 1}) {
    if (knot < 1)
      continue;
    auto [it, fresh] = c.present.try_emplace({KMoving, knot, keepOut, 0}, s.clearanceRows.size());
    if (fresh)
      s.clearanceRows.push_back(movingRow(c, knot, keepOut));
    s.clearanceRows[it->second].base += deficit;
    ++changed;
  }
  return changed;
}

/// checkTrajectory plus continuous-time clearance from the keep-outs from t0 on (the robot's
/// motion before t0 is not this trajectory's).
std::vector<Violation> verify(const OptimizeProblem &p, const Trajectory &traj) {
  std::vector<Violation> out = checkTrajectory(*p.env, p.query, traj, 0, p.t0);
  if (!out.empty())
    return out;
  const Motion me = motionOf(*p.query.model, traj, p.query.radius, p.t0);
  for (size_t j = 0; j < p.keepOuts.size(); ++j)
    if (auto c = firstConflict(me, p.keepOuts[j], p.t0)) {
      Violation v;
      v.kind = ViolationKind::Collision;
      v.other = static_cast<int>(j);
      v.time = c->time;
      v.message = "closer than " + fmt(me.radius + p.keepOuts[j].radius) + " to keep-out " + std::to_string(j) +
                  " (distance " + fmt(c->distance) + ")";
      out.push_back(v);
    }
  for (size_t j = 0; j < p.timedKeepOuts.size(); ++j) {
    const TimedKeepOut &t = p.timedKeepOuts[j];
    if (t.t1 < p.t0)
      continue;
    Motion still;
    still.pos = {t.center, t.center};
    still.times = {t.t0, t.t1};
    still.radius = t.radius;
    if (auto c = firstConflict(me, still, std::max(p.t0, t.t0), t.t1)) {
      Violation v;
      v.kind = ViolationKind::Collision;
      v.other = static_cast<int>(j);
      v.time = c->time;
      v.message = "closer than " + fmt(me.radius + t.radius) + " to timed keep-out " + std::to_string(j);
      out.push_back(v);
    }
  }
  return out;
}

std::optional<std::string> invalid(const OptimizeProblem &p) {
  const Model *m = p.query.model;
  if (p.env == nullptr || m == nullptr)
    return "environment and model are required";
  if (p.steps < 1)
    return "steps must be positive";
  if (p.query.start.size() != m->stateDim() || p.query.goal.size() != m->stateDim() || !p.query.start.allFinite() ||
      !p.query.goal.allFinite())
    return "start or goal of wrong dimension or not finite";
  if (!(p.dtMin > 0.0 && p.dtMin <= p.dtMax && p.dtMax <= kMaxStepDuration))
    return "need 0 < dtMin <= dtMax <= " + fmt(kMaxStepDuration);
  for (const Vec &x : p.warmStates)
    if (x.size() != m->stateDim() || !x.allFinite())
      return "warm state of wrong dimension or not finite";
  for (const Motion &k : p.keepOuts)
    if (k.pos.empty() || k.pos.size() != k.times.size() || !std::is_sorted(k.times.begin(), k.times.end()))
      return "keep-out motion without knots or with unsorted times";
  return std::nullopt;
}

struct SolveOutcome {
  std::vector<double> z;
  std::string status;
  bool converged = false; ///< IPOPT solved to its tolerance or to the acceptable level
  double objective = 0.0;
  int iterations = 0;
  bool deadlineHit = false;
};

#ifdef KARC_KKT_SOLVER
std::mutex &mumpsMutex() { return kkt::mumpsMutex(); }
#else
std::mutex &mumpsMutex() {
  static std::mutex m;
  return m;
}
#endif

SolveOutcome solve(NlpSetup setup, const OptimizeProblem &p, detail::LinearSolver solver) {
  SolveOutcome out;
  const bool kkt = solver == detail::LinearSolver::Kkt && detail::kktSolverBuilt();
  // Sequential MUMPS is not thread-safe: with IPOPT's MUMPS interface the whole application
  // (its constructor and destructor call MUMPS too) runs under the lock.
  std::unique_lock<std::mutex> whole;
  if (!kkt)
    whole = std::unique_lock<std::mutex>(mumpsMutex());
  try {
    auto *raw = new detail::TrajectoryNlp(std::move(setup), p.deadline);
    Ipopt::SmartPtr<Ipopt::TNLP> nlp = raw;
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false, false);
    std::istringstream noOptionsFile;
    if (app->Initialize(noOptionsFile) != Ipopt::Solve_Succeeded) {
      out.status = "IPOPT initialisation failed";
      return out;
    }
    auto o = app->Options();
    o->SetIntegerValue("print_level", 0);
    o->SetStringValue("sb", "yes");
    o->SetNumericValue("tol", 1e-4);
    o->SetNumericValue("acceptable_tol", 1e-3);
    o->SetNumericValue("constr_viol_tol", 1e-6);
    o->SetNumericValue("acceptable_constr_viol_tol", 1e-6);
    o->SetIntegerValue("max_iter", std::max(1, p.maxIterations));
    // The deadline is wall-clock time, checked every iteration by intermediate_callback.
    // IPOPT 3.11 measures max_cpu_time over the whole process (all threads), so here it is
    // only a backstop that cannot fire before the deadline.
    const double cores = std::max(1U, std::thread::hardware_concurrency());
    o->SetNumericValue("max_cpu_time", std::min(1e6, p.deadline.remaining() * cores + 1.0));
    o->SetStringValue("hessian_approximation", raw->setup().exactHessian ? "exact" : "limited-memory");
    if (kkt) {
      // KktSolver answers IPOPT's MA57 calls (kkt/ma57_seam.hpp). No MC19 scaling (IPOPT's
      // default for MA57; it is HSL code, absent here) and MUMPS's pivot tolerances, which
      // its fallback inherits.
      o->SetStringValue("linear_solver", "ma57");
      o->SetStringValue("linear_system_scaling", "none");
      o->SetNumericValue("ma57_pivtol", 1e-6);
      o->SetNumericValue("ma57_pivtolmax", 0.1);
    } else {
      // MUMPS: a workspace estimate +5% instead of +1000% (allocating and touching it
      // dominated small factorisations; IPOPT retries with more on MUMPS's out-of-memory
      // code) and no MUMPS scaling (IPOPT scales the problem already).
      o->SetStringValue("linear_solver", "mumps");
      o->SetIntegerValue("mumps_mem_percent", 5);
      o->SetIntegerValue("mumps_scaling", 0);
    }
#ifdef KARC_KKT_SOLVER
    std::optional<kkt::Scope> scope;
    if (kkt)
      scope.emplace(raw->numConstraints(), p.deadline);
#endif
    const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
    bool linearSolverLate = false;
#ifdef KARC_KKT_SOLVER
    linearSolverLate = scope && scope->deadlineHit();
#endif
    out.status = returnName(st);
    out.converged = st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level;
    out.z = raw->solution();
    out.objective = raw->objective();
    out.iterations = raw->iterations();
    out.deadlineHit = raw->stoppedByDeadline() || linearSolverLate || st == Ipopt::Maximum_CpuTime_Exceeded;
  } catch (const std::exception &e) {
    out.status = std::string("exception in IPOPT: ") + e.what();
  } catch (...) {
    out.status = "exception in IPOPT";
  }
  return out;
}

} // namespace

OptimizeResult optimizeTrajectory(const OptimizeProblem &problem) { return detail::optimizeTrajectory(problem, {}); }

#ifdef KARC_KKT_SOLVER
bool detail::kktSolverBuilt() { return true; }
detail::FactorisationCounts detail::factorisationCounts() {
  const kkt::Counts c = kkt::counts();
  return {c.kktFactorisations, c.mumpsFactorisations};
}
#else
bool detail::kktSolverBuilt() { return false; }
detail::FactorisationCounts detail::factorisationCounts() { return {}; }
#endif

OptimizeResult detail::optimizeTrajectory(const OptimizeProblem &p, const SolverOptions &options) {
  Stopwatch watch;
  OptimizeResult res;
  auto finish = [&](std::string status) {
    res.status = std::move(status);
    res.seconds = watch.seconds();
    return res;
  };
  if (auto why = invalid(p))
    return finish("invalid problem: " + *why);
  if (p.steps > kMaxOptimizeSteps)
    return finish("too large: " + std::to_string(p.steps) + " steps (at most " + std::to_string(kMaxOptimizeSteps) +
                  ")");
  const Model &model = *p.query.model;
  Context c(p, model);
  c.T = p.steps;
  c.n = model.stateDim();
  c.m = model.controlDim();
  c.wd = model.workspaceDim();
  c.vmax = model.maxSpeed();
  const double reach = c.T * p.dtMax * c.vmax;
  const double gap = (model.position(p.query.goal) - model.position(p.query.start)).norm() - p.query.goalTolerance;
  if (gap > reach)
    return finish("unreachable: goal is " + fmt(gap) + " beyond the tolerance, T dtMax maxSpeed = " + fmt(reach));

  // Warm states: unwrapped, resampled to T+1, x_0 = start; straight line without any.
  std::vector<Vec> xs;
  if (p.warmStates.empty()) {
    Vec goal = p.query.goal;
    for (int i : model.angleIndices())
      goal[i] = p.query.start[i] + wrapAngle(goal[i] - p.query.start[i]);
    for (int k = 0; k <= c.T; ++k)
      xs.push_back(p.query.start + (goal - p.query.start) * (static_cast<double>(k) / c.T));
  } else {
    xs = resample(unwrap(model, p.warmStates, p.query.start), c.T + 1);
  }
  xs.front() = p.query.start;
  double warmDt = p.warmDt;
  if (!(warmDt > 0.0)) {
    double length = 0.0;
    for (size_t k = 1; k < xs.size(); ++k)
      length += (model.position(xs[k]) - model.position(xs[k - 1])).norm();
    warmDt = length > 0.0 ? length / (c.T * model.cruiseSpeed()) : p.dtMax;
  }
  warmDt = std::clamp(warmDt, p.dtMin, p.dtMax);

  NlpSetup s;
  s.model = &model;
  s.steps = c.T;
  s.t0 = p.t0;
  s.dtMin = p.dtMin;
  s.dtMax = p.dtMax;
  s.beta = p.beta;
  s.exactHessian = options.exactHessian;
  s.start = p.query.start;
  s.goal = p.query.goal;
  for (int i : model.angleIndices())
    s.goal[i] = xs.back()[i] + wrapAngle(s.goal[i] - xs.back()[i]);
  s.goalRadius = kGoalShrink * p.query.goalTolerance;
  s.controlScale = Vec::Ones(c.m);
  for (int j = 0; j < c.m; ++j) {
    const double b = std::max(std::abs(model.controlLower()[j]), std::abs(model.controlUpper()[j]));
    if (std::isfinite(b) && b > 0.0)
      s.controlScale[j] = b;
  }
  s.stateLower = model.stateLower();
  s.stateUpper = model.stateUpper();
  for (int a = 0; a < c.wd; ++a) {
    s.stateLower[a] = std::max(s.stateLower[a], p.env->min[a]);
    s.stateUpper[a] = std::min(s.stateUpper[a], p.env->max[a]);
  }
  for (int i = 0; i < c.n; ++i) {
    if (std::isfinite(s.stateLower[i]))
      s.stateLower[i] += kBoundShrink * std::max(1.0, std::abs(s.stateLower[i]));
    if (std::isfinite(s.stateUpper[i]))
      s.stateUpper[i] -= kBoundShrink * std::max(1.0, std::abs(s.stateUpper[i]));
  }
  if (p.restAtEnd)
    s.zeroAtEnd = model.restIndices();
  s.obstacles = &p.env->obstacles;
  c.duplicate = duplicates(p.env->obstacles);
  c.motions = p.keepOuts;
  s.motions = &c.motions;
  for (const Motion &mo : c.motions)
    c.keepOutSpeed.push_back(maxMotionSpeed(mo));
  // Knot clearance that keeps the whole Euler segment clear: a segment of length L whose
  // ends are D from a set stays sqrt(D^2 - L^2/4) away, with L <= vmax dtMax.
  const double half = 0.5 * c.vmax * p.dtMax, want = p.query.radius + p.margin;
  c.obstacleClearance = std::sqrt(want * want + half * half);
  // A box footprint keeps its cover discs clear; a disc's centre moves at most
  // vmax + (angle rate) |offset|.
  if (!p.query.footprint.parts.empty() && !p.query.footprint.isDisc()) {
    c.discs = p.query.footprint.cover().parts;
    s.discs = c.discs;
    for (const FootprintPart &d : c.discs) {
      const double rate = d.angle >= 0 ? model.maxAngleRate(d.angle) : 0.0;
      const double h = 0.5 * (c.vmax + rate * d.offset.norm()) * p.dtMax, w = d.radius + p.margin;
      c.discClearance.push_back(std::sqrt(w * w + h * h));
    }
  }

  const double dtLo = std::max(p.dtMin, (1 - kTimeWindow) * warmDt);
  const double dtHi = std::min(p.dtMax, (1 + kTimeWindow) * warmDt);
  addRows(c, s, xs, dtLo, dtHi, kWarmSlack, kWarmDilation);

  s.initial.assign(static_cast<size_t>((c.T + 1) * c.n + c.T * c.m + 1), 0.0);
  for (int k = 0; k <= c.T; ++k)
    std::copy(xs[static_cast<size_t>(k)].data(), xs[static_cast<size_t>(k)].data() + c.n, s.initial.begin() + k * c.n);
  for (int k = 0; k < c.T; ++k) {
    Vec u = static_cast<int>(p.warmControls.size()) == c.T && p.warmControls[static_cast<size_t>(k)].size() == c.m
                ? model.clampControl(p.warmControls[static_cast<size_t>(k)])
                : fitControl(model, xs[static_cast<size_t>(k)], xs[static_cast<size_t>(k) + 1], warmDt);
    for (int j = 0; j < c.m; ++j)
      s.initial[static_cast<size_t>((c.T + 1) * c.n + k * c.m + j)] = u[j] / s.controlScale[j];
  }
  s.initial.back() = warmDt;

  std::string last;
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    if (p.deadline.expired())
      return finish(last.empty() ? "deadline passed before solving" : last + "; deadline passed");
    if (const size_t rows = s.obstacleRows.size() + s.clearanceRows.size(); rows > kMaxClearanceRows)
      return finish((last.empty() ? "" : last + "; ") + "too large: " + std::to_string(rows) +
                    " clearance rows (at most " + std::to_string(kMaxClearanceRows) + ")");
    SolveOutcome out = solve(s, p, options.linearSolver);
    res.iterations += out.iterations;
    if (out.z.empty())
      return finish(out.status);
    const double dt = out.z.back();
    Trajectory traj;
    traj.states.push_back(p.query.start);
    for (int k = 0; k < c.T; ++k) {
      Vec u = Eigen::Map<const Vec>(out.z.data() + (c.T + 1) * c.n + k * c.m, c.m).cwiseProduct(s.controlScale);
      traj.push(model, model.clampControl(u), dt);
    }
    if (p.restAtEnd)
      // The replay leaves rounding residue where the NLP has exact zeros; well inside the
      // checker's dynamics tolerance, and then the model can hold the state exactly.
      for (int i : model.restIndices())
        if (std::abs(traj.states.back()[i]) < 1e-7)
          traj.states.back()[i] = 0.0;
    res.traj = traj;
    res.dt = dt;
    res.objective = out.objective;
    const std::vector<Violation> viol = verify(p, traj);
    if (viol.empty()) {
      res.success = true;
      return finish(out.status);
    }
    const Violation &v = viol.front();
    if (v.kind == ViolationKind::Goal)
      last = out.status + "; replay ends outside the goal region: " + v.message;
    else
      last = out.status + "; " + describe(v);
    // More rows only help a converged solve whose result the exact check finds too close.
    const bool clearance = std::all_of(viol.begin(), viol.end(), [](const Violation &x) {
      return x.kind == ViolationKind::Obstacle || x.kind == ViolationKind::Collision;
    });
    if (out.deadlineHit || !out.converged || !clearance)
      return finish(last);
    // Safety pass: constrain what the solution came close to and solve again from it.
    int changed = addRows(c, s, unwrap(model, traj.states, p.query.start), dt, dt, kSafetySlack, 1);
    const Motion me = motionOf(model, traj, p.query.radius, p.t0);
    for (size_t j = 0; j < p.keepOuts.size(); ++j)
      if (auto cf = firstConflict(me, p.keepOuts[j], p.t0); cf && cf->time < p.t0 + c.T * dt)
        changed += strengthen(c, s, static_cast<int>(j), cf->time, cf->distance, dt);
    if (changed == 0)
      return finish(last);
    s.initial = out.z;
  }
  return finish(last);
}

} // namespace karc
