// The nonlinear program behind optimizeTrajectory (the K-ARC paper's Eq. 2) as an IPOPT
// TNLP with sparse exact first and second derivatives. Internal: optimizer.cpp builds it,
// the derivative tests probe it. Variables z = [x_0 .. x_T, v_0 .. v_{T-1}, dt] with
// bound-scaled controls u_k = S v_k (S = diag of max |bound|); constraints in this order:
//   dynamics   x_{k+1} - x_k - f(x_k, S v_k) dt = 0                    (T n rows)
//   goal       |x_T - goal|^2 <= goalRadius^2                          (1 row)
//   obstacles  sd_o(q_k) >= minDistance                                 (ObstacleRow)
//   clearance  |q_k - c_k(dt)| - sqrt(base^2 + (rate dt)^2) >= 0        (ClearanceRow)
//   angles     |x_k[a] - x_k[b] - turns| <= limit, k = 1..T             (Model::angleLimits)
// where c_k(dt) is a keep-out Motion at t0 + k dt or a fixed point, and q_k the centre of
// one of the discs covering the footprint: p_k + R(x_k[angle]) offset (Footprint::cover).
#pragma once

#include "karc/engine/optimize/optimizer.hpp"

#include <coin/IpTNLP.hpp>

#include <array>
#include <functional>
#include <vector>

namespace karc::detail {

/// Signed distance from the centre of cover disc `disc` (NlpSetup::discs) at knot k to
/// obstacle `obstacle` >= minDistance; disc -1 is the footprint centre itself.
struct ObstacleRow {
  int knot = 0;
  int obstacle = 0;
  double minDistance = 0.0;
  int disc = -1;
};

/// |q_k - c| >= sqrt(base^2 + (rate dt)^2), c = motions[motion].at(t0 + k dt), or `point` when
/// motion < 0; q_k the centre of cover disc `disc` at knot k (-1: the footprint centre p_k).
struct ClearanceRow {
  int knot = 0;
  int motion = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double base = 0.0;
  double rate = 0.0;
  int disc = -1;
};

/// The distance a clearance row asks for at step dt: sqrt(base^2 + (rate dt)^2).
double clearanceNeed(const ClearanceRow &r, double dt);

struct NlpSetup {
  const Model *model = nullptr;
  int steps = 0;
  double t0 = 0.0, dtMin = 0.0, dtMax = 0.0, beta = 0.0;
  Vec start, goal;            ///< goal with its angles shifted near the expected end
  double goalRadius = 0.0;    ///< |x_T - goal| <= goalRadius
  Vec controlScale;           ///< S
  Vec stateLower, stateUpper; ///< model bounds intersected with the workspace (+-inf allowed)
  std::vector<int> zeroAtEnd; ///< components of x_T fixed to 0 (OptimizeProblem::restAtEnd)
  const std::vector<Obstacle> *obstacles = nullptr;
  const std::vector<Motion> *motions = nullptr;
  /// Discs covering the footprint (offset and turning angle; their radii are in the rows).
  std::vector<FootprintPart> discs;
  std::vector<ObstacleRow> obstacleRows;
  std::vector<ClearanceRow> clearanceRows;
  std::vector<double> initial; ///< starting point z (numVariables() values)
  /// Exact Hessian (FD of the analytic Jacobians for f'') or IPOPT's L-BFGS; see docs/optimizer.md.
  bool exactHessian = true;
};

/// Which entries of df/d(x,u) can be nonzero and which (x,u) components f is nonlinear in,
/// found from exact zero patterns at a few sample points.
struct ModelStructure {
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> fx, fu;
  std::vector<int> nonlinear;                               ///< indices into (x, u) where df/d(x,u) is not constant
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> hess; ///< (n+m)^2 pattern of d2 f_i
};
ModelStructure analyseModel(const Model &model);

class TrajectoryNlp final : public Ipopt::TNLP {
public:
  TrajectoryNlp(NlpSetup setup, Deadline deadline);

  int numVariables() const { return nz_; }
  int numConstraints() const { return ng_; }
  int stateIndex(int k) const { return k * n_; }
  int controlIndex(int k) const { return (setup_.steps + 1) * n_ + k * m_; }
  int dtIndex() const { return nz_ - 1; }
  const NlpSetup &setup() const { return setup_; }

  /// After the solve: the final iterate, its multipliers, IPOPT's return and iteration count.
  const std::vector<double> &solution() const { return solution_; }
  Ipopt::SolverReturn solverReturn() const { return return_; }
  double objective() const { return objective_; }
  int iterations() const { return iterations_; }
  bool stoppedByDeadline() const { return deadlineHit_; }
  /// Also ends the solve (at the next iteration) once `stop` returns true.
  void stopWhen(std::function<bool()> stop) { stop_ = std::move(stop); }

