// KktSolver as IPOPT's linear solver, through IPOPT's documented seam for HSL routines:
// HSLLoader.h's LSL_setMA57 registers MA57-compatible routines at run time (Debian's IPOPT
// 3.11.9 is built with this loader and without HSL), and the option linear_solver=ma57
// selects them. IPOPT's Ma57TSolverInterface then calls, per solver object:
//   ma57id (defaults), ma57ad (structure, once), per matrix ma57bd (factorise; INFO(1) = 0,
//   4 when singular; INFO(24) = negative eigenvalues), per solve ma57cd (right-hand sides in
//   place). A higher CNTL(1) (pivot tolerance) on the same matrix asks for more accuracy.
// The routines here answer with KktSolver where it accepts the matrix and with MUMPS (its C
// API, under one process-wide mutex: sequential MUMPS is not thread-safe) where it refuses
// or accuracy was asked for. Their state lives in a Scope on the calling thread, the span of
// one IPOPT solve; docs/optimizer.md describes the protocol and the measurements.
#pragma once

#include "karc/util/deadline.hpp"

#include <memory>
#include <mutex>
#include <vector>

namespace karc::kkt {

/// The mutex every MUMPS call in the process runs under (IPOPT's own MUMPS interface too:
/// callers that select linear_solver=mumps hold it for the whole solve).
std::mutex &mumpsMutex();

/// Registers the routines with IPOPT's loader (LSL_setMA57); once per process, idempotent.
void registerWithIpopt();

/// While alive, IPOPT's ma57 calls on this thread are served by KktSolver (with MUMPS as
/// fallback) for augmented systems whose last `multipliers` nodes are constraint
/// multipliers (IPOPT's order: x, s, y_c, y_d). The analysis and factorisations stop with an
/// error once `deadline` has passed. Registers the routines (registerWithIpopt). Scopes
/// nest; ma57 calls outside any scope fail with an error status (IPOPT then ends the solve).
/// With `accuracyFallback` false, a solver object whose matrices IPOPT asks more pivot
/// accuracy for (which would move it to MUMPS for good) gets an error instead, and IPOPT
/// ends that solve.
class Scope {
public:
  Scope(int multipliers, const Deadline &deadline, bool accuracyFallback = true);
  ~Scope();
  Scope(const Scope &) = delete;
  Scope &operator=(const Scope &) = delete;

  /// True when a call gave up because the deadline had passed.
  bool deadlineHit() const { return deadlineHit_; }
  /// True when a solve ended on an accuracy request (accuracyFallback false).
  bool accuracyRefused() const { return accuracyRefused_; }

  struct Instance;

private:
  friend struct Access;
  int multipliers_;
  Deadline deadline_;
  bool deadlineHit_ = false;
  bool accuracyFallback_ = true;
  bool accuracyRefused_ = false;
  std::vector<std::unique_ptr<Instance>> instances_; ///< one per IPOPT solver object
  Scope *previous_;
};

/// Factorisations counted since the start of the program (all threads).
struct Counts {
  long kktFactorisations = 0;   ///< done by KktSolver
  long mumpsFactorisations = 0; ///< done by MUMPS (KktSolver refused, or accuracy was asked for)
  long refusals = 0;            ///< matrices KktSolver refused (cancellation or growth)
  long accuracyRequests = 0;    ///< solver objects moved to MUMPS because IPOPT raised the pivot tolerance
};
Counts counts();

} // namespace karc::kkt
