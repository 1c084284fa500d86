// libFuzzer target: the checker (docs/hardening.md). The input is a problem file, then
// optionally a NUL byte and raw bytes from which trajectories are built: numbers near the
// robots' starts and goals, and any double at all (huge, NaN, infinite), so that the
// checker meets what a planner's bug or a library user could hand it, not only what the
// solution reader lets through. It must report violations, never crash or hang.
#include "karc/check/checker.hpp"
#include "karc/io/error.hpp"
#include "karc/io/instance.hpp"

#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <cstdlib>
#include <string>

namespace {

double number(FuzzedDataProvider &in, double near) {
  switch (in.ConsumeIntegralInRange(0, 3)) {
  case 0:
    return near;
  case 1:
    return near + in.ConsumeFloatingPointInRange(-1.0, 1.0);
  case 2:
    return in.ConsumeFloatingPointInRange(-1e4, 1e4);
  default:
    return in.ConsumeFloatingPoint<double>();
  }
}

karc::Vec vec(FuzzedDataProvider &in, const karc::Vec &near) {
  karc::Vec v(near.size());
  for (Eigen::Index i = 0; i < v.size(); ++i)
    v[i] = number(in, near[i]);
  return v;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, size_t size) {
  const std::string all(reinterpret_cast<const char *>(data), size);
  const size_t nul = all.find('\0');
  karc::Instance inst;
  try {
    inst = karc::parseInstance(all.substr(0, nul), "fuzz.yaml");
  } catch (const karc::InputError &) {
    return 0;
  }
  const std::string rest = nul == std::string::npos ? "" : all.substr(nul + 1);
  FuzzedDataProvider in(reinterpret_cast<const std::uint8_t *>(rest.data()), rest.size());
  karc::Solution sol;
  for (const auto &r : inst.robots) {
    karc::Trajectory t;
    t.states.push_back(in.ConsumeBool() ? vec(in, r.start) : r.start);
    const int steps = in.ConsumeIntegralInRange(0, 40);
    for (int k = 0; k < steps; ++k) {
      const karc::Vec u = vec(in, karc::Vec::Zero(r.model->controlDim()));
      const double dt = in.ConsumeBool() ? karc::kMaxStepDuration : number(in, karc::kMaxStepDuration);
      if (in.ConsumeBool())
        t.push(*r.model, u, dt); // an exact Euler step
      else {
        t.states.push_back(vec(in, r.goal));
        t.actions.push_back(u);
        t.durations.push_back(dt);
      }
    }
    sol.result.push_back(std::move(t));
  }
  const karc::CheckReport rep = karc::checkSolution(inst, sol);
  for (const auto &v : rep.violations)
    if (karc::describe(v).empty())
      std::abort();
  return 0;
}
