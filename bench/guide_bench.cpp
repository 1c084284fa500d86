// planGuide / planGroupGuide: the straight-line fast path, RRT-Connect around a wall with a
// gap (unicycle1) and through a forest of boxes, and the 2-robot
// swap in the product space. The seed varies per iteration; counter "ok" is the success rate.
#include "karc/engine/guide/guide.hpp"

#include "worlds.hpp"

#include <benchmark/benchmark.h>

namespace karc {
namespace {

using test::area;
using test::box;

RobotQuery unicycle(double x0, double y0, double t0, double x1, double y1, double t1) {
  const Model *m = makeModel("unicycle1").get();
  return {m, m->radius(), Eigen::Vector3d(x0, y0, t0), Eigen::Vector3d(x1, y1, t1), 0.2};
}

void run(benchmark::State &state, const Environment &e, const std::vector<RobotQuery> &qs) {
  unsigned seed = 0;
  double ok = 0, n = 0;
  for (auto _ : state) {
    GuideOptions opt;
    opt.seed = seed++;
    const bool found = qs.size() == 1 ? planGuide(e, qs[0], opt).has_value() : planGroupGuide(e, qs, opt).has_value();
    ok += found;
    ++n;
  }
  state.counters["ok"] = ok / n;
}

void BM_GuideStraight(benchmark::State &state) { run(state, area(6, 6, {}), {unicycle(1, 3, 0, 5, 3, 0)}); }

void BM_GuideWall(benchmark::State &state) {
  run(state, area(6, 4, {box(3, 1.4, 0.2, 1.4)}), {unicycle(1, 1, 1.57, 5, 1, -1.57)});
}

void BM_GuideForest(benchmark::State &state) {
  std::vector<Obstacle> obs;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      obs.push_back(box(2 + 2 * i + (j % 2), 2 + 2 * j, 0.4, 0.4));
  run(state, area(10, 10, obs), {unicycle(0.5, 0.5, 0, 9.5, 9.5, 0)});
}

void BM_GroupGuideSwap2(benchmark::State &state) {
  const Model *m = makeModel("unicycle_first_order_0_sphere").get();
  run(state, area(5, 5, {}),
      {{m, m->radius(), Eigen::Vector3d(1, 2.5, 0), Eigen::Vector3d(4, 2.5, 0), 0.2},
       {m, m->radius(), Eigen::Vector3d(4, 2.5, 3.14), Eigen::Vector3d(1, 2.5, 3.14), 0.2}});
}

BENCHMARK(BM_GuideStraight)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GuideWall)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GuideForest)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GroupGuideSwap2)->Unit(benchmark::kMicrosecond);

} // namespace
} // namespace karc
