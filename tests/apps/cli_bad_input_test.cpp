// `karc check` on bad files: the real binary must exit 2 with exactly one line on stderr
// naming the file, the line (where there is one) and the field; 0 and 1 on good files.
#include "karc_cli.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using karc::test::KarcRun;

/// A bad file: its text and the expected "LINE: FIELD" of the error, and a word of the message.
struct BadCase {
  std::string name, text;
  int line;
  std::string field, what;
};

class CliCheck : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("karc_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::string write(const std::string &name, const std::string &text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  /// Run `karc ARGS` (ARGS already shell-quoted).
  static KarcRun karc(const std::string &args) { return karc::test::runKarc(dir_, args); }
  static KarcRun check(const std::string &instance, const std::string &solution) {
    return karc("check '" + instance + "' '" + solution + "'");
  }

  /// Exit 2 and one stderr line "error: FILE[:LINE]: FIELD: ..." (line 0: none; -1: any).
  static void expectBadInput(const KarcRun &r, const std::string &file, int line, const std::string &field,
                             const std::string &what = "") {
    EXPECT_EQ(r.rc, 2) << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
    std::string prefix = "error: " + file;
    if (line > 0)
      prefix += ":" + std::to_string(line);
    if (line >= 0) {
      prefix += ": ";
      if (!field.empty())
        prefix += field + ": ";
      EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << "expected prefix '" << prefix << "' in\n" << r.err;
    } else {
      EXPECT_EQ(r.err.rfind(prefix + ":", 0), 0u) << r.err;
      EXPECT_NE(r.err.find(": " + field), std::string::npos) << r.err;
    }
    if (!what.empty())
      EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }

  static void expectProblemsRejected(const std::vector<BadCase> &cases);

  static inline fs::path dir_;
};

// Lines: 1 environment, 5 obstacle, 9 robot entry, 10 start, 11 goal.
const std::string kInstance = R"(environment:
  min: [0, 0]
  max: [3, 3]
  obstacles:
    - type: box
      center: [2, 2]
      size: [0.5, 0.5]
robots:
  - type: unicycle1
    start: [1, 1, 0]
    goal: [1.2, 1, 0]
)";

// Lines: 1 result, 2 entry, 3-5 states, 6 actions, 7-8 controls, 9 durations.
const std::string kSolution = R"(result:
  - states:
      - [1, 1, 0]
      - [1.05, 1, 0]
      - [1.1, 1, 0]
    actions:
      - [0.5, 0]
      - [0.5, 0]
    durations: [0.1, 0.1]
)";

std::string replace(std::string s, const std::string &from, const std::string &to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

TEST_F(CliCheck, ValidSolutionExitsZero) {
  const KarcRun r = check(write("valid.yaml", kInstance), write("valid_sol.yaml", kSolution));
  EXPECT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out.rfind("valid: 0 violations", 0), 0u) << r.out;
}

