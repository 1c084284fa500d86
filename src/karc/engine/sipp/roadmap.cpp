#include "karc/engine/sipp/roadmap.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace karc {

int Roadmap::addVertex(const Vec &x) {
  vertices_.push_back(x);
  out_.emplace_back();
  return static_cast<int>(vertices_.size()) - 1;
}

int Roadmap::addEdge(int from, int to, Trajectory motion) {
  const int n = static_cast<int>(vertices_.size());
  if (from < 0 || from >= n || to < 0 || to >= n)
    throw std::invalid_argument("roadmap edge " + std::to_string(from) + "->" + std::to_string(to) +
                                ": no such vertex");
  const std::string name = "roadmap edge " + std::to_string(from) + "->" + std::to_string(to);
  if (motion.states.empty() || motion.actions.size() + 1 != motion.states.size() ||
      motion.durations.size() != motion.actions.size())
    throw std::invalid_argument(name + ": needs T+1 states, T actions and T durations");
  if (motion.states.front().size() != vertex(from).size() || motion.states.front() != vertex(from))
    throw std::invalid_argument(name + ": does not start at its source vertex");
  for (size_t k = 0; k < motion.actions.size(); ++k) {
    const double dt = motion.durations[k];
    if (!(dt > 0.0 && dt <= kMaxStepDuration + 1e-12))
      throw std::invalid_argument(name + ": step duration outside (0, 0.1]");
    if (model_->step(motion.states[k], motion.actions[k], dt) != motion.states[k + 1])
      throw std::invalid_argument(name + ": states are not the Euler steps of its controls");
  }
  if (!(model_->distance(motion.states.back(), vertex(to)) <= kRoadmapTolerance))
    throw std::invalid_argument(name + ": does not end at its target vertex");
  RoadmapEdge e;
  e.from = from;
  e.to = to;
  e.duration = motion.duration();
  for (const auto &x : motion.states)
    e.bounds.extend(model_->position(x));
  e.motion = std::move(motion);
  edges_.push_back(std::move(e));
  out_[static_cast<size_t>(from)].push_back(static_cast<int>(edges_.size()) - 1);
  return static_cast<int>(edges_.size()) - 1;
}

Trajectory integrateControls(const Model &model, const Vec &x0, const std::vector<Vec> &controls,
                             const std::vector<double> &durations) {
  if (controls.size() != durations.size())
    throw std::invalid_argument("integrateControls: one duration per control");
  Trajectory t;
  t.states.reserve(controls.size() + 1);
  t.states.push_back(x0);
  for (size_t k = 0; k < controls.size(); ++k)
    t.push(model, controls[k], durations[k]);
  return t;
}

bool motionIsFree(const Environment &env, const Model &model, double radius, const Trajectory &motion) {
  for (const auto &x : motion.states)
    if (!env.inside(model.position(x)))
      return false;
  if (motion.states.size() == 1)
    return env.collidingObstacle(model.position(motion.states.front()), radius) < 0;
  for (size_t k = 0; k + 1 < motion.states.size(); ++k)
    if (env.collidingObstacle(model.position(motion.states[k]), model.position(motion.states[k + 1]), radius) >= 0)
      return false;
  return true;
}

Roadmap buildRoadmap(const Environment &env, const Model &model, double radius, const std::vector<Vec> &states,
                     const std::vector<RoadmapMotion> &motions) {
  Roadmap rm(model);
  for (const auto &x : states)
    rm.addVertex(x);
  for (const auto &m : motions) {
    if (m.from < 0 || m.from >= static_cast<int>(states.size()))
      throw std::invalid_argument("roadmap motion from " + std::to_string(m.from) + ": no such state");
    Trajectory t = integrateControls(model, states[static_cast<size_t>(m.from)], m.controls, m.durations);
    if (motionIsFree(env, model, radius, t))
      rm.addEdge(m.from, m.to, std::move(t));
  }
  return rm;
}

