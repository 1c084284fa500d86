// The TNLP of the free-time trajectory optimisation (K-ARC Eq. 2); layout in trajectory_nlp.hpp.
#include "karc/engine/optimize/trajectory_nlp.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace karc::detail {

namespace {

/// IPOPT reads |bound| >= 1e19 as "no bound".
constexpr double kNoBound = 2e19;

double ipoptBound(double b) { return std::isfinite(b) ? b : (b > 0 ? kNoBound : -kNoBound); }

} // namespace

TrajectoryNlp::TrajectoryNlp(NlpSetup setup, Deadline deadline)
    : setup_(std::move(setup)), deadline_(deadline), structure_(analyseModel(*setup_.model)) {
  n_ = setup_.model->stateDim();
  m_ = setup_.model->controlDim();
  wd_ = setup_.model->workspaceDim();
  const int T = setup_.steps;
  nz_ = (T + 1) * n_ + T * m_ + 1;
  goalRow_ = T * n_;
  obstacleRow0_ = goalRow_ + 1;
  clearanceRow0_ = obstacleRow0_ + static_cast<int>(setup_.obstacleRows.size());
  angleRow0_ = clearanceRow0_ + static_cast<int>(setup_.clearanceRows.size());
  ng_ = angleRow0_ + T * static_cast<int>(setup_.model->angleLimits().size());
  buildStructure();
}

