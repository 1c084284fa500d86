// One IPOPT solve of the trajectory NLP (ipopt_solve.hpp).
#include "karc/engine/optimize/ipopt_solve.hpp"

#ifdef KARC_KKT_SOLVER
#include "karc/engine/optimize/kkt/ma57_seam.hpp"
#endif

#include <coin/IpIpoptApplication.hpp>

#include <algorithm>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

namespace karc::detail {

namespace {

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

#ifdef KARC_KKT_SOLVER
std::mutex &mumpsMutex() { return kkt::mumpsMutex(); }
#else
std::mutex &mumpsMutex() {
  static std::mutex m;
  return m;
}
#endif

} // namespace

SolveOutcome solveNlp(NlpSetup setup, const OptimizeProblem &p, LinearSolver solver) {
  SolveOutcome out;
  const bool kkt = solver == LinearSolver::Kkt && kktSolverBuilt();
  // Sequential MUMPS is not thread-safe: with IPOPT's MUMPS interface the whole application
  // (its constructor and destructor call MUMPS too) runs under the lock.
  std::unique_lock<std::mutex> whole;
  if (!kkt) {
    whole = std::unique_lock<std::mutex>(mumpsMutex());
    // Another thread's solve may have held the lock until the shared deadline.
    if (p.deadline.expired()) {
      out.status = "deadline passed before solving";
      out.deadlineHit = true;
      return out;
    }
  }
  try {
    auto *raw = new TrajectoryNlp(std::move(setup), p.deadline);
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
      scope.emplace(raw->numConstraints(), p.deadline, p.accuracyFallback);
    if (scope && !p.accuracyFallback)
      raw->stopWhen([&scope] { return scope->accuracyRefused(); });
#endif
    const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
    bool linearSolverLate = false;
#ifdef KARC_KKT_SOLVER
    linearSolverLate = scope && scope->deadlineHit();
#endif
    out.status = returnName(st);
#ifdef KARC_KKT_SOLVER
    if (scope && scope->accuracyRefused())
      out.status += " (more pivot accuracy asked for: ended, no MUMPS fallback)";
#endif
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

#ifdef KARC_KKT_SOLVER
bool kktSolverBuilt() { return true; }
FactorisationCounts factorisationCounts() {
  const kkt::Counts c = kkt::counts();
  return {c.kktFactorisations, c.mumpsFactorisations, c.refusals, c.accuracyRequests};
}
#else
bool kktSolverBuilt() { return false; }
FactorisationCounts factorisationCounts() { return {}; }
#endif

} // namespace karc::detail
