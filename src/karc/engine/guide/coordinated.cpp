#include "karc/engine/guide/coordinated.hpp"

#include "karc/check/motion.hpp"
#include "karc/core/query.hpp"
#include "karc/engine/guide/corridor.hpp"

namespace karc {

namespace {

Motion guideMotion(const RobotSpec &r, const GuidePath &g) {
  return motionOf(*r.model, r.shape(), g.states, g.times, r.radius);
}

/// Whether motion m meets any of `others` (each standing at its end afterwards): a guide
/// clear of them is kept as it is.
bool meets(const Motion &m, const std::vector<Motion> &others) {
  for (const Motion &o : others)
    if (firstConflict(m, o))
      return true;
  return false;
}

} // namespace

int coordinateGuides(const Instance &inst, std::vector<GuidePath> &guides, const Deadline &deadline) {
  int retimed = 0;
  std::vector<Motion> before;
  for (size_t i = 0; i < guides.size() && !deadline.expired(); ++i) {
    const RobotSpec &r = inst.robots[i];
    GuidePath &g = guides[i];
    Motion own = guideMotion(r, g);
    if (meets(own, before)) {
      CorridorProblem cp;
      cp.env = &inst.env;
      cp.query = queryOf(inst, static_cast<int>(i));
      cp.path = g.positions();
      cp.dt = kCorridorSubsteps * kMaxStepDuration;
      for (const Motion &k : before)
        for (Motion &d : discMotions(k))
          cp.keepOuts.push_back(std::move(d));
      cp.width = 4.0 * cp.query.radius;
      cp.deadline = deadline;
      const CorridorResult res = planCorridor(cp);
      if (res.success) {
        const Model &m = *r.model;
        GuidePath t;
        t.dim = g.dim;
        t.states = refineSteps(m, res.states, kCorridorSubsteps);
        for (size_t k = 0; k < t.states.size(); ++k) {
          t.times.push_back(static_cast<double>(k) * kMaxStepDuration);
          if (k > 0)
            t.length += (m.position(t.states[k]) - m.position(t.states[k - 1])).norm();
        }
        g = std::move(t);
        own = guideMotion(r, g);
        ++retimed;
      }
    }
    before.push_back(std::move(own));
  }
  return retimed;
}

} // namespace karc
