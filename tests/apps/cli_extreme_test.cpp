// Valid-but-extreme and hostile input through the real executable (issue 16): time limits
// that hold for any problem, no crash or hang on any file, outputs checked before work and
// never lost, messages that name the real problem. The small cases are files in
// tests/apps/extreme/; large ones are generated here.
#include "build_kind.hpp"
#include "karc_cli.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

namespace karc::test {
namespace {

namespace fs = std::filesystem;

/// The promise under test is "--time-limit is honoured within a second"; runs are given
/// kLimit seconds and must end within kLimit + kMargin, a margin a machine busy with
/// parallel builds keeps (ten times that in a sanitizer build, build_kind.hpp).
constexpr double kLimit = 2.0;
constexpr double kMargin = 4.0 * test::kSlowdown;

class CliExtreme : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("karc_extreme_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string data(const std::string &name) { return std::string(KARC_TESTS_DIR) + "/apps/extreme/" + name; }
  std::string path(const std::string &name) const { return (dir_ / name).string(); }
  std::string write(const std::string &name, const std::string &text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }
  KarcRun karc(const std::string &args) const { return runKarc(dir_, args); }

  /// Exit 2, nothing on stdout, one stderr line starting "error: PREFIX" and containing `what`.
  static void expectBadInput(const KarcRun &r, const std::string &prefix, const std::string &what) {
    EXPECT_EQ(r.rc, 2) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("error: " + prefix, 0), 0u) << "expected 'error: " << prefix << "' in\n" << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << "expected '" << what << "' in\n" << r.err;
  }
  /// `karc plan` with kLimit seconds into sol.yaml, which holds kKept before the run.
  KarcRun plan(const std::string &instance, const std::string &planner, const std::string &more = "") const {
    write("sol.yaml", kKept);
    return karc("plan '" + instance + "' --planner " + planner + " --time-limit " + std::to_string(kLimit) + " -o '" +
                path("sol.yaml") + "' " + more);
  }
  /// Ended in time; solved means a solution the checker accepts, anything else the old file kept.
  void expectWithinLimit(const KarcRun &r, const std::string &instance) const {
    EXPECT_TRUE(r.rc == 0 || r.rc == 1) << r.rc << " " << r.err;
    EXPECT_LT(r.seconds, kLimit + kMargin) << r.out << r.err;
    if (r.rc == 0)
      EXPECT_EQ(karc("check -q '" + instance + "' '" + path("sol.yaml") + "'").rc, 0);
    else
      EXPECT_EQ(slurp(path("sol.yaml")), kKept);
  }
  void expectKept() const { EXPECT_EQ(slurp(path("sol.yaml")), kKept); }

  static constexpr const char *kKept = "an earlier solution\n";

