// Keys of the timed corridor search's states (engine/guide/corridor.cpp): grid cells packed
// into one integer, and a cell with one of its safe intervals (CellClock::intervals).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <functional>

namespace karc::corridor {

inline constexpr int kBias = 1 << 20; ///< packed grid coordinates lie in (-kBias, kBias)

inline std::int64_t pack(const Eigen::Vector3i &c) {
  return (static_cast<std::int64_t>(c.x() + kBias) << 42) | (static_cast<std::int64_t>(c.y() + kBias) << 21) |
         static_cast<std::int64_t>(c.z() + kBias);
}
inline Eigen::Vector3i unpack(std::int64_t v) {
  const std::int64_t mask = (1 << 21) - 1;
  return {static_cast<int>(((v >> 42) & mask) - kBias), static_cast<int>(((v >> 21) & mask) - kBias),
          static_cast<int>((v & mask) - kBias)};
}

/// A search state: a cell (or any other integer place) and the index of one of its safe intervals.
struct StateKey {
  std::int64_t cell;
  int k; ///< the safe interval's index
  bool operator==(const StateKey &o) const { return cell == o.cell && k == o.k; }
};
struct StateKeyHash {
  size_t operator()(const StateKey &s) const {
    // Unsigned: the mix wraps around instead of overflowing.
    return std::hash<std::uint64_t>()(static_cast<std::uint64_t>(s.cell) * 1000003u + static_cast<std::uint64_t>(s.k));
  }
};

} // namespace karc::corridor