  bool get_nlp_info(Ipopt::Index &n, Ipopt::Index &m, Ipopt::Index &nnz_jac_g, Ipopt::Index &nnz_h_lag,
                    IndexStyleEnum &index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number *x_l, Ipopt::Number *x_u, Ipopt::Index m, Ipopt::Number *g_l,
                       Ipopt::Number *g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number *x, bool init_z, Ipopt::Number *z_L,
                          Ipopt::Number *z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number *lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number *x, bool new_x, Ipopt::Number &obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number *x, bool new_x, Ipopt::Number *grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number *x, bool new_x, Ipopt::Index m, Ipopt::Number *g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number *x, bool new_x, Ipopt::Index m, Ipopt::Index nele_jac,
                  Ipopt::Index *iRow, Ipopt::Index *jCol, Ipopt::Number *values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number *x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number *lambda, bool new_lambda, Ipopt::Index nele_hess, Ipopt::Index *iRow,
              Ipopt::Index *jCol, Ipopt::Number *values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number *x, const Ipopt::Number *z_L,
                         const Ipopt::Number *z_U, Ipopt::Index m, const Ipopt::Number *g, const Ipopt::Number *lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData *ip_data,
                         Ipopt::IpoptCalculatedQuantities *ip_cq) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value,
                             Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number mu, Ipopt::Number d_norm,
                             Ipopt::Number regularization_size, Ipopt::Number alpha_du, Ipopt::Number alpha_pr,
                             Ipopt::Index ls_trials, const Ipopt::IpoptData *ip_data,
                             Ipopt::IpoptCalculatedQuantities *ip_cq) override;

private:
  /// One Jacobian entry of dynamics row i at step k.
  struct Entry {
    enum Kind { State, Next, Control, Step } kind;
    int index; ///< x_k component (State) or control component (Control)
  };
  Vec state(const double *z, int k) const;
  Vec control(const double *z, int k) const;
  Eigen::Vector3d position(const double *z, int k) const;
  /// Centre q of an obstacle row's disc at its knot, with dq/dangle (t) and R(angle) offset
  /// (r, so that d2q/dangle2 = -r); angle: the state component that turns it, or -1.
  struct DiscPoint {
    Eigen::Vector3d q, t, r;
    int angle = -1;
  };
  DiscPoint discPoint(const double *z, int knot, int disc) const;
  /// The state component that turns cover disc `disc` away from the centre, or -1.
  int discAngle(int disc) const;
  /// Keep-out centre and its velocity at t0 + k dt (velocity 0 outside the motion).
  void clearanceCentre(const ClearanceRow &r, double dt, Eigen::Vector3d &c, Eigen::Vector3d &w) const;
  /// A clearance row's value with its first and second derivatives in (p_k, dt).
  struct Clearance {
    double value, ddt, hdtdt;
    Eigen::Vector3d dp, hpdt;
    Eigen::Matrix3d hpp;
  };
  Clearance clearance(const ClearanceRow &r, const Eigen::Vector3d &q, double dt) const;
  void buildStructure();

  NlpSetup setup_;
  Deadline deadline_;
  std::function<bool()> stop_;
  ModelStructure structure_;
  int n_ = 0, m_ = 0, wd_ = 0, nz_ = 0, ng_ = 0;
  int goalRow_ = 0, obstacleRow0_ = 0, clearanceRow0_ = 0, angleRow0_ = 0;
  std::vector<std::vector<Entry>> dynEntries_; ///< per state row i, the same at every step
  std::vector<Ipopt::Index> jacRow_, jacCol_;
  // Hessian (lower triangle) and where every contribution goes.
  std::vector<Ipopt::Index> hessRow_, hessCol_;
  std::vector<std::pair<int, int>> dynHessPairs_; ///< (a, b) in (x, u) index space, a >= b
  std::vector<std::vector<int>> dynHess_;         ///< per step: index of each dynHessPairs_ entry
  std::vector<int> dynDtCols_;                    ///< (x, u) columns of df/d(x,u) that can be nonzero
  std::vector<std::vector<int>> dynDtHess_;       ///< per step: (dt, column) for each dynDtCols_
  std::vector<std::vector<int>> objHess_;         ///< per step: v_k diagonal
  std::vector<std::vector<int>> objDtHess_;       ///< per step: (dt, v_k)
  std::vector<int> goalHess_;
  std::vector<std::array<int, 6>> posHess_; ///< per knot: lower triangle of the position block
  std::vector<std::array<int, 3>> dtPosHess_;
  /// Per obstacle row with a turning disc: Hessian entries (angle, p_a) a < wd, then (angle, angle).
  std::vector<std::array<int, 4>> angleHess_;
  /// The same per clearance row, then (angle, dt).
  std::vector<std::array<int, 5>> clearanceAngleHess_;
  int dtdtHess_ = -1;

  std::vector<double> solution_;
  Ipopt::SolverReturn return_ = Ipopt::UNASSIGNED;
  double objective_ = 0.0;
  int iterations_ = 0;
  bool deadlineHit_ = false;
};

/// The linear solver IPOPT factorises its KKT systems with (docs/optimizer.md).
enum class LinearSolver {
  Kkt,   ///< KktSolver through IPOPT's MA57 seam (engine/optimize/kkt/), MUMPS where it refuses
  Mumps, ///< IPOPT's own MUMPS interface; whole solves serialised (MUMPS is not thread-safe)
};
/// True when karc was built with KktSolver (CMake option KARC_KKT_SOLVER, the default).
bool kktSolverBuilt();
/// KKT factorisations through the MA57 seam since the start of the program (zero without it).
struct FactorisationCounts {
  long kkt = 0;              ///< by KktSolver
  long mumps = 0;            ///< by MUMPS behind the seam (KktSolver refused, or accuracy was asked for)
  long refusals = 0;         ///< matrices KktSolver refused (each then factorised by MUMPS)
  long accuracyRequests = 0; ///< solves moved to MUMPS for good by IPOPT's raised pivot tolerance
};
FactorisationCounts factorisationCounts();

/// How IPOPT is run; the public optimizeTrajectory uses the defaults (the benchmark compares).
struct SolverOptions {
  bool exactHessian = true;
  /// Kkt when built, else Mumps; Kkt without KktSolver built runs Mumps.
  LinearSolver linearSolver = kktSolverBuilt() ? LinearSolver::Kkt : LinearSolver::Mumps;
};
OptimizeResult optimizeTrajectory(const OptimizeProblem &problem, const SolverOptions &options);

} // namespace karc::detail
