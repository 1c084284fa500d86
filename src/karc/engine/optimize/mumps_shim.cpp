// Link-time interposition of MUMPS's C entry point (see mumps_shim.hpp). A program linking
// karclib defines dmumps_c; the dynamic linker binds libipopt's reference to it, and real
// MUMPS calls go to the libdmumps_seq function found with RTLD_NEXT.
//
// IPOPT's MUMPS protocol (IpMumpsSolverInterface, 3.11): job -1 once (init), job 1 with the
// structure (n, nz, irn, jcn), then per matrix job 2 (factorise a; IPOPT reads INFO(1) and
// INFOG(12) = number of negative eigenvalues) and job 3 per right-hand side (solve in place),
// job -2 at the end. When IPOPT wants a more accurate factorisation it raises CNTL(1) or
// factorises the same values again; the shim then hands that instance to MUMPS for good.
#include "karc/engine/optimize/mumps_shim.hpp"

#include "karc/engine/optimize/kkt_solver.hpp"

#include <dmumps_c.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <dlfcn.h>
#include <memory>
#include <unordered_map>
#include <vector>

namespace karc::detail {

namespace {

std::atomic<long> mumpsCalls{0}, kktFactorisations{0}, mumpsFactorisations{0};
thread_local int hintMultipliers = 0;

struct Instance {
  KktSolver kkt;
  bool useKkt = false;        ///< analysed by KktSolver and no accuracy request since
  bool mumpsAnalysed = false; ///< MUMPS has done job 1 for the current structure
  bool lastByKkt = false;     ///< the current factorisation is KktSolver's
  double pivtol = 0.0;
  std::vector<double> lastValues;
};

std::mutex instancesMutex;
std::unordered_map<const void *, std::unique_ptr<Instance>> instances;

void callMumps(DMUMPS_STRUC_C *p) {
  using Fn = void (*)(DMUMPS_STRUC_C *);
  static const Fn real = [] {
    auto f = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "dmumps_c"));
    if (f == nullptr) {
      std::fprintf(stderr, "karc: MUMPS (dmumps_c) not found behind the shim\n");
      std::abort();
    }
    return f;
  }();
  std::lock_guard lock(solverMutex());
  mumpsCalls.fetch_add(1, std::memory_order_relaxed);
  real(p);
}

Instance *find(const DMUMPS_STRUC_C *p) {
  std::lock_guard lock(instancesMutex);
  auto it = instances.find(p);
  return it == instances.end() ? nullptr : it->second.get();
}

long entries(const DMUMPS_STRUC_C *p) { return p->nnz > 0 ? static_cast<long>(p->nnz) : static_cast<long>(p->nz); }

void analyse(DMUMPS_STRUC_C *p, Instance &in) {
  in.useKkt = in.mumpsAnalysed = in.lastByKkt = false;
  in.lastValues.clear();
  if (hintMultipliers > 0 && in.kkt.analyse(p->n, entries(p), p->irn, p->jcn, hintMultipliers)) {
    in.useKkt = true;
    in.pivtol = p->cntl[0];
    p->info[0] = p->infog[0] = 0;
    return;
  }
  callMumps(p);
  in.mumpsAnalysed = true;
}

void factorise(DMUMPS_STRUC_C *p, Instance &in) {
  const long nz = entries(p);
  if (in.useKkt) {
    const bool same =
        static_cast<long>(in.lastValues.size()) == nz && std::equal(p->a, p->a + nz, in.lastValues.begin());
    // A higher pivot tolerance, or our own factorisation asked for again: IPOPT wants more
    // accuracy than KktSolver gave. The same values after a refusal go to MUMPS directly.
    if (p->cntl[0] != in.pivtol || p->icntl[23] != 0 || (same && in.lastByKkt)) {
      in.useKkt = false;
    } else if (!same) {
      in.lastValues.assign(p->a, p->a + nz);
      if (in.kkt.factor(p->a)) {
        p->info[0] = p->infog[0] = 0;
        p->infog[11] = in.kkt.negativeEigenvalues();
        in.lastByKkt = true;
        kktFactorisations.fetch_add(1, std::memory_order_relaxed);
        return;
      }
    }
  }
  in.lastByKkt = false;
  if (!in.mumpsAnalysed) {
    p->job = 1;
    callMumps(p);
    p->job = 2;
    in.mumpsAnalysed = true;
    if (p->info[0] < 0)
      return;
  }
  callMumps(p);
  mumpsFactorisations.fetch_add(1, std::memory_order_relaxed);
}

} // namespace

std::mutex &solverMutex() {
  static std::mutex m;
  return m;
}

KktHint::KktHint(int multipliers) : previous_(hintMultipliers) { hintMultipliers = multipliers; }
KktHint::~KktHint() { hintMultipliers = previous_; }

ShimCounts shimCounts() { return {mumpsCalls.load(), kktFactorisations.load(), mumpsFactorisations.load()}; }

} // namespace karc::detail

extern "C" void dmumps_c(DMUMPS_STRUC_C *p) {
  using namespace karc::detail;
  Instance *in = p->job == -1 ? nullptr : find(p);
  switch (p->job) {
  case -1: {
    callMumps(p);
    std::lock_guard lock(instancesMutex);
    instances[p] = std::make_unique<Instance>();
    return;
  }
  case -2: {
    {
      std::lock_guard lock(instancesMutex);
      instances.erase(p);
    }
    callMumps(p);
    return;
  }
  case 1:
    if (in != nullptr)
      return analyse(p, *in);
    break;
  case 2:
    if (in != nullptr)
      return factorise(p, *in);
    break;
  case 3:
    if (in != nullptr && in->lastByKkt) {
      in->kkt.solve(p->rhs);
      p->info[0] = p->infog[0] = 0;
      return;
    }
    break;
  default:
    break;
  }
  callMumps(p);
}

namespace karc::detail {

bool shimActive() {
  static const bool active = dlsym(RTLD_DEFAULT, "dmumps_c") == reinterpret_cast<void *>(&dmumps_c);
  return active;
}

} // namespace karc::detail
