// Serialisation of the MUMPS linear solver behind IPOPT. Debian's IPOPT 3.11.9 factorises
// with sequential MUMPS 5.5 (libdmumps_seq), which keeps every instance in one global Fortran
// table and is not thread-safe; IPOPT itself is (thread-local tags, per-application state).
// mumps_lock.cpp interposes dmumps_c, the one MUMPS entry point libipopt imports, and runs
// every call under one mutex, so IPOPT solves in different threads overlap everywhere except
// inside MUMPS. See docs/optimizer.md.
#pragma once

#include <mutex>

namespace karc::detail {

/// True when libipopt's dmumps_c calls go through the serialising wrapper (the program that
/// links karc exports it). When false, callers must hold solverMutex() around a whole
/// IpoptApplication lifetime instead.
bool mumpsCallsSerialised();

/// The mutex every MUMPS call runs under.
std::mutex &solverMutex();

/// Number of MUMPS calls made through the wrapper so far (for the thread-safety test).
long mumpsCallCount();

} // namespace karc::detail
