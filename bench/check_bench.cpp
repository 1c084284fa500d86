// Speed of the exact checker: a whole 32-robot x 1000-step solution, and one long motion pair.
#include "karc/check/checker.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

namespace karc {
namespace {

constexpr double kPi = std::numbers::pi;

Vec control(double v, double w) {
  Vec u(2);
  u << v, w;
  return u;
}

/// Robot i laps a square of half-side 1 + 0.25 i around the origin (drive, turn on the spot),
/// so every pair's bounding boxes overlap and no pruning applies, yet no two footprints
/// (radius 0.1) ever touch. A few obstacles sit outside the largest square.
struct Squares {
  Instance inst;
  Solution sol;

  Squares(int robots, int steps) {
    const Model &m = *makeModel("unicycle1");
    inst.env.dim = 2;
    inst.env.min = {-12, -12, 0};
    inst.env.max = {12, 12, 0};
    for (double c : {-11.0, 11.0})
      for (double d : {-11.0, 11.0}) {
        Obstacle o;
        o.center = {c, d, 0};
        o.half = {0.5, 0.5, 0};
        inst.env.obstacles.push_back(o);
      }
    for (int i = 0; i < robots; ++i) {
      const double s = 1.0 + 0.25 * i;
      Trajectory t;
      t.states = {m.restState({s, 0, 0}, kPi / 2)};
      // Drive from the middle of the right side; then laps of (turn, side).
      double left = s; // distance to the next corner
      bool turning = false;
      while (static_cast<int>(t.steps()) < steps) {
        if (turning) {
          double a = kPi / 2;
          while (a > 1e-12 && static_cast<int>(t.steps()) < steps) {
            const double dt = std::min(kMaxStepDuration, a / 0.5);
            t.push(m, control(0, 0.5), dt);
            a -= 0.5 * dt;
          }
          left = 2 * s;
        } else {
          while (left > 1e-12 && static_cast<int>(t.steps()) < steps) {
            const double dt = std::min(kMaxStepDuration, left / 0.5);
            t.push(m, control(0.5, 0), dt);
            left -= 0.5 * dt;
          }
        }
        turning = !turning;
      }
      RobotSpec r;
      r.type = "unicycle1";
      r.model = makeModel(r.type);
      r.start = t.states.front();
      r.goal = t.states.back();
      r.radius = 0.1;
      inst.robots.push_back(r);
      sol.result.push_back(std::move(t));
    }
    sol.updateCost();
  }
};

void BM_CheckSolution32x1000(benchmark::State &state) {
  const Squares sq(32, 1000);
  if (!checkSolution(sq.inst, sq.sol).valid()) {
    state.SkipWithError("benchmark solution is not valid");
    return;
  }
  for (auto _ : state)
    benchmark::DoNotOptimize(checkSolution(sq.inst, sq.sol));
  state.counters["robot_steps"] = 32.0 * 1000.0;
}
BENCHMARK(BM_CheckSolution32x1000)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

/// Two circling motions that never meet, sampled at different rates so knots never coincide.
std::pair<Motion, Motion> circles(int n) {
  Motion a, b;
  a.radius = b.radius = 0.2;
  for (int k = 0; k <= n; ++k) {
    const double ta = 0.1 * k, tb = 0.07 * k;
    a.times.push_back(ta);
    a.pos.emplace_back(std::cos(0.3 * ta), std::sin(0.3 * ta), 0);
    b.times.push_back(tb);
    b.pos.emplace_back(1.6 * std::cos(-0.2 * tb), 1.6 * std::sin(-0.2 * tb), 0);
  }
  return {a, b};
}

void BM_FirstConflictLongMotions(benchmark::State &state) {
  const int n = static_cast<int>(state.range(0));
  const auto [a, b] = circles(n);
  if (firstConflict(a, b)) {
    state.SkipWithError("motions conflict");
    return;
  }
  for (auto _ : state)
    benchmark::DoNotOptimize(firstConflict(a, b));
  state.SetItemsProcessed(state.iterations() * 2 * n);
}
BENCHMARK(BM_FirstConflictLongMotions)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

/// A planner's query: one step-long window somewhere inside two long motions.
void BM_FirstConflictShortWindow(benchmark::State &state) {
  const int n = static_cast<int>(state.range(0));
  const auto [a, b] = circles(n);
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(firstConflict(a, b, t, t + kMaxStepDuration));
    t = t > 0.05 * n ? 0.0 : t + 1.234;
  }
}
BENCHMARK(BM_FirstConflictShortWindow)->Arg(100000)->Repetitions(5)->ReportAggregatesOnly(true);

} // namespace
} // namespace karc
