// Small helpers the benchmark tests share: whole files and substring counts.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace karc::bench::test {

inline std::string readAll(const std::filesystem::path &p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Occurrences of `what` in `s` (overlapping ones included).
inline size_t count(const std::string &s, const std::string &what) {
  size_t n = 0;
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1))
    ++n;
  return n;
}

} // namespace karc::bench::test
