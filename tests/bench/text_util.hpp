// Small helpers the benchmark tests share: whole files, substring counts, a report page's checks.
#pragma once

#include <gtest/gtest.h>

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

/// A report page (renderReport) stands alone: nothing fetched, no script; `charts` charts.
inline void expectStandalonePage(const std::string &page, size_t charts) {
  EXPECT_EQ(page.find("http"), std::string::npos);
  EXPECT_EQ(page.find("<script"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(count(page, "<svg class=\"chart\""), charts);
}

} // namespace karc::bench::test