  fs::path dir_;
};

// --- 1. time limits that hold for any problem ----------------------------------------

TEST_F(CliExtreme, TimeLimitHoldsForOneHugeOptimisation) {
  // One segment of 800 m: K-ARC splits it into segments its optimiser can finish.
  expectWithinLimit(plan(data("far_800m.yaml"), "karc", "--segments 1"), data("far_800m.yaml"));
  expectWithinLimit(plan(data("far_800m.yaml"), "prioritized-opt"), data("far_800m.yaml"));
}

TEST_F(CliExtreme, TimeLimitHoldsAtTheEdgeOfTheRange) {
  for (const char *planner : {"karc", "prioritized-opt", "decoupled-rrt", "composite-rrt"}) {
    SCOPED_TRACE(planner);
    expectWithinLimit(plan(data("far_range.yaml"), planner), data("far_range.yaml"));
  }
}

TEST_F(CliExtreme, TimeLimitHoldsAmongTenThousandObstacles) {
  std::string text = "environment:\n  min: [0, 0]\n  max: [10, 10]\n  obstacles:\n";
  for (int i = 0; i < 10000; ++i)
    text += "    - {type: box, center: [5, 5], size: [1, 1]}\n";
  text += "robots:\n  - type: unicycle1\n    start: [1, 5, 0]\n    goal: [9, 5, 0]\n"
          "  - type: unicycle1\n    start: [9, 4, 3.14159]\n    goal: [1, 4, 3.14159]\n";
  const std::string inst = write("boxes.yaml", text);
  for (const char *planner : {"karc", "prioritized-opt"}) {
    SCOPED_TRACE(planner);
    expectWithinLimit(plan(inst, planner), inst);
  }
}

TEST_F(CliExtreme, GoalsBeyondTheRangeAreRefusedAtLoad) {
  // The 1e5 m goal ran for ever, 1e6 m took 3 GB, 3e6 m ended in bad_alloc: all are
  // refused before any work, within the limit, the earlier solution kept.
  const std::string f = data("far_1e5.yaml");
  KarcRun r = plan(f, "karc");
  expectBadInput(r, f + ":4: environment.max[0]: ", "must be within [-10000, 10000] m, got '100002'");
  EXPECT_LT(r.seconds, kLimit + kMargin);
  expectKept();
  for (const char *far : {"1000001", "3000001"}) {
    SCOPED_TRACE(far);
    const std::string g = write("far.yaml", "environment:\n  min: [0, 0]\n  max: [" + std::string(far) +
                                                ", 10]\nrobots:\n  - type: unicycle1\n    start: [1, 5, 0]\n"
                                                "    goal: [" +
                                                std::string(far) + ", 5, 0]\n");
    r = plan(g, "prioritized-opt");
    expectBadInput(r, g + ":3: environment.max[0]: ", "got '" + std::string(far) + "'");
    EXPECT_LT(r.seconds, kLimit + kMargin);
    expectKept();
  }
}

// --- 2. crashes: the numeric range -----------------------------------------------------

TEST_F(CliExtreme, HugeWorkspaceIsRefusedAtLoad) {
  const std::string f = data("huge_workspace.yaml");
  for (const char *planner : {"decoupled-rrt", "composite-rrt"}) {
    expectBadInput(plan(f, planner), f + ":4: environment.max[0]: ", "1e200");
    expectKept();
  }
}

TEST_F(CliExtreme, RrtPlannersPlanInTheWidestWorkspace) {
  for (const char *planner : {"decoupled-rrt", "composite-rrt"}) {
    SCOPED_TRACE(planner);
    expectWithinLimit(plan(data("wide_workspace.yaml"), planner), data("wide_workspace.yaml"));
  }
}

TEST_F(CliExtreme, SolutionStatesBeyondTheRangeAreRefusedAtLoad) {
  const std::string sol = data("state_1e308.yaml");
  expectBadInput(karc("check '" + data("line.yaml") + "' '" + sol + "'"),
                 sol + ":5: result[0].states[1][0]: ", "must be within [-1e+06, 1e+06]");
}

// --- 3. hangs ----------------------------------------------------------------------------

TEST_F(CliExtreme, RenderWorkFollowsThePictureNotTheCoordinates) {
  ASSERT_EQ(karc("render '" + data("wide_workspace.yaml") + "' -o '" + path("w.svg") + "'").rc, 0);
  EXPECT_LT(fs::file_size(path("w.svg")), 200'000u);
  // The workspace of 1e200 whose grid loop never ended is refused at load, no picture written.
  const std::string huge = data("huge_workspace.yaml");
  expectBadInput(karc("render '" + huge + "' -o '" + path("h.svg") + "'"), huge + ":4: environment.max[0]: ", "1e200");
  EXPECT_FALSE(fs::exists(path("h.svg")));
}

TEST_F(CliExtreme, OnlyRegularFilesAreRead) {
  const std::string fifo = path("fifo.yaml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expectBadInput(karc("check '" + fifo + "' '" + data("state_1e308.yaml") + "'"), fifo + ": ", "not a regular file");
  expectBadInput(karc("check /dev/zero '" + data("state_1e308.yaml") + "'"), "/dev/zero: ", "not a regular file");
  const std::string big = write("big.yaml", "");
  fs::resize_file(big, (std::uintmax_t{32} << 20) + 1); // sparse: no disk used
  expectBadInput(karc("check '" + big + "' '" + data("state_1e308.yaml") + "'"), big + ": ", "larger than 32 MiB");
}

// --- 4. outputs and data -------------------------------------------------------------------

TEST_F(CliExtreme, UnwritableOutputsAreFoundBeforePlanning) {
  const std::string inst = data("far_800m.yaml"), nowhere = path("missing/dir/out.yaml");
  // Planning this would take the whole limit: a quick exit shows nothing was planned.
  KarcRun r = karc("plan '" + inst + "' --time-limit 60 -o '" + nowhere + "'");
  expectBadInput(r, nowhere + ": --output: ", "cannot write");
  EXPECT_LT(r.seconds, 5.0);
  r = karc("plan '" + inst + "' --time-limit 60 -o '" + path("ok.yaml") + "' --stats '" + nowhere + "'");
  expectBadInput(r, nowhere + ": --stats: ", "cannot write");
  EXPECT_LT(r.seconds, 5.0);
  EXPECT_FALSE(fs::exists(path("ok.yaml")));
  fs::create_directories(path("adir"));
  expectBadInput(karc("plan '" + inst + "' -o '" + path("adir") + "'"), path("adir") + ": --output: ", "directory");
}

TEST_F(CliExtreme, OutputsNeverOverwriteInputsOrEachOther) {
  const std::string original = slurp(data("line.yaml"));
  const std::string inst = write("inst.yaml", original);
  expectBadInput(karc("plan '" + inst + "' -o '" + inst + "'"), inst + ": --output: ", "is the instance file");
  // The same file by another name.
  expectBadInput(karc("plan '" + inst + "' -o '" + dir_.string() + "/./inst.yaml'"), dir_.string() + "/./inst.yaml",
                 "is the instance file");
  expectBadInput(karc("plan '" + inst + "' -o '" + path("s.yaml") + "' --stats '" + inst + "'"),
                 inst + ": --stats: ", "is the instance file");
  const std::string both = write("both.yaml", "keep me\n");
  expectBadInput(karc("plan '" + inst + "' -o '" + both + "' --stats '" + both + "'"),
                 both + ": --stats: ", "is the solution file");
  const std::string svgNamed = write("inst.svg", original); // an instance named like a picture
  expectBadInput(karc("render '" + svgNamed + "' -o '" + svgNamed + "'"),
                 svgNamed + ": --output: ", "is an input file");
  EXPECT_EQ(slurp(inst), original);
  EXPECT_EQ(slurp(svgNamed), original);
  EXPECT_EQ(slurp(both), "keep me\n");
  EXPECT_FALSE(fs::exists(path("s.yaml")));
}

TEST_F(CliExtreme, OutputThroughASymlinkWritesItsTarget) {
  fs::create_directories(path("real"));
  const std::string target = write("real/sol.yaml", "old\n");
  fs::create_symlink("real/sol.yaml", path("link.yaml"));
  const KarcRun r = karc("plan '" + data("line.yaml") + "' --time-limit 30 -o '" + path("link.yaml") + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(path("link.yaml"))));
  EXPECT_EQ(karc("check -q '" + data("line.yaml") + "' '" + target + "'").rc, 0);
}

// --- 5. argument and message edges -----------------------------------------------------------

TEST_F(CliExtreme, OptionValuesAreCheckedWithReadableMessages) {
  const std::string inst = data("line.yaml"), out = " -o '" + path("s.yaml") + "'";
  KarcRun r = karc("plan '" + inst + "' --time-limit nan" + out);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--time-limit: expected a number from 0.001 to 1e+07, got 'nan'"), std::string::npos) << r.err;
  r = karc("plan '" + inst + "' --threads -1" + out);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--threads: must be from 0 to 1024, got -1"), std::string::npos) << r.err;
  r = karc("plan '" + inst + "' --segments 2.5" + out);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--segments: expected a whole number from 0 to 10000, got '2.5'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("s.yaml")));
}