TEST_F(CliCheck, InvalidSolutionExitsOneAndListsViolations) {
  const KarcRun r = check(write("valid.yaml", kInstance),
                          write("late_sol.yaml", replace(kSolution, "durations: [0.1, 0.1]", "durations: [0.1, 0.2]")));
  EXPECT_EQ(r.rc, 1) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("robot 0 step 1 t=0.1: duration:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("invalid: "), std::string::npos) << r.out;
}

/// Each problem file must be rejected (exit 2) with the expected location.
void CliCheck::expectProblemsRejected(const std::vector<BadCase> &cases) {
  const std::string sol = write("any_sol.yaml", kSolution);
  for (const auto &c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = write(c.name + ".yaml", c.text);
    expectBadInput(check(path, sol), path, c.line, c.field, c.what);
  }
}

TEST_F(CliCheck, ProblemSyntaxAndKeys) {
  expectProblemsRejected({
      {"malformed", "environment:\n  min: [0, 0\n  max: [3, 3]\n", -1, "malformed YAML"},
      {"tabs", replace(kInstance, "    start", "\tstart"), -1, "malformed YAML"},
      {"list_root", "- 1\n- 2\n", 1, "document", "expected a map"},
      {"scalar_root", "hello\n", 1, "document", "expected a map"},
      {"empty_doc", "# nothing here\n", 0, "document", "empty file"},
      {"no_environment", kInstance.substr(kInstance.find("robots:")), 1, "environment", "missing key"},
      {"no_robots", kInstance.substr(0, kInstance.find("robots:")), 1, "robots", "missing key"},
      {"empty_robots", kInstance.substr(0, kInstance.find("robots:")) + "robots: []\n", 8, "robots"},
      {"robot_scalar", kInstance.substr(0, kInstance.find("robots:")) + "robots:\n  - unicycle1\n", 9, "robots[0]",
       "expected a map"},
      {"no_start", replace(kInstance, "    start: [1, 1, 0]\n", ""), 9, "robots[0].start", "missing key"},
      {"no_goal", replace(kInstance, "    goal: [1.2, 1, 0]\n", ""), 9, "robots[0].goal", "missing key"},
      {"no_type", replace(kInstance, "  - type: unicycle1\n    start", "  - start"), 9, "robots[0].type",
       "missing key"},
      {"no_min", replace(kInstance, "  min: [0, 0]\n", ""), 2, "environment.min", "missing key"},
      {"no_max", replace(kInstance, "  max: [3, 3]\n", ""), 2, "environment.max", "missing key"},
      {"env_scalar", "environment: 5\n" + kInstance.substr(kInstance.find("robots:")), 1, "environment",
       "expected a map"},
      {"obstacles_scalar", replace(kInstance, "  obstacles:\n", "  obstacles: 7\n  other:\n"), 4,
       "environment.obstacles", "expected a list"},
      {"obstacle_no_size", replace(kInstance, "      size: [0.5, 0.5]\n", ""), 5, "environment.obstacles[0].size",
       "missing key"},
      {"obstacle_type", replace(kInstance, "type: box", "type: cone"), 5, "environment.obstacles[0].type",
       "unknown obstacle type 'cone'"},
      {"name_map", "name: {a: 1}\n" + kInstance, 1, "name", "expected a string"},
  });
}

TEST_F(CliCheck, ProblemShapesAndNumbers) {
  expectProblemsRejected({
      {"start_2_numbers", replace(kInstance, "start: [1, 1, 0]", "start: [1, 1]"), 10, "robots[0].start",
       "expected 3 numbers"},
      {"start_not_list", replace(kInstance, "start: [1, 1, 0]", "start: 1 1 0"), 10, "robots[0].start",
       "expected a list"},
      {"obstacle_3d", replace(kInstance, "center: [2, 2]", "center: [2, 2, 0]"), 6, "environment.obstacles[0].center",
       "expected 2 numbers"},
      {"max_length", replace(kInstance, "max: [3, 3]", "max: [3, 3, 3]"), 3, "environment.max"},
      {"min_1d", replace(kInstance, "min: [0, 0]", "min: [0]"), 2, "environment.min"},
      {"max_below_min", replace(kInstance, "max: [3, 3]", "max: [3, 0]"), 3, "environment.max"},
      {"nan", replace(kInstance, "start: [1, 1, 0]", "start: [1, 1, .nan]"), 10, "robots[0].start[2]", "finite"},
      {"inf", replace(kInstance, "goal: [1.2, 1, 0]", "goal: [.inf, 1, 0]"), 11, "robots[0].goal[0]", "finite"},
      {"neg_inf", replace(kInstance, "max: [3, 3]", "max: [3, -.Inf]"), 3, "environment.max[1]", "finite"},
      {"string_number", replace(kInstance, "min: [0, 0]", "min: [0, zero]"), 2, "environment.min[1]",
       "expected a number, got 'zero'"},
      {"huge_number", replace(kInstance, "min: [0, 0]", "min: [0, 1e999]"), 2, "environment.min[1]"},
      {"null_number", replace(kInstance, "min: [0, 0]", "min: [0, ~]"), 2, "environment.min[1]"},
      {"list_number", replace(kInstance, "min: [0, 0]", "min: [0, [1]]"), 2, "environment.min[1]"},
      {"neg_box", replace(kInstance, "size: [0.5, 0.5]", "size: [-0.5, 0.5]"), 7, "environment.obstacles[0].size",
       "positive"},
      {"zero_box", replace(kInstance, "size: [0.5, 0.5]", "size: [0.5, 0]"), 7, "environment.obstacles[0].size",
       "positive"},
      {"neg_sphere", replace(replace(kInstance, "type: box", "type: sphere"), "size: [0.5, 0.5]", "size: [-0.3]"), 7,
       "environment.obstacles[0].size", "positive"},
      {"empty_sphere", replace(replace(kInstance, "type: box", "type: sphere"), "size: [0.5, 0.5]", "size: []"), 7,
       "environment.obstacles[0].size"},
      {"neg_radius", kInstance + "    radius: -0.1\n", 12, "robots[0].radius", "positive"},
      {"zero_radius", kInstance + "    radius: 0\n", 12, "robots[0].radius", "positive"},
      {"neg_tolerance", kInstance + "goal_tolerance: -1\n", 12, "goal_tolerance", "positive"},
  });
}

TEST_F(CliCheck, ProblemModelsAndGeometry) {
  const std::string robot2 = "  - type: unicycle1\n    start: [1.3, 1, 0]\n    goal: [2.5, 1, 0]\n";
  expectProblemsRejected({
      {"model_3d_in_2d", replace(kInstance, "type: unicycle1", "type: quadrotor"), 9, "robots[0].type", "3D"},
      {"unknown_model", replace(kInstance, "type: unicycle1", "type: unicycle9"), 9, "robots[0].type",
       "unknown model 'unicycle9'"},
      {"trailer", replace(kInstance, "type: unicycle1", "type: car_first_order_with_1_trailers_0"), 10,
       "robots[0].start", "expected 4 numbers for model 'car_first_order_with_1_trailers_0', got 3"},
      {"newline_model", replace(kInstance, "type: unicycle1", "type: \"uni\\ncycle\""), 9, "robots[0].type",
       "unknown model 'uni\\ncycle'"},
      {"long_model", replace(kInstance, "type: unicycle1", "type: " + std::string(5000, 'x')), 9, "robots[0].type",
       "..."},
      {"start_in_obstacle", replace(kInstance, "start: [1, 1, 0]", "start: [2, 2, 0]"), 9, "robots[0].start",
       "collides with obstacle 0 (environment.obstacles[0] at line 5)"},
      {"goal_in_obstacle", replace(kInstance, "goal: [1.2, 1, 0]", "goal: [2, 1.6, 0]"), 9, "robots[0].goal",
       "collides with obstacle 0"},
      {"start_outside", replace(kInstance, "start: [1, 1, 0]", "start: [3.5, 1, 0]"), 9, "robots[0].start",
       "outside the workspace"},
      {"starts_overlap", kInstance + robot2, 12, "robots[1].start", "robot 1 overlaps robot 0"},
      {"state_bounds",
       replace(replace(replace(kInstance, "unicycle1", "unicycle2"), "start: [1, 1, 0]", "start: [1, 1, 0, 0.6, 0]"),
               "goal: [1.2, 1, 0]", "goal: [1.5, 1, 0, 0, 0]"),
       9, "robots[0].start", "outside the model's bounds"},
  });
}

TEST_F(CliCheck, UnreadableFilesExitTwoWithOneLine) {
  const std::string inst = write("valid.yaml", kInstance), sol = write("valid_sol.yaml", kSolution);
  const std::string empty = write("empty.yaml", "");
  expectBadInput(check(empty, sol), empty, 0, "document", "empty file");
  expectBadInput(check(inst, empty), empty, 0, "document", "empty file");
  const std::string d = (dir_ / "a_directory").string();
  fs::create_directories(d);
  expectBadInput(check(d, sol), d, 0, "", "is a directory");
  expectBadInput(check(inst, d), d, 0, "", "is a directory");
  const std::string missing = (dir_ / "missing.yaml").string();
  expectBadInput(check(missing, sol), missing, 0, "", "no such file");
  expectBadInput(check(inst, missing), missing, 0, "", "no such file");
}

TEST_F(CliCheck, BadSolutionFilesExitTwoWithOneLine) {
  const std::string entry2 = kSolution.substr(kSolution.find("  - states:"));
  const std::vector<BadCase> cases = {
      {"malformed", "result:\n  - states: [[1, 1, 0]\n", -1, "malformed YAML"},
      {"list_root", "- states: []\n", 1, "document", "expected a map"},
      {"no_result", "planner: x\n", 1, "result", "missing key"},
      {"result_map", "result: {states: []}\n", 1, "result", "expected a list"},
      {"two_entries", kSolution + entry2, 2, "result", "has 2 entries but the instance has 1 robots"},
      {"no_entries", "result: []\n", 1, "result", "has 0 entries"},
      {"entry_scalar", "result:\n  - 5\n", 2, "result[0]", "expected a map"},
      {"no_states", "result:\n  - actions: []\n", 2, "result[0].states", "missing key"},
      {"empty_states", "result:\n  - states: []\n", 2, "result[0].states", "non-empty"},
      {"state_2_numbers", replace(kSolution, "[1.05, 1, 0]", "[1.05, 1]"), 4, "result[0].states[1]",
       "expected 3 numbers"},
      {"state_nan", replace(kSolution, "[1.05, 1, 0]", "[.NaN, 1, 0]"), 4, "result[0].states[1][0]", "finite"},
      {"state_string", replace(kSolution, "[1.05, 1, 0]", "[1.05, one, 0]"), 4, "result[0].states[1][1]",
       "expected a number"},
      {"one_action", replace(kSolution, "      - [0.5, 0]\n      - [0.5, 0]\n", "      - [0.5, 0]\n"), 7,
       "result[0].actions", "expected 2 controls for 3 states, got 1"},
      {"no_actions", replace(kSolution, "    actions:\n      - [0.5, 0]\n      - [0.5, 0]\n", ""), 2,
       "result[0].actions", "got 0"},
      {"actions_scalar", replace(kSolution, "    actions:\n      - [0.5, 0]\n      - [0.5, 0]\n", "    actions: 3\n"),
       6, "result[0].actions", "expected a list"},
      {"action_3_numbers", replace(kSolution, "      - [0.5, 0]\n", "      - [0.5, 0, 1]\n"), 7, "result[0].actions[0]",
       "expected 2 numbers"},
      {"action_inf", replace(kSolution, "      - [0.5, 0]\n", "      - [0.5, -.inf]\n"), 7, "result[0].actions[0][1]",
       "finite"},
      {"one_duration", replace(kSolution, "[0.1, 0.1]", "[0.1]"), 9, "result[0].durations", "expected 2 durations"},
      {"durations_string", replace(kSolution, "[0.1, 0.1]", "fast"), 9, "result[0].durations", "expected a list"},
      {"solved_maybe", "solved: maybe\n" + kSolution, 1, "solved", "expected true or false"},
      {"planner_list", "planner: [a]\n" + kSolution, 1, "planner", "expected a string"},
  };
  const std::string inst = write("valid.yaml", kInstance);
  for (const auto &c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = write("sol_" + c.name + ".yaml", c.text);
    expectBadInput(check(inst, path), path, c.line, c.field, c.what);
  }
}

TEST_F(CliCheck, MissingArgumentsExitTwo) {
  EXPECT_EQ(karc("check '" + write("valid.yaml", kInstance) + "'").rc, 2);
  EXPECT_EQ(karc("check").rc, 2);
  EXPECT_EQ(karc("").rc, 2);
}

} // namespace
