// The TNLP of the free-time trajectory optimisation (K-ARC Eq. 2); layout in trajectory_nlp.hpp.
#include "karc/engine/optimize/trajectory_nlp.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace karc::detail {

namespace {

/// IPOPT reads |bound| >= 1e19 as "no bound".
constexpr double kNoBound = 2e19;

double ipoptBound(double b) { return std::isfinite(b) ? b : (b > 0 ? kNoBound : -kNoBound); }

/// Signed distance from p (first wd coordinates) to an obstacle, with gradient and Hessian.
/// Outside a box it is the exact Euclidean distance |max(q, 0)| with q = |p - c| - h: C1 there,
/// its Hessian (diag(q > 0) - g g^T) / d jumps only where a face region meets an edge region.
/// Inside it is max_i q_i (exact too), so iterates inside an obstacle are pushed out through
/// the nearest face.
double obstacleDistance(const Obstacle &o, const Eigen::Vector3d &p, int wd, Eigen::Vector3d &grad,
                        Eigen::Matrix3d &hess) {
  grad.setZero();
  hess.setZero();
  if (o.type == Obstacle::Type::Sphere) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d.head(wd) = (p - o.center).head(wd);
    const double len = d.norm();
    if (len == 0.0) {
      grad[0] = 1.0;
      return -o.radius;
    }
    grad = d / len;
    hess.topLeftCorner(wd, wd) = (Eigen::MatrixXd::Identity(wd, wd) - grad.head(wd) * grad.head(wd).transpose()) / len;
    return len - o.radius;
  }
  Eigen::Vector3d q = Eigen::Vector3d::Constant(-1e300), sigma = Eigen::Vector3d::Ones();
  bool outside = false;
  for (int i = 0; i < wd; ++i) {
    sigma[i] = p[i] >= o.center[i] ? 1.0 : -1.0;
    q[i] = std::abs(p[i] - o.center[i]) - o.half[i];
    outside |= q[i] > 0.0;
  }
  if (!outside) {
    int best = 0;
    for (int i = 1; i < wd; ++i)
      if (q[i] > q[best])
        best = i;
    grad[best] = sigma[best];
    return q[best];
  }
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  for (int i = 0; i < wd; ++i)
    w[i] = std::max(q[i], 0.0);
  const double d = w.norm();
  for (int i = 0; i < wd; ++i)
    grad[i] = sigma[i] * w[i] / d;
  for (int i = 0; i < wd; ++i)
    for (int j = 0; j < wd; ++j)
      hess(i, j) = ((i == j && q[i] > 0.0) ? 1.0 : 0.0) - grad[i] * grad[j];
  hess /= d;
  return d;
}

/// Deterministic points in (0, 1) (additive recurrence with the golden ratio).
double samplePoint(int i) {
  const double g = 0.6180339887498949;
  return 0.05 + 0.9 * std::fmod(0.5 + g * (i + 1), 1.0);
}

double sampleIn(double lo, double hi, int i) {
  if (!std::isfinite(lo))
    lo = std::isfinite(hi) ? hi - 4.0 : -2.0;
  if (!std::isfinite(hi))
    hi = lo + 4.0;
  return lo + (hi - lo) * samplePoint(i);
}

} // namespace

