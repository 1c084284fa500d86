#include "karc/bench/experiment.hpp"

#include "apps/karc_cli.hpp"
#include "karc/io/error.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <sys/wait.h>

namespace karc::bench {
namespace {

/// Stands in for `karc plan`'s own check (cmd_bench.cpp; the CLI tests below use the real one).
std::string anyOption(const std::string &name, const std::string &value) {
  if (name != "segments" && name != "kcbs-low-level")
    return "`karc plan` has no option --" + name;
  return value == "many" ? "not a number" : "";
}

Experiment parse(const std::string &yaml) { return parseExperiment(yaml, "exp.yaml", KARC_DATA_DIR, anyOption); }

std::string errorOf(const std::string &yaml) {
  try {
    parse(yaml);
  } catch (const InputError &e) {
    return e.what();
  }
  return "(no error)";
}

constexpr const char *kBase = R"(
name: tiny
time_limit: 10
seeds: 2
cases:
  - scenario: open-cross
    robots: [2, 4]
    models: [unicycle1, unicycle2]
  - instances: instances/dbcbs/swap2_unicycle_sphere.yaml
planners:
  - planner: karc
  - planner: karc
    label: karc-m2
    options: {segments: 2}
)";

TEST(Experiment, ExpandsCasesPlannersSeedsAndFreeFlowTrials) {
  const Experiment ex = parse(kBase);
  EXPECT_EQ(ex.name, "tiny");
  ASSERT_EQ(ex.cases.size(), 5u);
  EXPECT_EQ(ex.cases[0].name, "open-cross-2-unicycle1");
  EXPECT_EQ(ex.cases[0].group, "open-cross / unicycle1");
  EXPECT_EQ(ex.cases[3].name, "open-cross-4-unicycle2");
  EXPECT_EQ(ex.cases[4].name, "swap2_unicycle_sphere");
  EXPECT_EQ(ex.cases[4].robots, 2);
  EXPECT_EQ(ex.seeds, (std::vector<unsigned>{1, 2}));
  ASSERT_EQ(ex.planners.size(), 2u);
  EXPECT_EQ(ex.planners[1].options.at("segments"), "2");
  // Per case x planner x seed: one plan trial and one free-flow trial per robot.
  const size_t robots = 2 + 4 + 2 + 4 + 2;
  EXPECT_EQ(ex.trials.size(), 2 * 2 * (5 + robots));
  EXPECT_EQ(ex.trials[0].key, "open-cross-2-unicycle1.karc.s1");
  EXPECT_EQ(ex.trials[1].key, "open-cross-2-unicycle1.karc.s1.r0");
  EXPECT_EQ(ex.trials[1].kind, TrialKind::FreeFlow);
  for (size_t i = 0; i < ex.trials.size(); ++i)
    EXPECT_EQ(ex.trials[i].index, static_cast<int>(i));
  // Straight line: each unicycle1 of the 2-robot cross crosses the square at v_max.
  EXPECT_GT(ex.cases[0].straightCost, 0.0);
  EXPECT_NEAR(ex.cases[0].straightCost, 2 * ex.cases[0].straightMakespan, 1e-9);
}

TEST(Experiment, FingerprintFollowsWhatDeterminesResults) {
  const Experiment a = parse(kBase);
  std::string other = kBase;
  other.replace(other.find("seeds: 2"), 8, "seeds: 3");
  EXPECT_NE(a.fingerprint, parse(other).fingerprint);
  std::string renamed = kBase;
  renamed.replace(renamed.find("name: tiny"), 10, "name: other");
  EXPECT_EQ(a.fingerprint, parse(renamed).fingerprint);
}

TEST(Experiment, FolderOfInstancesKeepsTheOnesKarcCannotLoadAsSkipped) {
  const Experiment ex = parse("time_limit: 5\nseeds: [3]\nfree_flow: false\ncases:\n  - instances: instances/dbcbs\n"
                              "planners:\n  - planner: karc\n");
  ASSERT_GT(ex.cases.size(), 50u);
  size_t ok = 0;
  for (const Case &c : ex.cases) {
    EXPECT_EQ(c.scenario, "dbcbs");
    ok += c.error.empty();
  }
  EXPECT_GT(ok, 0u);
  EXPECT_EQ(ex.trials.size(), ok);
}

TEST(Experiment, BadInputNamesFileLineAndField) {
  EXPECT_EQ(errorOf("seeds: 2\ncases: []\nplanners: []\n"), "exp.yaml:1: time_limit: missing key");
  EXPECT_EQ(errorOf(std::string(kBase) + "typo: 1\n").substr(0, 34), "exp.yaml:15: typo: unknown key (kn");
  std::string bad = kBase;
  bad.replace(bad.find("planner: karc\n"), 13, "planner: nope");
  EXPECT_NE(errorOf(bad).find("planners[0].planner: unknown planner 'nope'"), std::string::npos);
  bad = kBase;
  bad.replace(bad.find("segments: 2"), 11, "segmnts: 2");
  EXPECT_NE(errorOf(bad).find("planners[1].options.segmnts: `karc plan` has no option --segmnts"), std::string::npos);
  bad = kBase;
  bad.replace(bad.find("segments: 2"), 11, "segments: many");
  EXPECT_NE(errorOf(bad).find("planners[1].options.segments: not a number"), std::string::npos);
  bad = kBase;
  bad.replace(bad.find("segments: 2"), 11, "seed: 2");
  EXPECT_NE(errorOf(bad).find("set by the harness"), std::string::npos);
  bad = kBase;
  bad.replace(bad.find("robots: [2, 4]"), 14, "robots: [3]");
  EXPECT_NE(errorOf(bad).find("exp.yaml:6: cases[0]:"), std::string::npos);
  bad = kBase;
  bad.replace(bad.find("label: karc-m2"), 14, "label: karc");
  EXPECT_NE(errorOf(bad).find("two planners labelled 'karc'"), std::string::npos);
  EXPECT_NE(errorOf("time_limit: 1\nseeds: 1\ncases:\n  - instances: nowhere/\nplanners:\n  - planner: karc\n")
                .find("no such file or folder 'nowhere/'"),
            std::string::npos);
  EXPECT_NE(errorOf("time_limit: -1\nseeds: 1\n").find("time_limit: must be in"), std::string::npos);
  EXPECT_NE(errorOf("time_limit: 1\nseeds: 2\ngive_up: 3\n").find("give_up"), std::string::npos);
}

TEST(Experiment, ShippedExperimentsRead) {
  const std::filesystem::path bench = std::filesystem::path(KARC_DATA_DIR).parent_path() / "bench";
  const Experiment quick = loadExperiment((bench / "quick.yaml").string(), anyOption);
  EXPECT_EQ(quick.cases.size(), 13u);
  EXPECT_EQ(quick.seeds.size(), 3u);
  const Experiment paper = loadExperiment((bench / "paper.yaml").string(), anyOption);
  EXPECT_EQ(paper.cases.size(), 10u + 8u + 5u + 1u);
  EXPECT_EQ(paper.seeds.size(), 20u);
  EXPECT_EQ(paper.timeLimit, 600.0);
  const Experiment dbcbs = loadExperiment((bench / "dbcbs.yaml").string(), anyOption);
  EXPECT_GT(dbcbs.cases.size(), 50u);
  EXPECT_EQ(dbcbs.timeLimit, 300.0);
  const Experiment scale = loadExperiment((bench / "scale.yaml").string(), anyOption);
  EXPECT_EQ(scale.cases.size(), 6u);
  EXPECT_EQ(scale.threads, 2);
  const Experiment compare = loadExperiment((bench / "compare.yaml").string(), anyOption);
  EXPECT_EQ(compare.cases.size(), 10u + 8u + 5u);
  EXPECT_EQ(compare.giveUp, 3);
  EXPECT_EQ(compare.timeLimit, 120.0);
}

TEST(Experiment, ShippedExperimentsTakeOnlyRealPlanOptions) {
  // The real check: `karc bench --list` refuses options `karc plan` does not have.
  const std::filesystem::path bench = std::filesystem::path(KARC_DATA_DIR).parent_path() / "bench";
  for (const char *file : {"quick.yaml", "paper.yaml", "dbcbs.yaml", "scale.yaml", "compare.yaml"}) {
    const std::string cmd =
        std::string(KARC_BINARY) + " bench '" + (bench / file).string() + "' --list >/dev/null 2>&1";
    const int status = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << file;
  }
}

// `karc bench` checks each planner option with `karc plan`'s own declarations (name, type,
// range) when it loads the file: one line naming file, line and field, exit 2, nothing run.
TEST(Experiment, PlannerOptionsCheckedByKarcPlanAtLoad) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "karc_experiment_options";
  std::filesystem::create_directories(dir);
  const std::string head = "time_limit: 1\nseeds: 1\ncases:\n  - scenario: open-cross\n    robots: 2\n"
                           "planners:\n  - planner: karc\n    options:\n";
  const std::pair<const char *, const char *> bad[] = {
      {"segmnts: 2", "planners[0].options.segmnts: `karc plan` has no option --segmnts"},
      {"segments: four", "planners[0].options.segments: `karc plan` refuses it: --segments: expected a whole number "
                         "from 0 to 10000, got 'four'"},
      {"improve: 500",
       "planners[0].options.improve: `karc plan` refuses it: --improve: must be from 0 to 100, got 500"},
      {"focal: .nan", "planners[0].options.focal: `karc plan` refuses it: --focal: expected a number from 1 to 100, "
                      "got '.nan'"},
      {"kcbs-low-level: bfs", "planners[0].options.kcbs-low-level: `karc plan` refuses it: --kcbs-low-level: bfs not "
                              "in {sipp,rrt}"},
      {"shorten-rrt: maybe",
       "planners[0].options.shorten-rrt: `karc plan` refuses it: Could not convert: --shorten-rrt = maybe"},
      {"segments: [1]",
       "planners[0].options.segments: expected one value (a number, word or true/false), not a list or map"},
  };
  for (const auto &[option, message] : bad) {
    const std::filesystem::path file = dir / "exp.yaml";
    std::ofstream(file) << head << "      " << option << "\n";
    const test::KarcRun r = test::runKarc(dir, "bench '" + file.string() + "' --list");
    EXPECT_EQ(r.rc, 2) << option;
    EXPECT_EQ(r.out, "") << option;
    EXPECT_EQ(r.err.rfind("error: " + file.string() + ":9: " + message, 0), 0u) << option << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  std::ofstream(dir / "exp.yaml") << head << "      segments: 4\n      shorten-rrt: false\n      focal: 1.5\n";
  EXPECT_EQ(test::runKarc(dir, "bench '" + (dir / "exp.yaml").string() + "' --list").rc, 0);
  std::filesystem::remove_all(dir);
}

TEST(Experiment, Shards) {
  EXPECT_EQ(parseShard("0/1"), (std::pair<int, int>{0, 1}));
  EXPECT_EQ(parseShard("3/4"), (std::pair<int, int>{3, 4}));
  for (const char *bad : {"4/4", "-1/2", "1", "a/b", "1/0", "1/2x", "/2"})
    EXPECT_THROW(parseShard(bad), InputError) << bad;
}

} // namespace
} // namespace karc::bench