void TrajectoryNlp::buildStructure() {
  const int T = setup_.steps, nu = n_ + m_;
  // Jacobian: dynamics rows, the same entries at every step.
  dynEntries_.assign(static_cast<size_t>(n_), {});
  for (int i = 0; i < n_; ++i) {
    auto &e = dynEntries_[static_cast<size_t>(i)];
    for (int b = 0; b < n_; ++b)
      if (b == i || structure_.fx(i, b))
        e.push_back({Entry::State, b});
    e.push_back({Entry::Next, i});
    for (int c = 0; c < m_; ++c)
      if (structure_.fu(i, c))
        e.push_back({Entry::Control, c});
    e.push_back({Entry::Step, 0});
  }
  jacRow_.clear();
  jacCol_.clear();
  for (int k = 0; k < T; ++k)
    for (int i = 0; i < n_; ++i)
      for (const Entry &e : dynEntries_[static_cast<size_t>(i)]) {
        jacRow_.push_back(k * n_ + i);
        switch (e.kind) {
        case Entry::State:
          jacCol_.push_back(stateIndex(k) + e.index);
          break;
        case Entry::Next:
          jacCol_.push_back(stateIndex(k + 1) + e.index);
          break;
        case Entry::Control:
          jacCol_.push_back(controlIndex(k) + e.index);
          break;
        case Entry::Step:
          jacCol_.push_back(dtIndex());
          break;
        }
      }
  for (int i = 0; i < n_; ++i) {
    jacRow_.push_back(goalRow_);
    jacCol_.push_back(stateIndex(T) + i);
  }
  for (size_t r = 0; r < setup_.obstacleRows.size(); ++r) {
    const auto &row = setup_.obstacleRows[r];
    for (int a = 0; a < wd_; ++a) {
      jacRow_.push_back(obstacleRow0_ + static_cast<int>(r));
      jacCol_.push_back(stateIndex(row.knot) + a);
    }
    if (const int ang = discAngle(row.disc); ang >= 0) {
      jacRow_.push_back(obstacleRow0_ + static_cast<int>(r));
      jacCol_.push_back(stateIndex(row.knot) + ang);
    }
  }
  for (size_t r = 0; r < setup_.clearanceRows.size(); ++r) {
    const auto &row = setup_.clearanceRows[r];
    for (int a = 0; a < wd_; ++a) {
      jacRow_.push_back(clearanceRow0_ + static_cast<int>(r));
      jacCol_.push_back(stateIndex(row.knot) + a);
    }
    if (const int ang = discAngle(row.disc); ang >= 0) {
      jacRow_.push_back(clearanceRow0_ + static_cast<int>(r));
      jacCol_.push_back(stateIndex(row.knot) + ang);
    }
    jacRow_.push_back(clearanceRow0_ + static_cast<int>(r));
    jacCol_.push_back(dtIndex());
  }
  const auto limits = setup_.model->angleLimits();
  for (int k = 1; k <= T; ++k)
    for (size_t l = 0; l < limits.size(); ++l) {
      const int row = angleRow0_ + (k - 1) * static_cast<int>(limits.size()) + static_cast<int>(l);
      for (int c : {limits[l].a, limits[l].b}) {
        jacRow_.push_back(row);
        jacCol_.push_back(stateIndex(k) + c);
      }
    }

  // Hessian of the Lagrangian, lower triangle, deduplicated.
  std::unordered_map<long long, int> lookup;
  hessRow_.clear();
  hessCol_.clear();
  auto index = [&](int r, int c) {
    if (r < c)
      std::swap(r, c);
    const long long key = static_cast<long long>(r) * nz_ + c;
    auto [it, added] = lookup.try_emplace(key, static_cast<int>(hessRow_.size()));
    if (added) {
      hessRow_.push_back(r);
      hessCol_.push_back(c);
    }
    return it->second;
  };
  auto var = [&](int k, int a) { return a < n_ ? stateIndex(k) + a : controlIndex(k) + a - n_; };
  dynHessPairs_.clear();
  for (int a : structure_.nonlinear)
    for (int b : structure_.nonlinear)
      if (b <= a && structure_.hess(a, b))
        dynHessPairs_.push_back({a, b});
  dynDtCols_.clear();
  for (int b = 0; b < nu; ++b)
    if (b < n_ ? structure_.fx.col(b).any() : structure_.fu.col(b - n_).any())
      dynDtCols_.push_back(b);
  dynHess_.assign(static_cast<size_t>(T), {});
  dynDtHess_.assign(static_cast<size_t>(T), {});
  objHess_.assign(static_cast<size_t>(T), {});
  objDtHess_.assign(static_cast<size_t>(T), {});
  for (int k = 0; k < T; ++k) {
    for (auto [a, b] : dynHessPairs_)
      dynHess_[static_cast<size_t>(k)].push_back(index(var(k, a), var(k, b)));
    for (int b : dynDtCols_)
      dynDtHess_[static_cast<size_t>(k)].push_back(index(dtIndex(), var(k, b)));
    for (int c = 0; c < m_; ++c) {
      objHess_[static_cast<size_t>(k)].push_back(index(controlIndex(k) + c, controlIndex(k) + c));
      objDtHess_[static_cast<size_t>(k)].push_back(index(dtIndex(), controlIndex(k) + c));
    }
  }
  goalHess_.clear();
  for (int i = 0; i < n_; ++i)
    goalHess_.push_back(index(stateIndex(T) + i, stateIndex(T) + i));
  posHess_.assign(static_cast<size_t>(T + 1), {-1, -1, -1, -1, -1, -1});
  dtPosHess_.assign(static_cast<size_t>(T + 1), {-1, -1, -1});
  auto positionBlock = [&](int k) {
    auto &h = posHess_[static_cast<size_t>(k)];
    if (h[0] >= 0)
      return;
    int e = 0;
    for (int a = 0; a < wd_; ++a)
      for (int b = 0; b <= a; ++b)
        h[static_cast<size_t>(e++)] = index(stateIndex(k) + a, stateIndex(k) + b);
  };
  angleHess_.assign(setup_.obstacleRows.size(), {-1, -1, -1, -1});
  for (size_t r = 0; r < setup_.obstacleRows.size(); ++r) {
    const auto &row = setup_.obstacleRows[r];
    positionBlock(row.knot);
    if (const int ang = discAngle(row.disc); ang >= 0) {
      auto &h = angleHess_[r];
      for (int a = 0; a < wd_; ++a)
        h[static_cast<size_t>(a)] = index(stateIndex(row.knot) + ang, stateIndex(row.knot) + a);
      h[3] = index(stateIndex(row.knot) + ang, stateIndex(row.knot) + ang);
    }
  }
  clearanceAngleHess_.assign(setup_.clearanceRows.size(), {-1, -1, -1, -1, -1});
  for (size_t r = 0; r < setup_.clearanceRows.size(); ++r) {
    const auto &row = setup_.clearanceRows[r];
    positionBlock(row.knot);
    for (int a = 0; a < wd_; ++a)
      dtPosHess_[static_cast<size_t>(row.knot)][static_cast<size_t>(a)] = index(dtIndex(), stateIndex(row.knot) + a);
    if (const int ang = discAngle(row.disc); ang >= 0) {
      auto &h = clearanceAngleHess_[r];
      for (int a = 0; a < wd_; ++a)
        h[static_cast<size_t>(a)] = index(stateIndex(row.knot) + ang, stateIndex(row.knot) + a);
      h[3] = index(stateIndex(row.knot) + ang, stateIndex(row.knot) + ang);
      h[4] = index(dtIndex(), stateIndex(row.knot) + ang);
    }
  }
  dtdtHess_ = index(dtIndex(), dtIndex());
}

