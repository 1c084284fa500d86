// MA57-compatible routines for IPOPT's linear-solver loader; see ma57_seam.hpp.
#include "karc/engine/optimize/kkt/ma57_seam.hpp"

#include "karc/engine/optimize/kkt/kkt_solver.hpp"

#include <HSLLoader.h>
#include <dmumps_c.h>

#include <algorithm>
#include <atomic>

namespace karc::kkt {

namespace {

// MA57's status codes as IPOPT reads them: INFO(1) 0 success, 4 singular (IPOPT then
// perturbs the matrix), other negative values fatal (IPOPT ends the solve with an error).
// -3 and -4 (more workspace) are never returned: the factors live here, not in FACT/IFACT.
constexpr int kSuccess = 0, kSingular = 4, kError = -1;
// MUMPS: JOB codes, INFO(1) errors IPOPT's MUMPS interface handles, and the host-only
// communicator of sequential MUMPS.
constexpr int kInit = -1, kEnd = -2, kAnalyse = 1, kFactorise = 2, kSolve = 3;
constexpr int kStructurallySingular = -6, kNumericallySingular = -10, kLowOnMemory1 = -8, kLowOnMemory2 = -9;
constexpr int kUseCommWorld = -987654;
// IPOPT's MUMPS settings, and karc's (docs/optimizer.md): workspace +5% (doubled on MUMPS's
// out-of-memory codes, at most 20 times), no MUMPS scaling (IPOPT scales the problem).
constexpr int kMemPercent = 5, kMemRetries = 20;
// Largest frontal matrix (MUMPS's INFOG(11)) a retry with more workspace may factorise. When
// delayed pivots merge the fronts of a nearly singular KKT system, a retry with enough memory
// factorises one dense front, which no deadline interrupts: a front of 4852 rows took 26 s
// with Debian's reference BLAS (a CB-MPC replan on the 4-robot open cross, machine loaded).
// 1500 rows are about 1e9 flops, well under a second; larger, the factorisation fails
// (IPOPT ends that solve with an error) instead of outlasting the time limit.
constexpr int kMaxRetryFront = 1500;

// Matrices KktSolver refuses in a row that are reported singular, so that IPOPT regularises
// them (its constraint perturbation delta_c and growing Hessian perturbations delta_w,
// first_hessian_perturbation 1e-4 times 100, then times 8) before MUMPS factorises one
// with dynamic pivoting (docs/optimizer.md).
constexpr int kSingularReports = 4;
// A MUMPS factorisation is not interruptible either: it starts only when its operation count,
// as MUMPS's analysis estimates it (RINFOG(1)), fits in the time left at this rate (flop/s),
// about a seventh of what Debian's reference BLAS did on that front (some 3.8e10 flops in 26 s
// on a loaded machine), so that a factorisation started before the deadline ends near it.
constexpr double kMumpsFlopRate = 2e8;

std::atomic<long> kktCount{0}, mumpsCount{0}, refusalCount{0}, accuracyCount{0};
thread_local Scope *current = nullptr;

/// One MUMPS instance, every call under mumpsMutex().
class Mumps {
public:
  Mumps(int n, const std::vector<int> &irn, const std::vector<int> &jcn) {
    s_.job = kInit;
    s_.par = 1;
    s_.sym = 2;
    s_.comm_fortran = kUseCommWorld;
    call();
    s_.icntl[0] = s_.icntl[1] = s_.icntl[2] = -1; // no output
    s_.icntl[3] = 0;
    s_.icntl[5] = 7;  // automatic permutation and scaling choice (IPOPT's default)
    s_.icntl[6] = 7;  // automatic pivot order (IPOPT's default)
    s_.icntl[7] = 0;  // no MUMPS scaling
    s_.icntl[9] = 0;  // no iterative refinement (IPOPT refines)
    s_.icntl[12] = 1; // sequential root: INFOG(12) is the exact number of negative pivots
    s_.icntl[13] = kMemPercent;
    s_.n = n;
    s_.nz = static_cast<int>(irn.size());
    s_.nnz = static_cast<MUMPS_INT8>(irn.size());
    s_.irn = const_cast<int *>(irn.data());
    s_.jcn = const_cast<int *>(jcn.data());
  }
  ~Mumps() {
    s_.job = kEnd;
    call();
  }
  Mumps(const Mumps &) = delete;
  Mumps &operator=(const Mumps &) = delete;