TEST_F(CliExtreme, CommandLineMistakesAreNamed) {
  expectBadInput(karc("frob"), "unknown command 'frob'", "plan");
  expectBadInput(karc("scenario open-cross -o '" + path("s.yaml") + "'"),
                 "scenario open-cross: --robots: ", "missing robot count");
  expectBadInput(karc("render '" + data("line.yaml") + "' '' -o '" + path("r.svg") + "'"),
                 "'': SOLUTION: ", "empty file name");
  EXPECT_FALSE(fs::exists(path("s.yaml")));
  EXPECT_FALSE(fs::exists(path("r.svg")));
}

TEST_F(CliExtreme, YamlThatYamlCppLetsThroughIsRefused) {
  const std::string sol = data("state_1e308.yaml");
  const auto check = [&](const std::string &name) { return karc("check '" + data(name) + "' '" + sol + "'"); };
  expectBadInput(check("duplicate_key.yaml"),
                 data("duplicate_key.yaml") + ":8: robots[0].goal: ", "duplicate key (first at line 7)");
  expectBadInput(check("two_documents.yaml"), data("two_documents.yaml") + ":8: document: ", "a second YAML document");
  expectBadInput(check("unterminated_quote.yaml"),
                 data("unterminated_quote.yaml") + ":1: name: ", "quoted string is never closed");
  expectBadInput(check("nested_500.yaml"), data("nested_500.yaml") + ":", "nested too deeply");
}

// --- 6. undefined behaviour (the sanitizer build runs these too) ------------------------------

TEST_F(CliExtreme, HugeGoalToleranceWithRobotsAtTheirGoals) {
  for (const char *planner : {"karc", "prioritized-opt"}) {
    SCOPED_TRACE(planner);
    const KarcRun r = plan(data("at_goals_huge_tolerance.yaml"), planner);
    EXPECT_EQ(r.rc, 0) << r.out << r.err;
    EXPECT_EQ(karc("check -q '" + data("at_goals_huge_tolerance.yaml") + "' '" + path("sol.yaml") + "'").rc, 0);
  }
}

} // namespace
} // namespace karc::test
