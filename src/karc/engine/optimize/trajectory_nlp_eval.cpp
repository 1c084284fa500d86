// The TNLP's function evaluations (trajectory_nlp.hpp): objective, constraints, their sparse
// Jacobian and the Hessian of the Lagrangian, and the clearance geometry they share.
#include "karc/engine/optimize/trajectory_nlp.hpp"

#include <algorithm>
#include <cmath>

namespace karc::detail {

namespace {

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

} // namespace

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

int TrajectoryNlp::discAngle(int disc) const {
  if (disc < 0)
    return -1;
  const FootprintPart &d = setup_.discs[static_cast<size_t>(disc)];
  return d.angle >= 0 && !d.offset.isZero(0.0) ? d.angle : -1;
}

TrajectoryNlp::DiscPoint TrajectoryNlp::discPoint(const double *z, int knot, int disc) const {
  DiscPoint out;
  out.q = position(z, knot);
  out.t.setZero();
  out.r.setZero();
  if (disc < 0)
    return out;
  const FootprintPart &d = setup_.discs[static_cast<size_t>(disc)];
  const double a = d.angle >= 0 ? z[stateIndex(knot) + d.angle] : 0.0;
  const double c = std::cos(a), s = std::sin(a);
  out.r.head<2>() = Eigen::Vector2d(c * d.offset.x() - s * d.offset.y(), s * d.offset.x() + c * d.offset.y());
  out.q += out.r;
  out.angle = discAngle(disc);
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

TrajectoryNlp::Clearance TrajectoryNlp::clearance(const ClearanceRow &r, const Eigen::Vector3d &q, double dt) const {
  // g = |q - c(dt)| - need(dt), need = sqrt(base^2 + rate^2 dt^2), dc/ddt = k w. The distance
  // (not its square) keeps a unit gradient however deep a warm start sits inside the disc.
  Eigen::Vector3d c, w;
  clearanceCentre(r, dt, c, w);
  const Eigen::Vector3d d = q - c, kw = r.knot * w;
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
    g[obstacleRow0_ + static_cast<int>(r)] = obstacleDistance((*setup_.obstacles)[static_cast<size_t>(row.obstacle)],
                                                              discPoint(x, row.knot, row.disc).q, wd_, grad, hess);
  }
  for (size_t r = 0; r < setup_.clearanceRows.size(); ++r) {
    const auto &row = setup_.clearanceRows[r];
    g[clearanceRow0_ + static_cast<int>(r)] = clearance(row, discPoint(x, row.knot, row.disc).q, dt).value;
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
    const DiscPoint dp = discPoint(x, row.knot, row.disc);
    obstacleDistance((*setup_.obstacles)[static_cast<size_t>(row.obstacle)], dp.q, wd_, grad, hess);
    for (int a = 0; a < wd_; ++a)
      values[e++] = grad[a];
    if (dp.angle >= 0)
      values[e++] = grad.dot(dp.t);
  }
  for (const auto &row : setup_.clearanceRows) {
    const DiscPoint dp = discPoint(x, row.knot, row.disc);
    const Clearance cl = clearance(row, dp.q, dt);
    for (int a = 0; a < wd_; ++a)
      values[e++] = cl.dp[a];
    if (dp.angle >= 0)
      values[e++] = cl.dp.dot(dp.t);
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
    const DiscPoint dp = discPoint(x, row.knot, row.disc);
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
    const DiscPoint q = discPoint(x, row.knot, row.disc);
    const Clearance cl = clearance(row, q.q, dt);
    addPosition(row.knot, l * cl.hpp);
    const auto &dp = dtPosHess_[static_cast<size_t>(row.knot)];
    for (int a = 0; a < wd_; ++a)
      values[dp[static_cast<size_t>(a)]] += l * cl.hpdt[a];
    values[dtdtHess_] += l * cl.hdtdt;
    if (q.angle >= 0) {
      // q = p + R(a) o as for the obstacle rows, and d2/da ddt = t . d(dg/dq)/ddt.
      const auto &h = clearanceAngleHess_[r];
      const Eigen::Vector3d ht = cl.hpp * q.t;
      for (int a = 0; a < wd_; ++a)
        values[h[static_cast<size_t>(a)]] += l * ht[a];
      values[h[3]] += l * (q.t.dot(ht) - cl.dp.dot(q.r));
      values[h[4]] += l * q.t.dot(cl.hpdt);
    }
  }
  return true;
}

} // namespace karc::detail
