#include "karc/render/palette.hpp"

#include <array>
#include <cstdio>

namespace karc {

std::string robotColor(int i) {
  static const std::array<const char *, 12> base = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#17becf",
                                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#393b79", "#637939"};
  if (i >= 0 && i < static_cast<int>(base.size()))
    return base[static_cast<size_t>(i)];
  // Golden-angle hue steps keep neighbours distinct for large teams.
  char buf[32];
  std::snprintf(buf, sizeof buf, "hsl(%d, 65%%, 45%%)", static_cast<int>((i * 137.508)) % 360);
  return buf;
}

} // namespace karc
