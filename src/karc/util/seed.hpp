// Seeds for the planners' own random streams: OMPL's global seed cannot make concurrent
// planners deterministic, so every sampler and planner gets a local seed derived from the
// run's seed and a salt naming the stream.
#pragma once

#include <cstdint>

namespace karc {

/// A 32-bit seed from (seed, salt) (splitmix64 finaliser), so that related seeds give unrelated streams.
inline std::uint_fast32_t mixSeed(unsigned seed, std::uint64_t salt) {
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32 | salt) + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return static_cast<std::uint_fast32_t>((z ^ (z >> 31)) & 0xffffffffu);
}

} // namespace karc