namespace {

constexpr double kEighth = std::numbers::pi / 4;

/// Controls and step durations of one motion primitive.
struct Primitive {
  int di = 0, dj = 0, dk = 0; ///< grid cells and eighth turns it moves by
  std::vector<Vec> controls;
  std::vector<double> durations;
};

Vec control(double v, double w) {
  Vec u(2);
  u << v, w;
  return u;
}

/// n equal steps of at most kMaxStepDuration covering `total` seconds.
int stepsFor(double total) { return std::max(1, static_cast<int>(std::ceil(total / kMaxStepDuration - 1e-9))); }

/// Turn in place by `delta` at the largest turn rate.
void appendTurn(Primitive &p, double delta, double wmax) {
  if (std::abs(delta) < 1e-12)
    return;
  const double total = std::abs(delta) / wmax;
  const int n = stepsFor(total);
  for (int k = 0; k < n; ++k) {
    p.controls.push_back(control(0.0, delta / total));
    p.durations.push_back(total / n);
  }
}

/// Drive `length` metres straight (backwards when negative) at the largest speed.
void appendStraight(Primitive &p, double length, double vmax) {
  if (std::abs(length) < 1e-12)
    return;
  const double total = std::abs(length) / vmax;
  const int n = stepsFor(total);
  for (int k = 0; k < n; ++k) {
    p.controls.push_back(control(length / total, 0.0));
    p.durations.push_back(total / n);
  }
}

/// Forward arc from heading theta turning by delta and displacing the centre by d: a
/// constant turn rate, and the per-step speeds of least norm for which the Euler steps add
/// up to d exactly (two linear equations in the speeds). Slower turns until they are in
/// [0, vmax].
void appendArc(Primitive &p, double theta, double delta, const Eigen::Vector2d &d, double vmax, double wmax) {
  for (double total = std::abs(delta) / wmax; total < 100.0; total *= 1.2) {
    const int n = stepsFor(total);
    const double dt = total / n, w = delta / total;
    Eigen::MatrixXd a(2, n);
    double th = theta;
    for (int k = 0; k < n; ++k) {
      a(0, k) = dt * std::cos(th);
      a(1, k) = dt * std::sin(th);
      th += w * dt; // the same sum Model::step forms
    }
    const Eigen::VectorXd v = a.transpose() * (a * a.transpose()).ldlt().solve(d);
    if (v.minCoeff() < 0.0 || v.maxCoeff() > vmax)
      continue;
    for (int k = 0; k < n; ++k) {
      p.controls.push_back(control(v[k], w));
      p.durations.push_back(dt);
    }
    return;
  }
  throw std::logic_error("lattice arc primitive has no feasible speeds");
}

bool isFirstOrderUnicycle(const Model &m) {
  if (m.stateDim() != 3 || m.controlDim() != 2 || m.workspaceDim() != 2)
    return false;
  Vec x(3), u(2);
  x << 0.3, -0.2, 0.7;
  u << 0.4, -0.3;
  Vec f(3);
  f << 0.4 * std::cos(0.7), 0.4 * std::sin(0.7), -0.3;
  return (m.dynamics(x, u) - f).norm() < 1e-12;
}

} // namespace