  /// An MA57 status; `negative` is set on success. `late(flops)` says whether a factorisation
  /// of about `flops` operations must not start (the deadline passed, or it would outlast
  /// what is left); it is asked before the first try and before every retry with more
  /// workspace, which also stops once the front MUMPS reached exceeds kMaxRetryFront.
  template <class Late> int factorise(double *a, double pivtol, int &negative, Late late) {
    s_.cntl[0] = pivtol;
    s_.a = a;
    if (!analysed_) {
      s_.job = kAnalyse;
      call();
      if (s_.info[0] == kStructurallySingular)
        return kSingular;
      if (s_.info[0] < 0)
        return kError;
      analysed_ = true;
    }
    const double flops = s_.rinfog[0]; // the analysis's estimate for the elimination
    if (late(flops))
      return kError;
    s_.job = kFactorise;
    call();
    for (int retry = 0; retry < kMemRetries && (s_.info[0] == kLowOnMemory1 || s_.info[0] == kLowOnMemory2); ++retry) {
      if (s_.infog[10] > kMaxRetryFront || late(flops))
        return kError;
      s_.icntl[13] *= 2;
      call();
    }
    if (s_.info[0] == kNumericallySingular)
      return kSingular;
    if (s_.info[0] < 0)
      return kError;
    negative = s_.infog[11];
    return kSuccess;
  }
  bool solve(double *rhs) {
    s_.rhs = rhs;
    s_.nrhs = 1;
    s_.job = kSolve;
    call();
    return s_.info[0] >= 0;
  }

private:
  void call() {
    std::lock_guard lock(mumpsMutex());
    dmumps_c(&s_);
  }
  DMUMPS_STRUC_C s_{};
  bool analysed_ = false;
};

} // namespace

/// The state of one IPOPT solver object (one Ma57TSolverInterface).
struct Scope::Instance {
  const int *keep = nullptr;    ///< its KEEP array: names it in ma57bd
  const double *fact = nullptr; ///< its FACT array: names it in ma57cd
  int n = 0;
  std::vector<int> irn, jcn; ///< the structure, for MUMPS
  KktSolver kkt;
  bool kktUsable = false; ///< analysed by KktSolver and no accuracy request since
  double pivtol = 0.0;    ///< the pivot tolerance of the first factorisation
  bool lastByKkt = false; ///< the current factorisation is KktSolver's
  int refusedInARow = 0;  ///< matrices KktSolver refused since its or MUMPS's last factorisation
  std::unique_ptr<Mumps> mumps;
};

struct Access {
  static Scope::Instance *byKeep(const int *keep) {
    if (current == nullptr)
      return nullptr;
    for (auto it = current->instances_.rbegin(); it != current->instances_.rend(); ++it)
      if ((*it)->keep == keep)
        return it->get();
    return nullptr;
  }
  static Scope::Instance *byFact(const double *fact) {
    if (current == nullptr)
      return nullptr;
    for (auto it = current->instances_.rbegin(); it != current->instances_.rend(); ++it)
      if ((*it)->fact == fact)
        return it->get();
    return nullptr;
  }
  /// True (and noted) when the current scope's deadline has passed.
  static bool late() {
    if (!current->deadline_.expired())
      return false;
    current->deadlineHit_ = true;
    return true;
  }
  /// late(), or a MUMPS factorisation of `flops` operations would not end before the
  /// deadline at kMumpsFlopRate (also noted as the deadline's).
  static bool lateFor(double flops) {
    if (late())
      return true;
    if (flops <= kMumpsFlopRate * current->deadline_.remaining())
      return false;
    current->deadlineHit_ = true;
    return true;
  }
  static Scope::Instance &add(const int *keep) {
    auto &list = current->instances_;
    list.erase(std::remove_if(list.begin(), list.end(), [keep](const auto &in) { return in->keep == keep; }),
               list.end());
    list.push_back(std::make_unique<Scope::Instance>());
    list.back()->keep = keep;
    return *list.back();
  }
  static int multipliers() { return current->multipliers_; }
  /// True (and noted) when the current scope refuses accuracy requests (no MUMPS fallback).
  static bool refusesAccuracy() {
    if (current->accuracyFallback_)
      return false;
    current->accuracyRefused_ = true;
    return true;
  }
  static const Deadline &deadline() { return current->deadline_; }
};

namespace {

// The routines, with MA57's argument lists (HSLLoader.h); unused arguments are unnamed.

void ma57id(double *cntl, int *icntl) {
  std::fill(cntl, cntl + 5, 0.0);
  std::fill(icntl, icntl + 20, 0);
  cntl[0] = 0.01; // MA57's default pivot tolerance; IPOPT sets its own
}

void ma57ad(int *n, int *ne, const int *irn, const int *jcn, int *, int *keep, int *, int *, int *info, double *) {
  std::fill(info, info + 40, 0);
  info[8] = info[9] = 1; // FACT and IFACT lengths: the factors are kept here
  if (current == nullptr) {
    info[0] = kError;
    return;
  }
  Scope::Instance &in = Access::add(keep);
  in.n = *n;
  in.irn.assign(irn, irn + *ne);
  in.jcn.assign(jcn, jcn + *ne);
  in.kktUsable = in.kkt.analyse(*n, *ne, irn, jcn, Access::multipliers(), Access::deadline());
  if (Access::late())
    info[0] = kError;
}

void ma57bd(int *, int *, double *a, double *fact, int *, int *, int *, int *, int *keep, int *, int *, double *cntl,
            int *info, double *) {
  std::fill(info, info + 40, 0);
  Scope::Instance *in = Access::byKeep(keep);
  if (in == nullptr || Access::late()) {
    info[0] = kError;
    return;
  }
  in->fact = fact;
  in->lastByKkt = false;
  // A pivot tolerance above the first one: IPOPT asks for more accuracy than KktSolver's
  // static pivot order promises, so this solver object stays with MUMPS from now on.
  if (in->kktUsable && in->pivtol != 0.0 && cntl[0] != in->pivtol) {
    in->kktUsable = false;
    accuracyCount.fetch_add(1, std::memory_order_relaxed);
    if (Access::refusesAccuracy()) {
      info[0] = kError;
      return;
    }
  }
  if (in->pivtol == 0.0)
    in->pivtol = cntl[0];
  if (in->kktUsable) {
    if (in->kkt.factor(a, Access::deadline())) {
      in->refusedInARow = 0;
      in->lastByKkt = true;
      info[23] = in->kkt.negativeEigenvalues();
      kktCount.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    if (Access::late()) {
      info[0] = kError;
      return;
    }
    refusalCount.fetch_add(1, std::memory_order_relaxed);
    // Reported as singular: IPOPT regularises the system (delta_c, then a growing delta_w)
    // and KktSolver factorises the regularised one, cheaper than MUMPS by ten and not
    // serialised; MUMPS only when that many regularisations in a row did not help.
    if (++in->refusedInARow <= kSingularReports) {
      info[0] = kSingular;
      return;
    }
  }
  if (!in->mumps)
    in->mumps = std::make_unique<Mumps>(in->n, in->irn, in->jcn);
  int negative = 0;
  info[0] = in->mumps->factorise(a, cntl[0], negative, [](double flops) { return Access::lateFor(flops); });
  in->refusedInARow = 0;
  info[23] = negative;
  mumpsCount.fetch_add(1, std::memory_order_relaxed);
}

void ma57cd(int *, int *n, double *fact, int *, int *, int *, int *nrhs, double *rhs, int *lrhs, double *, int *, int *,
            int *, int *info) {
  std::fill(info, info + 40, 0);
  Scope::Instance *in = Access::byFact(fact);
  if (in == nullptr || *n != in->n || *lrhs < *n) {
    info[0] = kError;
    return;
  }
  for (int r = 0; r < *nrhs; ++r) {
    double *x = rhs + static_cast<long>(r) * *lrhs;
    if (in->lastByKkt)
      in->kkt.solve(x);
    else if (!in->mumps || !in->mumps->solve(x))
      info[0] = kError;
  }
}

void ma57ed(int *, int *, int *, double *, int *, double *, int *, int *, int *, int *, int *, int *info) {
  info[0] = kError; // never needed: ma57bd does not ask for more workspace
}

} // namespace

std::mutex &mumpsMutex() {
  static std::mutex m;
  return m;
}

void registerWithIpopt() {
  static std::once_flag registered;
  std::call_once(registered, [] { LSL_setMA57(ma57ad, ma57bd, ma57cd, ma57ed, ma57id); });
}

Scope::Scope(int multipliers, const Deadline &deadline, bool accuracyFallback)
    : multipliers_(multipliers), deadline_(deadline), accuracyFallback_(accuracyFallback), previous_(current) {
  registerWithIpopt();
  current = this;
}

Scope::~Scope() { current = previous_; }

Counts counts() { return {kktCount.load(), mumpsCount.load(), refusalCount.load(), accuracyCount.load()}; }

} // namespace karc::kkt
