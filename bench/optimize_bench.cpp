// optimizeTrajectory on 50-step segments (docs/optimizer.md): unicycle1 among five boxes,
// unicycle2 and the quadrotor, each alone and with one other robot crossing, warm-started
// from a straight, guide-like path at cruise speed, with IPOPT's exact Hessian (1) or L-BFGS
// (0). Counters: ok = success rate, iters = IPOPT iterations, mumps = share of the
// factorisations that fell back to MUMPS. BM_RandomProblems: the linear solvers compared,
// KktSolver (kkt:1) against IPOPT's MUMPS (kkt:0), over random problems of every model.
#include "karc/engine/optimize/optimizer.hpp"
#include "karc/engine/optimize/trajectory_nlp.hpp"

#include "worlds.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <deque>
#include <random>

namespace karc {
namespace {

using test::box;

Obstacle sphere(double x, double y, double z, double r) {
  Obstacle o;
  o.type = Obstacle::Type::Sphere;
  o.center = {x, y, z};
  o.radius = r;
  return o;
}

const Environment &planar() {
  static const Environment env = test::fiveBoxes();
  return env;
}

const Environment &aerial() {
  static const Environment env = [] {
    Environment e;
    e.dim = 3;
    e.max = {5, 5, 3};
    e.obstacles = {sphere(2.0, 1.2, 1.0, 0.3), sphere(2.6, 2.55, 1.4, 0.4)};
    return e;
  }();
  return env;
}

/// The segment start -> goal for `model`, warm-started from the straight line at cruise speed
/// (heading along it), optionally with one robot crossing it half-way.
OptimizeProblem segment(const char *model, const Environment &env, Eigen::Vector3d a, Eigen::Vector3d b,
                        bool crossing) {
  const Model &m = *makeModel(model);
  const int T = 50;
  const Eigen::Vector3d dir = (b - a).normalized();
  const double yaw = m.workspaceDim() == 2 ? std::atan2(dir.y(), dir.x()) : 0.0;
  OptimizeProblem p;
  p.env = &env;
  p.query.model = &m;
  p.query.radius = m.radius();
  p.query.start = m.restState(a, yaw);
  p.query.goal = m.restState(b, yaw);
  p.query.goalTolerance = 0.2;
  p.steps = T;
  p.beta = 0.1;
  const double dt = std::min(kMaxStepDuration, (b - a).norm() / (T * m.cruiseSpeed()));
  for (int k = 0; k <= T; ++k) {
    const double s = static_cast<double>(k) / T;
    const bool ends = k == 0 || k == T;
    p.warmStates.push_back(
        m.movingState(a + s * (b - a), yaw, ends ? Eigen::Vector3d::Zero() : (dir * m.cruiseSpeed()).eval(), 0.0));
  }
  p.warmDt = dt;
  if (crossing) {
    // Crosses the segment's midpoint perpendicularly 1.5 s before the warm start gets there:
    // the warm start comes within about 0.6 of it; slowing down or swerving clears it.
    const Eigen::Vector3d mid = 0.5 * (a + b);
    Eigen::Vector3d side(-dir.y(), dir.x(), 0.0);
    Motion other;
    other.radius = m.radius();
    const double v = 0.4, tc = 0.5 * T * dt - 1.5;
    for (int k = 0; k <= 100; ++k) {
      const double t = 0.1 * k;
      other.times.push_back(t);
      other.pos.push_back(mid + side * v * (tc - t));
    }
    p.keepOuts = {other};
  }
  return p;
}

void run(benchmark::State &state, const OptimizeProblem &p) {
  detail::SolverOptions options;
  options.exactHessian = state.range(0) != 0;
  int ok = 0, runs = 0, iterations = 0;
  const detail::FactorisationCounts before = detail::factorisationCounts();
  for (auto _ : state) {
    const OptimizeResult r = detail::optimizeTrajectory(p, options);
    ok += r.success;
    iterations += r.iterations;
    ++runs;
    benchmark::DoNotOptimize(r.objective);
  }
  state.counters["ok"] = static_cast<double>(ok) / runs;
  state.counters["iters"] = static_cast<double>(iterations) / runs;
  // Share of the KKT factorisations that KktSolver refused and MUMPS did.
  const detail::FactorisationCounts after = detail::factorisationCounts();
  const double kkt = static_cast<double>(after.kkt - before.kkt);
  const double mumps = static_cast<double>(after.mumps - before.mumps);
  state.counters["mumps"] = kkt + mumps > 0 ? mumps / (kkt + mumps) : 0.0;
}

void BM_Unicycle1Boxes(benchmark::State &state) {
  static const auto p = segment("unicycle1", planar(), {0.6, 2.4, 0}, {2.4, 3.4, 0}, false);
  run(state, p);
}
void BM_Unicycle1BoxesKeepOut(benchmark::State &state) {
  static const auto p = segment("unicycle1", planar(), {0.6, 2.4, 0}, {2.4, 3.4, 0}, true);
  run(state, p);
}
void BM_Unicycle2(benchmark::State &state) {
  static const auto p = segment("unicycle2", planar(), {0.6, 2.0, 0}, {1.7, 2.7, 0}, false);
  run(state, p);
}
void BM_Unicycle2KeepOut(benchmark::State &state) {
  static const auto p = segment("unicycle2", planar(), {0.6, 2.0, 0}, {1.7, 2.7, 0}, true);
  run(state, p);
}
void BM_Quadrotor(benchmark::State &state) {
  static const auto p = segment("quadrotor", aerial(), {1.0, 1.5, 1.0}, {3.0, 2.0, 1.5}, false);
  run(state, p);
}
void BM_QuadrotorKeepOut(benchmark::State &state) {
  static const auto p = segment("quadrotor", aerial(), {1.0, 1.5, 1.0}, {3.0, 2.0, 1.5}, true);
  run(state, p);
}

/// `count` problems: every model in turn, four random obstacles (boxes, or spheres in 3D)
/// in a 5 m world, start and goal 1.5-2.4 m apart (reachable by every model in 50 steps)
/// and clear of them, every second one with a crossing robot; 50 steps, warm-started from
/// the straight line (segment above).
std::vector<OptimizeProblem> randomProblems(int count) {
  static std::deque<Environment> worlds; // the problems point at them
  const std::vector<std::string> models = modelNames();
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<OptimizeProblem> out;
  for (int i = 0; i < count; ++i) {
    const Model &m = *makeModel(models[static_cast<size_t>(i) % models.size()]);
    const bool aerial = m.workspaceDim() == 3;
    Environment &env = worlds.emplace_back();
    env.dim = m.workspaceDim();
    env.max = {5, 5, aerial ? 3.0 : 0.0};
    auto point = [&] { return Eigen::Vector3d(0.5 + 4 * U(rng), 0.5 + 4 * U(rng), aerial ? 0.7 + 1.6 * U(rng) : 0.0); };
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d c = point();
      const double r = 0.2 + 0.2 * U(rng);
      env.obstacles.push_back(aerial ? sphere(c.x(), c.y(), c.z(), r) : box(c.x(), c.y(), r, r));
    }
    auto clear = [&](const Eigen::Vector3d &q) {
      for (const Obstacle &o : env.obstacles) {
        const double reach = (o.type == Obstacle::Type::Sphere ? o.radius : o.half.norm()) + m.radius() + 0.1;
        if ((q - o.center).norm() < reach)
          return false;
      }
      return true;
    };
    Eigen::Vector3d a, b;
    do {
      a = point();
      b = point();
    } while ((b - a).norm() < 1.5 || (b - a).norm() > 2.4 || !clear(a) || !clear(b));
    out.push_back(segment(m.name().c_str(), env, a, b, i % 2 == 1));
  }
  return out;
}

void BM_RandomProblems(benchmark::State &state) {
  const auto problems = randomProblems(static_cast<int>(state.range(1)));
  detail::SolverOptions options;
  options.linearSolver = state.range(0) != 0 ? detail::LinearSolver::Kkt : detail::LinearSolver::Mumps;
  if (options.linearSolver == detail::LinearSolver::Kkt && !detail::kktSolverBuilt()) {
    state.SkipWithError("karc was built without KktSolver (KARC_KKT_SOLVER=OFF)");
    return;
  }
  int ok = 0, iterations = 0;
  const detail::FactorisationCounts before = detail::factorisationCounts();
  for (auto _ : state)
    for (const OptimizeProblem &p : problems) {
      const OptimizeResult r = detail::optimizeTrajectory(p, options);
      ok += r.success;
      iterations += r.iterations;
    }
  state.counters["ok"] = ok;
  state.counters["iters"] = iterations;
  const detail::FactorisationCounts after = detail::factorisationCounts();
  const double kkt = static_cast<double>(after.kkt - before.kkt);
  const double mumps = static_cast<double>(after.mumps - before.mumps);
  state.counters["mumps"] = kkt + mumps > 0 ? mumps / (kkt + mumps) : 0.0;
}

BENCHMARK(BM_Unicycle1Boxes)->ArgName("exactHessian")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Unicycle1BoxesKeepOut)->ArgName("exactHessian")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Unicycle2)->ArgName("exactHessian")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Unicycle2KeepOut)->ArgName("exactHessian")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Quadrotor)->ArgName("exactHessian")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QuadrotorKeepOut)->ArgName("exactHessian")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
// 200 problems for the comparison in docs/optimizer.md, 20 for callgrind.
BENCHMARK(BM_RandomProblems)
    ->ArgNames({"kkt", "problems"})
    ->Args({1, 200})
    ->Args({0, 200})
    ->Args({1, 20})
    ->Args({0, 20})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

} // namespace
} // namespace karc
