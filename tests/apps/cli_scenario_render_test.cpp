// karc scenario, karc render and karc plan's output streams end to end through the executable.
#include "karc/io/instance.hpp"
#include "karc_cli.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

namespace karc {
namespace {

namespace fs = std::filesystem;

class CliScenarioRender : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("karc_scen_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string &name) const { return (dir_ / name).string(); }
  /// Exit code of `karc ARGS`, its stdout and stderr kept in out_/err_.
  int karc(const std::string &args) {
    const test::KarcRun r = test::runKarc(dir_, args);
    out_ = r.out;
    err_ = r.err;
    return r.rc;
  }
  static std::string read(const std::string &p) { return test::slurp(p); }
  /// Exit 2 with a single "error: ..." line.
  void expectBadInput(const std::string &args) {
    EXPECT_EQ(karc(args), 2) << args;
    EXPECT_EQ(err_.rfind("error: ", 0), 0u) << args << ": " << err_;
    EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << args << ": " << err_;
  }

  fs::path dir_;
  std::string out_, err_;
};

TEST_F(CliScenarioRender, ScenarioWritesALoadableProblemFile) {
  ASSERT_EQ(karc("scenario cluttered-cross --robots 8 --model unicycle2 -o " + path("c.yaml")), 0) << err_;
  const Instance inst = loadInstance(path("c.yaml"));
  EXPECT_EQ(inst.name, "cluttered_cross_8_unicycle2");
  EXPECT_EQ(inst.robots.size(), 8u);
  EXPECT_EQ(inst.env.obstacles.size(), 9u);
  ASSERT_EQ(karc("scenario quadrotor-inlet -n 2 -o " + path("q.yaml")), 0) << err_;
  EXPECT_EQ(loadInstance(path("q.yaml")).env.dim, 3);
}

TEST_F(CliScenarioRender, ScenarioListPrintsTheNames) {
  ASSERT_EQ(karc("scenario --list"), 0);
  EXPECT_EQ(out_, "open-cross\ncluttered-cross\nquadrotor-cross\nquadrotor-inlet\npocket\nmaze\n");
}

TEST_F(CliScenarioRender, ScenarioBadInputIsExitTwo) {
  const std::string o = " -o " + path("x.yaml");
  expectBadInput("scenario no-such --robots 4" + o);
  expectBadInput("scenario open-cross --robots 3" + o);
  expectBadInput("scenario open-cross --robots 0" + o);
  expectBadInput("scenario open-cross" + o);
  expectBadInput("scenario open-cross --robots 4 --model quadrotor" + o);
  expectBadInput("scenario quadrotor-inlet --robots 4" + o);
  expectBadInput("scenario open-cross --robots 4");
  expectBadInput("scenario --robots 4" + o);
  expectBadInput("scenario open-cross --robots 4 -o " + path("missing/dir/x.yaml"));
  EXPECT_FALSE(fs::exists(path("x.yaml")));
}

TEST_F(CliScenarioRender, RenderDrawsInstanceAndSolution) {
  ASSERT_EQ(karc("scenario open-cross -n 2 -o " + path("i.yaml")), 0) << err_;
  ASSERT_EQ(karc("render " + path("i.yaml") + " -o " + path("i.svg")), 0) << err_;
  const std::string svg = read(path("i.svg"));
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("open_cross_2"), std::string::npos);

  // Both robots wait one step at their starts: valid start, goal missed.
  std::ofstream(path("s.yaml")) << "planner: wait\nresult:\n"
                                << "  - states: [[1, 3, 0], [1, 3, 0]]\n    actions: [[0, 0]]\n    durations: [0.1]\n"
                                << "  - states: [[5, 3, 3.141592653589793], [5, 3, 3.141592653589793]]\n"
                                << "    actions: [[0, 0]]\n    durations: [0.1]\n";
  ASSERT_EQ(karc("render " + path("i.yaml") + " " + path("s.yaml") + " -o " + path("s.SVG")), 0) << err_;
  EXPECT_NE(out_.find("invalid: 2 violations"), std::string::npos) << out_;
  const std::string sol = read(path("s.SVG"));
  EXPECT_NE(sol.find("planner wait"), std::string::npos);
  EXPECT_NE(sol.find("class=\"violations\""), std::string::npos);
}

TEST_F(CliScenarioRender, RenderBadInputIsExitTwo) {
  ASSERT_EQ(karc("scenario open-cross -n 2 -o " + path("i.yaml")), 0) << err_;
  expectBadInput("render " + path("i.yaml") + " -o " + path("i.png"));
  expectBadInput("render " + path("i.yaml") + " -o " + path("noextension"));
  expectBadInput("render " + path("missing.yaml") + " -o " + path("i.svg"));
  std::ofstream(path("short.yaml")) << "result:\n  - states: [[1, 3, 0]]\n";
  expectBadInput("render " + path("i.yaml") + " " + path("short.yaml") + " -o " + path("i.svg"));
  expectBadInput("render " + path("i.yaml") + " -o " + path("missing/dir/i.svg"));
  EXPECT_FALSE(fs::exists(path("i.svg")));
}

// Progress goes to stderr, through the logger, so that stdout keeps only the summary
// line; --verbose shows K-ARC's parameters first.
TEST_F(CliScenarioRender, PlanLogsOnStderrOnly) {
  ASSERT_EQ(karc("scenario open-cross -n 2 -o " + path("i.yaml")), 0) << err_;
  const std::string plan = "plan " + path("i.yaml") + " --seed 1 --threads 1 -o " + path("s.yaml");
  ASSERT_EQ(karc(plan), 0) << err_;
  EXPECT_EQ(out_.rfind("karc: solved in ", 0), 0u) << out_;
  EXPECT_EQ(std::count(out_.begin(), out_.end(), '\n'), 1) << out_;
  EXPECT_EQ(err_, "");
  const std::string quiet = read(path("s.yaml"));
  ASSERT_EQ(karc(plan + " --verbose"), 0) << err_;
  EXPECT_EQ(std::count(out_.begin(), out_.end(), '\n'), 1) << out_;
  EXPECT_NE(err_.find("] parameters: "), std::string::npos) << err_;
  EXPECT_NE(err_.find(" segment_length=3.5 "), std::string::npos) << err_;
  EXPECT_NE(err_.find("] guides: 2 robots"), std::string::npos) << err_;
  EXPECT_EQ(read(path("s.yaml")), quiet); // logging changes no answer
}

} // namespace
} // namespace karc
