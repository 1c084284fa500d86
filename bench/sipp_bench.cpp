// SIPP on the unicycle1 lattice: an 8 m x 6 m world with three box obstacles and ten
// keep-outs (discs over time intervals) across the way from start to goal.
#include "karc/engine/sipp/sipp.hpp"

#include <benchmark/benchmark.h>

#include <stdexcept>

namespace karc {
namespace {

struct World {
  Environment env;
  ModelPtr model = makeModel("unicycle1");
  RobotQuery q;
  std::vector<KeepOut> keepOuts;

  World() {
    env.dim = 2;
    env.min = {0.0, 0.0, 0.0};
    env.max = {8.0, 6.0, 0.0};
    for (const auto &[c, h] : {std::pair{Eigen::Vector3d(2.5, 2.0, 0.0), Eigen::Vector3d(0.3, 1.5, 0.0)},
                               std::pair{Eigen::Vector3d(5.0, 4.0, 0.0), Eigen::Vector3d(0.3, 1.5, 0.0)},
                               std::pair{Eigen::Vector3d(6.5, 1.5, 0.0), Eigen::Vector3d(0.8, 0.3, 0.0)}}) {
      Obstacle o;
      o.center = c;
      o.half = h;
      env.obstacles.push_back(o);
    }
    Vec s(3), g(3);
    s << 0.75, 0.75, 0.0;
    g << 7.25, 5.25, 0.0;
    q = {model.get(), 0.28, s, g, 0.2};
    for (int i = 0; i < 10; ++i) {
      const double x = 1.6 + 0.6 * i, y = 1.0 + 0.45 * i + (i % 2 ? 1.2 : -0.6);
      keepOuts.push_back({{x, y, 0.0}, 0.3, 2.0 * i, 2.0 * i + 6.0});
    }
  }
};

void BM_SippLatticeBuild(benchmark::State &state) {
  const World w;
  for (auto _ : state) {
    Roadmap rm = buildUnicycleLattice(w.env, w.q);
    benchmark::DoNotOptimize(rm.numEdges());
  }
}
BENCHMARK(BM_SippLatticeBuild)->Unit(benchmark::kMillisecond);

void BM_SippLatticeSearch(benchmark::State &state) {
  const World w;
  const Roadmap rm = buildUnicycleLattice(w.env, w.q);
  SippProblem p;
  p.env = &w.env;
  p.roadmap = &rm;
  p.query = w.q;
  p.keepOuts = w.keepOuts;
  for (auto _ : state) {
    p.deadline = Deadline(60.0);
    const SippResult r = planSipp(p);
    if (!r.success)
      throw std::runtime_error("sipp bench: " + r.status);
    state.counters["arrival_s"] = r.arrival;
    state.counters["expansions"] = r.expansions;
  }
  state.counters["vertices"] = static_cast<double>(rm.numVertices());
  state.counters["edges"] = static_cast<double>(rm.numEdges());
}
BENCHMARK(BM_SippLatticeSearch)->Unit(benchmark::kMillisecond);

} // namespace
} // namespace karc