bool TrajectoryNlp::get_nlp_info(Ipopt::Index &n, Ipopt::Index &m, Ipopt::Index &nnz_jac_g, Ipopt::Index &nnz_h_lag,
                                 IndexStyleEnum &index_style) {
  n = nz_;
  m = ng_;
  nnz_jac_g = static_cast<Ipopt::Index>(jacRow_.size());
  nnz_h_lag = static_cast<Ipopt::Index>(hessRow_.size());
  index_style = C_STYLE;
  return true;
}

bool TrajectoryNlp::get_bounds_info(Ipopt::Index, Ipopt::Number *x_l, Ipopt::Number *x_u, Ipopt::Index,
                                    Ipopt::Number *g_l, Ipopt::Number *g_u) {
  const int T = setup_.steps;
  for (int i = 0; i < n_; ++i)
    x_l[i] = x_u[i] = setup_.start[i];
  for (int k = 1; k <= T; ++k)
    for (int i = 0; i < n_; ++i) {
      x_l[stateIndex(k) + i] = ipoptBound(setup_.stateLower[i]);
      x_u[stateIndex(k) + i] = ipoptBound(setup_.stateUpper[i]);
    }
  for (int i : setup_.zeroAtEnd)
    x_l[stateIndex(T) + i] = x_u[stateIndex(T) + i] = 0.0;
  const Model &mo = *setup_.model;
  for (int k = 0; k < T; ++k)
    for (int c = 0; c < m_; ++c) {
      x_l[controlIndex(k) + c] = ipoptBound(mo.controlLower()[c] / setup_.controlScale[c]);
      x_u[controlIndex(k) + c] = ipoptBound(mo.controlUpper()[c] / setup_.controlScale[c]);
    }
  x_l[dtIndex()] = setup_.dtMin;
  x_u[dtIndex()] = setup_.dtMax;
  for (int r = 0; r < goalRow_; ++r)
    g_l[r] = g_u[r] = 0.0;
  g_l[goalRow_] = -kNoBound;
  g_u[goalRow_] = setup_.goalRadius * setup_.goalRadius;
  for (size_t r = 0; r < setup_.obstacleRows.size(); ++r) {
    g_l[obstacleRow0_ + static_cast<int>(r)] = setup_.obstacleRows[r].minDistance;
    g_u[obstacleRow0_ + static_cast<int>(r)] = kNoBound;
  }
  for (size_t r = 0; r < setup_.clearanceRows.size(); ++r) {
    g_l[clearanceRow0_ + static_cast<int>(r)] = 0.0;
    g_u[clearanceRow0_ + static_cast<int>(r)] = kNoBound;
  }
  // x_k[a] - x_k[b] within the limit around the start's full turns (the angles are not wrapped
  // here), 1e-3 inside it so that the replayed trajectory passes the checker's exact bound.
  const auto limits = mo.angleLimits();
  for (int k = 1; k <= T; ++k)
    for (size_t l = 0; l < limits.size(); ++l) {
      const double raw = setup_.start[limits[l].a] - setup_.start[limits[l].b], turns = raw - wrapAngle(raw);
      const int row = angleRow0_ + (k - 1) * static_cast<int>(limits.size()) + static_cast<int>(l);
      g_l[row] = turns - limits[l].limit + 1e-3;
      g_u[row] = turns + limits[l].limit - 1e-3;
    }
  return true;
}

bool TrajectoryNlp::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number *x, bool, Ipopt::Number *,
                                       Ipopt::Number *, Ipopt::Index, bool, Ipopt::Number *) {
  if (init_x)
    std::copy(setup_.initial.begin(), setup_.initial.begin() + n, x);
  return true;
}

void TrajectoryNlp::finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number *x,
                                      const Ipopt::Number *, const Ipopt::Number *, Ipopt::Index, const Ipopt::Number *,
                                      const Ipopt::Number *, Ipopt::Number obj_value, const Ipopt::IpoptData *,
                                      Ipopt::IpoptCalculatedQuantities *) {
  return_ = status;
  objective_ = obj_value;
  solution_.assign(x, x + n);
}

bool TrajectoryNlp::intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number, Ipopt::Number,
                                          Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                                          Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData *,
                                          Ipopt::IpoptCalculatedQuantities *) {
  iterations_ = std::max(iterations_, static_cast<int>(iter));
  if (deadline_.expired()) {
    deadlineHit_ = true;
    return false;
  }
  return !(stop_ && stop_());
}

} // namespace karc::detail
