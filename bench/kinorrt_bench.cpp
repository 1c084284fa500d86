// planKinoRrt: one unicycle1 around a box, one double integrator, one unicycle1 among a
// moving keep-out, and the composite 2-robot swap (swap2_unicycle_sphere). Each repetition is
// one run with the next seed, reported as mean/median/stddev over the seeds (RRT times are
// heavy-tailed: compare medians); counter "ok" is the success rate.
#include "karc/engine/kinorrt/kinorrt.hpp"
#include "karc/io/instance.hpp"

#include "worlds.hpp"

#include <benchmark/benchmark.h>

namespace karc {
namespace {

using test::field;

RobotQuery query(const char *model, const Vec &start, const Vec &goal) {
  const Model *m = makeModel(model).get();
  return {m, m->radius(), start, goal, 0.2};
}

void run(benchmark::State &state, KinoRrtProblem p, unsigned &seed) {
  double ok = 0, n = 0, iterations = 0;
  for (auto _ : state) {
    p.seed = seed++;
    p.deadline = Deadline(60);
    const KinoRrtResult r = planKinoRrt(p);
    ok += r.success;
    iterations += r.iterations;
    ++n;
  }
  state.counters["ok"] = ok / n;
  state.counters["iterations"] = iterations / n;
}

void BM_KinoRrtUnicycle(benchmark::State &state) {
  static unsigned seed = 0;
  static const Environment env = field();
  KinoRrtProblem p;
  p.env = &env;
  p.robots = {query("unicycle1", Eigen::Vector3d(1, 2, 0), Eigen::Vector3d(3, 2, 0))};
  run(state, p, seed);
}

void BM_KinoRrtDoubleIntegrator(benchmark::State &state) {
  static unsigned seed = 0;
  static const Environment env = field();
  Vec s(4), g(4);
  s << 1, 1, 0, 0;
  g << 3, 3, 0, 0;
  KinoRrtProblem p;
  p.env = &env;
  p.robots = {query("double_integrator", s, g)};
  run(state, p, seed);
}

void BM_KinoRrtKeepOut(benchmark::State &state) {
  static unsigned seed = 0;
  static Environment env;
  env.min = {0, 0, 0};
  env.max = {4, 4, 0};
  Motion k;
  k.pos = {{1.5, 0.3, 0}, {1.5, 3.7, 0}, {2.5, 3.7, 0}, {2.5, 0.3, 0}};
  k.times = {1.0, 5.0, 5.5, 9.5};
  k.radius = 0.28;
  KinoRrtProblem p;
  p.env = &env;
  p.robots = {query("unicycle1", Eigen::Vector3d(0.5, 2, 0), Eigen::Vector3d(2.5, 2, 0))};
  p.keepOuts = {k};
  run(state, p, seed);
}

void BM_KinoRrtCompositeSwap2(benchmark::State &state) {
  static unsigned seed = 0;
  static const Instance inst = loadInstance(KARC_DATA_DIR "/instances/dbcbs/swap2_unicycle_sphere.yaml");
  KinoRrtProblem p;
  p.env = &inst.env;
  p.robots = {queryOf(inst, 0), queryOf(inst, 1)};
  run(state, p, seed);
}

BENCHMARK(BM_KinoRrtUnicycle)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(25)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_KinoRrtDoubleIntegrator)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(25)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_KinoRrtKeepOut)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(25)->ReportAggregatesOnly(true);
BENCHMARK(BM_KinoRrtCompositeSwap2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(25)
    ->ReportAggregatesOnly(true);

} // namespace
} // namespace karc