Roadmap buildUnicycleLattice(const Environment &env, const RobotQuery &q, const LatticeOptions &opt) {
  const Model &model = *q.model;
  if (!isFirstOrderUnicycle(model))
    throw std::invalid_argument("unicycle lattice: model " + model.name() + " is not a first-order unicycle");
  const double vmax = std::min(model.controlUpper()[0], -model.controlLower()[0]);
  const double wmax = std::min(model.controlUpper()[1], -model.controlLower()[1]);
  const double h = opt.cell;
  if (!(h > 0.0) || !(vmax > 0.0) || !(wmax > 0.0))
    throw std::invalid_argument("unicycle lattice: needs a positive cell size, speed and turn rate");

  // Grid frame: origin at the start, turned by phi so that the start heading is direction ks.
  const Eigen::Vector2d origin = q.start.head<2>();
  const double theta0 = q.start[2];
  const int ks = static_cast<int>(std::lround(theta0 / kEighth));
  const double phi = theta0 - ks * kEighth;
  const Eigen::Rotation2Dd rot(phi);
  auto position = [&](int i, int j) -> Eigen::Vector2d { return origin + rot * Eigen::Vector2d(i * h, j * h); };

  // Grid index ranges covering the workspace.
  int ilo = 0, ihi = 0, jlo = 0, jhi = 0;
  {
    double clo[2] = {1e300, 1e300}, chi[2] = {-1e300, -1e300};
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector2d w((c & 1) ? env.max.x() : env.min.x(), (c & 2) ? env.max.y() : env.min.y());
      const Eigen::Vector2d g = rot.inverse() * (w - origin) / h;
      for (int a = 0; a < 2; ++a) {
        clo[a] = std::min(clo[a], g[a]);
        chi[a] = std::max(chi[a], g[a]);
      }
    }
    ilo = std::min(0, static_cast<int>(std::floor(clo[0])));
    ihi = std::max(0, static_cast<int>(std::ceil(chi[0])));
    jlo = std::min(0, static_cast<int>(std::floor(clo[1])));
    jhi = std::max(0, static_cast<int>(std::ceil(chi[1])));
  }
  const int ni = ihi - ilo + 1, nj = jhi - jlo + 1;
  auto heading = [&](int k) { return k == 0 ? theta0 : wrapAngle(theta0 + k * kEighth); };
  auto slot = [&](int i, int j, int k) {
    return (static_cast<size_t>(i - ilo) * static_cast<size_t>(nj) + static_cast<size_t>(j - jlo)) * 8 +
           static_cast<size_t>(k);
  };

  Roadmap rm(model);
  std::vector<int> index(static_cast<size_t>(ni) * static_cast<size_t>(nj) * 8, -1);
  index[slot(0, 0, 0)] = rm.addVertex(q.start);
  for (int i = ilo; i <= ihi; ++i)
    for (int j = jlo; j <= jhi; ++j) {
      const Eigen::Vector2d p = position(i, j);
      const Eigen::Vector3d p3(p.x(), p.y(), 0.0);
      if (!env.inside(p3) || env.collidingObstacle(p3, q.radius) >= 0)
        continue;
      for (int k = 0; k < 8; ++k)
        if (index[slot(i, j, k)] < 0)
          index[slot(i, j, k)] = rm.addVertex(model.restState(p3, heading(k)));
    }

  // Primitives for each heading k; the cell offsets are those of grid direction (k + ks) mod 8,
  // from the tables for direction 0 (axis) and 1 (diagonal) turned by quarter turns.
  static const int kTable[2][4][3] = {{{1, 0, 0}, {-1, 0, 0}, {2, 1, 1}, {2, -1, -1}},
                                      {{1, 1, 0}, {-1, -1, 0}, {1, 2, 1}, {2, 1, -1}}};
  std::vector<std::vector<Primitive>> prims(8);
  for (int k = 0; k < 8; ++k) {
    const int m = ((k + ks) % 8 + 8) % 8;
    for (const auto &row : kTable[m % 2]) {
      Primitive p;
      p.di = row[0];
      p.dj = row[1];
      p.dk = row[2];
      for (int r = 0; r < m / 2; ++r)
        p = Primitive{-p.dj, p.di, p.dk, {}, {}};
      const Eigen::Vector2d d = rot * Eigen::Vector2d(p.di * h, p.dj * h);
      if (p.dk == 0)
        appendStraight(p, row[0] > 0 ? d.norm() : -d.norm(), vmax);
      else
        appendArc(p, heading(k), p.dk * kEighth, d, vmax, wmax);
      prims[static_cast<size_t>(k)].push_back(std::move(p));
    }
    for (int dk : {1, -1}) {
      Primitive p;
      p.dk = dk;
      appendTurn(p, dk * kEighth, wmax);
      prims[static_cast<size_t>(k)].push_back(std::move(p));
    }
  }

  const size_t latticeVertices = rm.numVertices();
  for (int i = ilo; i <= ihi; ++i)
    for (int j = jlo; j <= jhi; ++j)
      for (int k = 0; k < 8; ++k) {
        const int from = index[slot(i, j, k)];
        if (from < 0)
          continue;
        for (const auto &p : prims[static_cast<size_t>(k)]) {
          const int ti = i + p.di, tj = j + p.dj, tk = ((k + p.dk) % 8 + 8) % 8;
          if (ti < ilo || ti > ihi || tj < jlo || tj > jhi)
            continue;
          const int to = index[slot(ti, tj, tk)];
          if (to < 0)
            continue;
          Trajectory t = integrateControls(model, rm.vertex(from), p.controls, p.durations);
          if (motionIsFree(env, model, q.radius, t))
            rm.addEdge(from, to, std::move(t));
        }
      }

  // The goal, reached by turn-straight-turn from nearby lattice states.
  const Eigen::Vector3d goalPos = model.position(q.goal);
  if (env.inside(goalPos) && env.collidingObstacle(goalPos, q.radius) < 0) {
    const int goal = rm.addVertex(q.goal);
    for (size_t v = 0; v < latticeVertices; ++v) {
      const Vec &x = rm.vertex(static_cast<int>(v));
      const Eigen::Vector2d d = q.goal.head<2>() - x.head<2>();
      if (d.norm() > opt.goalRadius || model.distance(x, q.goal) <= 1e-12)
        continue;
      Primitive p;
      double th = x[2];
      if (d.norm() >= 1e-12) {
        const double alpha = std::atan2(d.y(), d.x());
        const double fwd = std::abs(wrapAngle(alpha - th)) + std::abs(wrapAngle(q.goal[2] - alpha));
        const double bwd = std::abs(wrapAngle(alpha + std::numbers::pi - th)) +
                           std::abs(wrapAngle(q.goal[2] - alpha - std::numbers::pi));
        appendTurn(p, wrapAngle((fwd <= bwd ? alpha : alpha + std::numbers::pi) - th), wmax);
        for (const auto &u : p.controls)
          th += u[1] * p.durations[0];
        appendStraight(p, fwd <= bwd ? d.norm() : -d.norm(), vmax);
      }
      appendTurn(p, wrapAngle(q.goal[2] - th), wmax);
      Trajectory t = integrateControls(model, x, p.controls, p.durations);
      if (model.distance(t.states.back(), q.goal) <= kRoadmapTolerance && motionIsFree(env, model, q.radius, t))
        rm.addEdge(static_cast<int>(v), goal, std::move(t));
    }
  }
  return rm;
}

} // namespace karc
