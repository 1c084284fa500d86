// Solution files: a solution that cannot be written where asked goes to $TMPDIR instead
// (karc plan's promise never to throw a computed solution away).
#include "karc/io/solution.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <unistd.h>

namespace karc {
namespace {

namespace fs = std::filesystem;

Solution oneStep() {
  Solution sol;
  Trajectory t;
  Vec a(3), b(3), u(2);
  a << 1, 1, 0;
  b << 1.05, 1, 0;
  u << 0.5, 0;
  t.states = {a, b};
  t.actions = {u};
  t.durations = {0.1};
  sol.result = {t};
  sol.solved = true;
  return sol;
}

class SolutionRescue : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("karc_rescue_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "tmp");
    const char *old = std::getenv("TMPDIR");
    oldTmp_ = old ? old : "";
    hadTmp_ = old != nullptr;
    ::setenv("TMPDIR", (dir_ / "tmp").c_str(), 1);
  }
  void TearDown() override {
    if (hadTmp_)
      ::setenv("TMPDIR", oldTmp_.c_str(), 1);
    else
      ::unsetenv("TMPDIR");
    fs::remove_all(dir_);
  }
  fs::path dir_;
  std::string oldTmp_;
  bool hadTmp_ = false;
};

TEST_F(SolutionRescue, WrittenWhereAsked) {
  const std::string path = (dir_ / "sol.yaml").string();
  const SolutionSave s = saveSolutionOrRescue(oneStep(), path);
  EXPECT_TRUE(s.saved);
  EXPECT_EQ(loadSolution(path).result.front().states, oneStep().result.front().states);
  EXPECT_TRUE(fs::is_empty(dir_ / "tmp"));
}

TEST_F(SolutionRescue, DirectoryGoneMeansTmpdir) {
  // The directory existed when the outputs were checked and went away while planning.
  fs::create_directories(dir_ / "gone");
  const std::string path = (dir_ / "gone" / "sol.yaml").string();
  fs::remove_all(dir_ / "gone");
  const SolutionSave s = saveSolutionOrRescue(oneStep(), path);
  EXPECT_FALSE(s.saved);
  EXPECT_NE(s.error.find("sol.yaml"), std::string::npos) << s.error;
  const fs::path rescue = dir_ / "tmp" / ("karc-solution-" + std::to_string(::getpid()) + ".yaml");
  EXPECT_EQ(s.rescue, rescue.string());
  ASSERT_TRUE(fs::exists(rescue));
  EXPECT_EQ(loadSolution(rescue.string()).result.front().states, oneStep().result.front().states);
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(SolutionRescue, NowhereToWriteIsSaid) {
  ::setenv("TMPDIR", (dir_ / "no-such-tmp").c_str(), 1);
  const SolutionSave s = saveSolutionOrRescue(oneStep(), (dir_ / "gone" / "sol.yaml").string());
  EXPECT_FALSE(s.saved);
  EXPECT_FALSE(s.error.empty());
  EXPECT_EQ(s.rescue, "");
}

} // namespace
} // namespace karc