ModelStructure analyseModel(const Model &model) {
  const int n = model.stateDim(), m = model.controlDim(), nu = n + m;
  ModelStructure s;
  s.fx.setConstant(n, n, false);
  s.fu.setConstant(n, m, false);
  s.hess.setConstant(nu, nu, false);
  Eigen::Matrix<bool, Eigen::Dynamic, 1> nonlinear = Eigen::Matrix<bool, Eigen::Dynamic, 1>::Constant(nu, false);
  Mat fx, fu, fxp, fup, fxm, fum;
  int counter = 0;
  for (int sample = 0; sample < 4; ++sample) {
    Vec z(nu);
    for (int i = 0; i < n; ++i)
      z[i] = sampleIn(std::max(model.stateLower()[i], -std::numbers::pi),
                      std::min(model.stateUpper()[i], std::numbers::pi), counter++);
    for (int i = 0; i < m; ++i)
      z[n + i] = sampleIn(model.controlLower()[i], model.controlUpper()[i], counter++);
    model.jacobians(z.head(n), z.tail(m), fx, fu);
    s.fx = s.fx.array() || (fx.array() != 0.0);
    s.fu = s.fu.array() || (fu.array() != 0.0);
    // Exact comparison: an entry of [fx fu] that does not depend on z_j is recomputed bit for bit.
    for (int j = 0; j < nu; ++j) {
      Vec zp = z, zm = z;
      zp[j] += 0.37;
      zm[j] -= 0.29;
      model.jacobians(zp.head(n), zp.tail(m), fxp, fup);
      model.jacobians(zm.head(n), zm.tail(m), fxm, fum);
      for (int i = 0; i < n; ++i)
        for (int b = 0; b < nu; ++b) {
          const double a1 = b < n ? fxp(i, b) : fup(i, b - n), a2 = b < n ? fxm(i, b) : fum(i, b - n);
          if (a1 != a2) {
            s.hess(b, j) = s.hess(j, b) = true;
            nonlinear[j] = nonlinear[b] = true;
          }
        }
    }
  }
  for (int j = 0; j < nu; ++j)
    if (nonlinear[j])
      s.nonlinear.push_back(j);
  return s;
}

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
    if (const int ang = rowAngle(row); ang >= 0) {
      jacRow_.push_back(obstacleRow0_ + static_cast<int>(r));
      jacCol_.push_back(stateIndex(row.knot) + ang);
    }
  }
  for (size_t r = 0; r < setup_.clearanceRows.size(); ++r) {
    for (int a = 0; a < wd_; ++a) {
      jacRow_.push_back(clearanceRow0_ + static_cast<int>(r));
      jacCol_.push_back(stateIndex(setup_.clearanceRows[r].knot) + a);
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
    if (const int ang = rowAngle(row); ang >= 0) {
      auto &h = angleHess_[r];
      for (int a = 0; a < wd_; ++a)
        h[static_cast<size_t>(a)] = index(stateIndex(row.knot) + ang, stateIndex(row.knot) + a);
      h[3] = index(stateIndex(row.knot) + ang, stateIndex(row.knot) + ang);
    }
  }
  for (const auto &r : setup_.clearanceRows) {
    positionBlock(r.knot);
    for (int a = 0; a < wd_; ++a)
      dtPosHess_[static_cast<size_t>(r.knot)][static_cast<size_t>(a)] = index(dtIndex(), stateIndex(r.knot) + a);
  }
  dtdtHess_ = index(dtIndex(), dtIndex());
}

Vec TrajectoryNlp::state(const double *z, int k) const { return Eigen::Map<const Vec>(z + stateIndex(k), n_); }

Vec TrajectoryNlp::control(const double *z, int k) const {
  return Eigen::Map<const Vec>(z + controlIndex(k), m_).cwiseProduct(setup_.controlScale);
}

Eigen::Vector3d TrajectoryNlp::position(const double *z, int k) const {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int a = 0; a < wd_; ++a)
    p[a] = z[stateIndex(k) + a];
  return p;
}

int TrajectoryNlp::rowAngle(const ObstacleRow &row) const {
  if (row.disc < 0)
    return -1;
  const FootprintPart &d = setup_.discs[static_cast<size_t>(row.disc)];
  return d.angle >= 0 && !d.offset.isZero(0.0) ? d.angle : -1;
}

TrajectoryNlp::DiscPoint TrajectoryNlp::discPoint(const double *z, const ObstacleRow &row) const {
  DiscPoint out;
  out.q = position(z, row.knot);
  out.t.setZero();
  out.r.setZero();
  if (row.disc < 0)
    return out;
  const FootprintPart &d = setup_.discs[static_cast<size_t>(row.disc)];
  const double a = d.angle >= 0 ? z[stateIndex(row.knot) + d.angle] : 0.0;
  const double c = std::cos(a), s = std::sin(a);
  out.r.head<2>() = Eigen::Vector2d(c * d.offset.x() - s * d.offset.y(), s * d.offset.x() + c * d.offset.y());
  out.q += out.r;
  out.angle = rowAngle(row);
  if (out.angle >= 0)
    out.t.head<2>() = Eigen::Vector2d(-out.r.y(), out.r.x());
  return out;
}

