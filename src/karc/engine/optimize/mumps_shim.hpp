// IPOPT's linear-solver calls. Debian's IPOPT 3.11.9 factorises with sequential MUMPS 5.5
// (libdmumps_seq), which keeps its instances in one global Fortran table and is not
// thread-safe (two threads solving at once crash); IPOPT itself is (thread-local tags,
// per-application state). mumps_shim.cpp interposes dmumps_c, the one MUMPS entry point
// libipopt imports: while a KktHint is alive on the calling thread, KKT factorisations and
// solves go to KktSolver (no lock, several times faster than MUMPS on these small systems);
// everything else, and every factorisation KktSolver refuses, goes to the real MUMPS under
// one mutex. See docs/optimizer.md.
#pragma once

#include <mutex>

namespace karc::detail {

/// True when libipopt's dmumps_c calls reach the shim (the program that links karc exports
/// it). When false, callers must hold solverMutex() around a whole IpoptApplication lifetime.
bool shimActive();

/// The mutex every real MUMPS call runs under.
std::mutex &solverMutex();

/// While alive, IPOPT factorisations on this thread may use KktSolver, for augmented systems
/// whose last `multipliers` nodes are constraint multipliers (IPOPT's order: x, s, y_c, y_d).
class KktHint {
public:
  explicit KktHint(int multipliers);
  ~KktHint();
  KktHint(const KktHint &) = delete;
  KktHint &operator=(const KktHint &) = delete;

private:
  int previous_;
};

/// Calls counted by the shim since the start of the program.
struct ShimCounts {
  long mumpsCalls = 0;          ///< calls forwarded to MUMPS (any job)
  long kktFactorisations = 0;   ///< factorisations done by KktSolver
  long mumpsFactorisations = 0; ///< factorisations done by MUMPS
};
ShimCounts shimCounts();

} // namespace karc::detail
