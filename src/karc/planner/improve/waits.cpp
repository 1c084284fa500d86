#include "karc/planner/improve/waits.hpp"

#include "karc/check/motion.hpp"

#include <utility>

namespace karc {

namespace {

/// The first run [a, b) of steps at or after `from` whose end state equals their start
/// state bit for bit (a robot holding still); a == b when there is none.
std::pair<size_t, size_t> nextWait(const Trajectory &t, size_t from) {
  size_t a = from;
  while (a < t.steps() && t.states[a + 1] != t.states[a])
    ++a;
  size_t b = a;
  while (b < t.steps() && t.states[b + 1] == t.states[b])
    ++b;
  return {a, b};
}

/// `t` without its steps a .. a + c - 1, all of them holds at the same state.
Trajectory without(const Trajectory &t, size_t a, size_t c) {
  Trajectory out = t;
  const auto ia = static_cast<std::ptrdiff_t>(a), ic = static_cast<std::ptrdiff_t>(c);
  out.actions.erase(out.actions.begin() + ia, out.actions.begin() + ia + ic);
  out.durations.erase(out.durations.begin() + ia, out.durations.begin() + ia + ic);
  out.states.erase(out.states.begin() + ia + 1, out.states.begin() + ia + ic + 1);
  return out;
}

/// Robot i's motion `m` is clear of every other robot for all time (the checker's test).
bool clearOfOthers(const Motion &m, const std::vector<Motion> &motions, size_t i) {
  for (size_t j = 0; j < motions.size(); ++j)
    if (j != i && firstConflict(m, motions[j]))
      return false;
  return true;
}

} // namespace

WaitStats cutWaits(const Instance &inst, Solution &sol, int maxRounds, const Deadline &deadline) {
  WaitStats st;
  const size_t n = inst.robots.size();
  std::vector<Motion> motions;
  for (size_t i = 0; i < n; ++i)
    motions.push_back(motionOf(inst.robots[i], sol.result[i]));
  for (int round = 0; round < maxRounds; ++round) {
    const int before = st.cut;
    for (size_t i = 0; i < n && !deadline.expired(); ++i) {
      Trajectory &t = sol.result[i];
      for (size_t from = 0;;) {
        const auto [a, b] = nextWait(t, from);
        if (a == b)
          break;
        size_t left = b - a; // steps of the wait that stay
        for (const size_t quarters : {4, 3, 2, 1}) {
          const size_t c = (b - a) * quarters / 4;
          if (c == 0)
            continue;
          Trajectory cand = without(t, a, c);
          Motion m = motionOf(inst.robots[i], cand);
          if (!clearOfOthers(m, motions, i))
            continue;
          for (size_t k = a; k < a + c; ++k)
            st.saved += t.durations[k];
          t = std::move(cand);
          motions[i] = std::move(m);
          ++st.cut;
          left = b - a - c;
          break;
        }
        from = a + left;
        if (deadline.expired())
          break;
      }
    }
    if (st.cut == before)
      break;
  }
  sol.updateCost();
  return st;
}

} // namespace karc
