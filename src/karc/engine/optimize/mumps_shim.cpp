// Link-time interposition of MUMPS's C entry point (see mumps_lock.hpp). A program linking
// karclib defines dmumps_c; the dynamic linker binds libipopt's reference to it, and the
// wrapper forwards to the real libdmumps_seq function found with RTLD_NEXT.
#include "karc/engine/optimize/mumps_lock.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <dlfcn.h>

namespace karc::detail {

namespace {
std::atomic<long> calls{0};
} // namespace

std::mutex &solverMutex() {
  static std::mutex m;
  return m;
}

long mumpsCallCount() { return calls.load(); }

} // namespace karc::detail

extern "C" void dmumps_c(void *par) {
  using Fn = void (*)(void *);
  static const Fn real = [] {
    auto f = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "dmumps_c"));
    if (f == nullptr) {
      std::fprintf(stderr, "karc: MUMPS (dmumps_c) not found behind the serialising wrapper\n");
      std::abort();
    }
    return f;
  }();
  std::lock_guard lock(karc::detail::solverMutex());
  karc::detail::calls.fetch_add(1, std::memory_order_relaxed);
  real(par);
}

namespace karc::detail {

bool mumpsCallsSerialised() {
  static const bool serialised = dlsym(RTLD_DEFAULT, "dmumps_c") == reinterpret_cast<void *>(&dmumps_c);
  return serialised;
}

} // namespace karc::detail