void TrajectoryNlp::clearanceCentre(const ClearanceRow &r, double dt, Eigen::Vector3d &c, Eigen::Vector3d &w) const {
  w.setZero();
  if (r.motion < 0) {
    c = r.point;
    return;
  }
  const Motion &mo = (*setup_.motions)[static_cast<size_t>(r.motion)];
  const double t = setup_.t0 + r.knot * dt;
  c = mo.at(t);
  if (t <= mo.times.front() || t >= mo.times.back())
    return;
  // The segment Motion::at interpolates on; d/dt of the centre is its velocity.
  const auto it = std::upper_bound(mo.times.begin(), mo.times.end(), t);
  const size_t j = static_cast<size_t>(it - mo.times.begin());
  const double span = mo.times[j] - mo.times[j - 1];
  if (span > 0.0)
    w = (mo.pos[j] - mo.pos[j - 1]) / span;
}

double clearanceNeed(const ClearanceRow &r, double dt) {
  return std::sqrt(r.base * r.base + r.rate * r.rate * dt * dt);
}

TrajectoryNlp::Clearance TrajectoryNlp::clearance(const ClearanceRow &r, const Eigen::Vector3d &p, double dt) const {
  // g = |p - c(dt)| - need(dt), need = sqrt(base^2 + rate^2 dt^2), dc/ddt = k w. The distance
  // (not its square) keeps a unit gradient however deep a warm start sits inside the disc.
  Eigen::Vector3d c, w;
  clearanceCentre(r, dt, c, w);
  const Eigen::Vector3d d = p - c, kw = r.knot * w;
  const double len = d.norm();
  const double need = clearanceNeed(r, dt);
  const double needD = r.rate * r.rate * dt / need, needDD = r.rate * r.rate * r.base * r.base / (need * need * need);
  Clearance out;
  out.value = len - need;
  out.dp.setZero();
  out.hpp.setZero();
  out.hpdt.setZero();
  if (len > 1e-9) {
    out.dp = d / len;
    for (int a = 0; a < wd_; ++a)
      for (int b = 0; b < wd_; ++b)
        out.hpp(a, b) = ((a == b ? 1.0 : 0.0) - out.dp[a] * out.dp[b]) / len;
  } else {
    out.dp[0] = 1.0; // at the centre any direction leads out
  }
  out.ddt = -out.dp.dot(kw) - needD;
  out.hpdt = -out.hpp * kw;
  out.hdtdt = kw.dot(out.hpp * kw) - needDD;
  return out;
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

bool TrajectoryNlp::eval_f(Ipopt::Index, const Ipopt::Number *x, bool, Ipopt::Number &obj_value) {
  const int T = setup_.steps;
  double effort = 0.0;
  for (int j = controlIndex(0); j < controlIndex(0) + T * m_; ++j)
    effort += x[j] * x[j];
  obj_value = x[dtIndex()] * (T + setup_.beta * effort);
  return true;
}

bool TrajectoryNlp::eval_grad_f(Ipopt::Index n, const Ipopt::Number *x, bool, Ipopt::Number *grad_f) {
  const int T = setup_.steps;
  std::fill(grad_f, grad_f + n, 0.0);
  const double dt = x[dtIndex()];
  double effort = 0.0;
  for (int j = controlIndex(0); j < controlIndex(0) + T * m_; ++j) {
    grad_f[j] = 2.0 * setup_.beta * dt * x[j];
    effort += x[j] * x[j];
  }
  grad_f[dtIndex()] = T + setup_.beta * effort;
  return true;
}

bool TrajectoryNlp::eval_g(Ipopt::Index, const Ipopt::Number *x, bool, Ipopt::Index, Ipopt::Number *g) {
  const Model &mo = *setup_.model;
  const int T = setup_.steps;
  const double dt = x[dtIndex()];
  for (int k = 0; k < T; ++k) {
    const Vec xk = state(x, k);
    const Vec f = mo.dynamics(xk, control(x, k));
    for (int i = 0; i < n_; ++i)
      g[k * n_ + i] = x[stateIndex(k + 1) + i] - xk[i] - f[i] * dt;
  }
  g[goalRow_] = (state(x, T) - setup_.goal).squaredNorm();
  Eigen::Vector3d grad;
  Eigen::Matrix3d hess;
  for (size_t r = 0; r < setup_.obstacleRows.size(); ++r) {
    const auto &row = setup_.obstacleRows[r];
    g[obstacleRow0_ + static_cast<int>(r)] =
        obstacleDistance((*setup_.obstacles)[static_cast<size_t>(row.obstacle)], discPoint(x, row).q, wd_, grad, hess);
  }
  for (size_t r = 0; r < setup_.clearanceRows.size(); ++r) {
    const auto &row = setup_.clearanceRows[r];
    g[clearanceRow0_ + static_cast<int>(r)] = clearance(row, position(x, row.knot), dt).value;
  }
  int row = angleRow0_;
  for (int k = 1; k <= T; ++k)
    for (const AngleLimit &l : mo.angleLimits())
      g[row++] = x[stateIndex(k) + l.a] - x[stateIndex(k) + l.b];
  return true;
}

bool TrajectoryNlp::eval_jac_g(Ipopt::Index, const Ipopt::Number *x, bool, Ipopt::Index, Ipopt::Index,
                               Ipopt::Index *iRow, Ipopt::Index *jCol, Ipopt::Number *values) {
  if (values == nullptr) {
    std::copy(jacRow_.begin(), jacRow_.end(), iRow);
    std::copy(jacCol_.begin(), jacCol_.end(), jCol);
    return true;
  }
  const Model &mo = *setup_.model;
  const int T = setup_.steps;
  const double dt = x[dtIndex()];
  Mat fx, fu;
  size_t e = 0;
  for (int k = 0; k < T; ++k) {
    const Vec xk = state(x, k), uk = control(x, k);
    const Vec f = mo.dynamics(xk, uk);
    mo.jacobians(xk, uk, fx, fu);
    for (int i = 0; i < n_; ++i)
      for (const Entry &en : dynEntries_[static_cast<size_t>(i)]) {
        switch (en.kind) {
        case Entry::State: // d/dx_k = -(I + fx dt)
          values[e++] = -((en.index == i ? 1.0 : 0.0) + fx(i, en.index) * dt);
          break;
        case Entry::Next:
          values[e++] = 1.0;
          break;
        case Entry::Control: // d/dv_k = -fu S dt
          values[e++] = -fu(i, en.index) * setup_.controlScale[en.index] * dt;
          break;
        case Entry::Step:
          values[e++] = -f[i];
          break;
        }
      }
  }
  const Vec dT = state(x, T) - setup_.goal;
  for (int i = 0; i < n_; ++i)
    values[e++] = 2.0 * dT[i];
  Eigen::Vector3d grad;
  Eigen::Matrix3d hess;
  for (const auto &row : setup_.obstacleRows) {
    const DiscPoint dp = discPoint(x, row);
    obstacleDistance((*setup_.obstacles)[static_cast<size_t>(row.obstacle)], dp.q, wd_, grad, hess);
    for (int a = 0; a < wd_; ++a)
      values[e++] = grad[a];
    if (dp.angle >= 0)
      values[e++] = grad.dot(dp.t);
  }
  for (const auto &row : setup_.clearanceRows) {
    const Clearance cl = clearance(row, position(x, row.knot), dt);
    for (int a = 0; a < wd_; ++a)
      values[e++] = cl.dp[a];
    values[e++] = cl.ddt;
  }
  for (int k = 1; k <= T; ++k)
    for (size_t l = 0; l < mo.angleLimits().size(); ++l) {
      values[e++] = 1.0;
      values[e++] = -1.0;
    }
  return true;
}

bool TrajectoryNlp::eval_h(Ipopt::Index, const Ipopt::Number *x, bool, Ipopt::Number obj_factor, Ipopt::Index,
                           const Ipopt::Number *lambda, bool, Ipopt::Index nele_hess, Ipopt::Index *iRow,
                           Ipopt::Index *jCol, Ipopt::Number *values) {
  if (values == nullptr) {
    std::copy(hessRow_.begin(), hessRow_.end(), iRow);
    std::copy(hessCol_.begin(), hessCol_.end(), jCol);
    return true;
  }
  std::fill(values, values + nele_hess, 0.0);
  const Model &mo = *setup_.model;
  const int T = setup_.steps, nu = n_ + m_;
  const double dt = x[dtIndex()];
  const Vec &S = setup_.controlScale;
  for (int k = 0; k < T; ++k)
    for (int c = 0; c < m_; ++c) {
      values[objHess_[static_cast<size_t>(k)][static_cast<size_t>(c)]] += obj_factor * 2.0 * setup_.beta * dt;
      values[objDtHess_[static_cast<size_t>(k)][static_cast<size_t>(c)]] +=
          obj_factor * 2.0 * setup_.beta * x[controlIndex(k) + c];
    }

  // Dynamics: lambda^T (x_{k+1} - x_k - f dt) has Hessian -dt d2(lambda^T f) in (x, v) and
  // -(J^T lambda) in the (dt, (x, v)) row; d2(lambda^T f) by central differences of the
  // analytic J^T lambda along the directions f is nonlinear in.
  Mat fx, fu;
  Vec z(nu), col(nu);
  std::vector<Vec> cols(static_cast<size_t>(nu));
  auto gradient = [&](const Vec &zz, const Eigen::Map<const Vec> &lam) {
    mo.jacobians(zz.head(n_), zz.tail(m_).cwiseProduct(S), fx, fu);
    Vec gr(nu);
    gr.head(n_) = fx.transpose() * lam;
    gr.tail(m_) = (fu.transpose() * lam).cwiseProduct(S);
    return gr;
  };
  for (int k = 0; k < T; ++k) {
    const Eigen::Map<const Vec> lam(lambda + k * n_, n_);
    z.head(n_) = Eigen::Map<const Vec>(x + stateIndex(k), n_);
    z.tail(m_) = Eigen::Map<const Vec>(x + controlIndex(k), m_);
    const Vec g0 = gradient(z, lam);
    const auto &dth = dynDtHess_[static_cast<size_t>(k)];
    for (size_t j = 0; j < dynDtCols_.size(); ++j)
      values[dth[j]] -= g0[dynDtCols_[j]];
    for (int a : structure_.nonlinear) {
      const double h = 1e-5 * std::max(1.0, std::abs(z[a]));
      Vec zp = z, zm = z;
      zp[a] += h;
      zm[a] -= h;
      cols[static_cast<size_t>(a)] = (gradient(zp, lam) - gradient(zm, lam)) / (zp[a] - zm[a]);
    }
    const auto &dh = dynHess_[static_cast<size_t>(k)];
    for (size_t p = 0; p < dynHessPairs_.size(); ++p) {
      const auto [a, b] = dynHessPairs_[p];
      const double hab = 0.5 * (cols[static_cast<size_t>(a)][b] + cols[static_cast<size_t>(b)][a]);
      values[dh[p]] -= dt * hab;
    }
  }

  const double lg = lambda[goalRow_];
  for (int i = 0; i < n_; ++i)
    values[goalHess_[static_cast<size_t>(i)]] += 2.0 * lg;

  auto addPosition = [&](int k, const Eigen::Matrix3d &H) {
    const auto &h = posHess_[static_cast<size_t>(k)];
    int e = 0;
    for (int a = 0; a < wd_; ++a)
      for (int b = 0; b <= a; ++b)
        values[h[static_cast<size_t>(e++)]] += H(a, b);
  };
  Eigen::Vector3d grad;
  Eigen::Matrix3d hess;
  for (size_t r = 0; r < setup_.obstacleRows.size(); ++r) {
    const auto &row = setup_.obstacleRows[r];
    const DiscPoint dp = discPoint(x, row);
    obstacleDistance((*setup_.obstacles)[static_cast<size_t>(row.obstacle)], dp.q, wd_, grad, hess);
    const double l = lambda[obstacleRow0_ + static_cast<int>(r)];
    addPosition(row.knot, l * hess);
    if (dp.angle >= 0) {
      // q = p + R(a) o: d2/dp da = H t, d2/da2 = t^T H t - g . R(a) o.
      const auto &h = angleHess_[r];
      const Eigen::Vector3d ht = hess * dp.t;
      for (int a = 0; a < wd_; ++a)
        values[h[static_cast<size_t>(a)]] += l * ht[a];
      values[h[3]] += l * (dp.t.dot(ht) - grad.dot(dp.r));
    }
  }
  for (size_t r = 0; r < setup_.clearanceRows.size(); ++r) {
    const auto &row = setup_.clearanceRows[r];
    const double l = lambda[clearanceRow0_ + static_cast<int>(r)];
    const Clearance cl = clearance(row, position(x, row.knot), dt);
    addPosition(row.knot, l * cl.hpp);
    const auto &dp = dtPosHess_[static_cast<size_t>(row.knot)];
    for (int a = 0; a < wd_; ++a)
      values[dp[static_cast<size_t>(a)]] += l * cl.hpdt[a];
    values[dtdtHess_] += l * cl.hdtdt;
  }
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
  return true;
}

} // namespace karc::detail
