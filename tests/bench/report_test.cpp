#include "karc/bench/report.hpp"

#include "karc/io/error.hpp"
#include "text_util.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>
#include <unistd.h>

namespace karc::bench {
namespace {

namespace fs = std::filesystem;

using test::count;
using test::readAll;

constexpr const char *kExperiment = R"(name: synthetic
time_limit: 10
seeds: 3
cases:
  - scenario: open-cross
    robots: [2, 4]
planners:
  - planner: karc
  - planner: decoupled-rrt
    label: rrt
)";

/// A database with known numbers: karc solves everything in 1, 2, 3 s at cost 10 per robot;
/// rrt takes twice as long at 1.5 times the cost, and its third seed on 4 robots times out.
/// Free flow: every robot alone costs 4.
fs::path syntheticDatabase(const fs::path &dir) {
  const Experiment ex = parseExperiment(kExperiment, "synthetic.yaml", ".",
                                        [](const std::string &, const std::string &) { return std::string(); });
  const fs::path path = dir / "synthetic.db";
  fs::remove(path);
  Database db(path.string());
  db.initialize(ex, kExperiment);
  RunRow run;
  run.host = "testhost";
  run.cpu = "Test CPU";
  run.cores = 2;
  run.memoryMiB = 1024;
  run.karcVersion = "abc123";
  run.shard = "0/1";
  const int id = db.beginRun(run);
  db.exec("BEGIN");
  for (const Trial &t : ex.trials) {
    const Case &c = ex.cases[static_cast<size_t>(t.caseIndex)];
    const bool rrt = t.plannerIndex == 1;
    TrialRow row;
    row.index = t.index;
    row.key = t.key;
    row.kind = kindName(t.kind);
    row.caseName = c.name;
    row.planner = ex.planners[static_cast<size_t>(t.plannerIndex)].label;
    row.seed = t.seed;
    row.robot = t.robot;
    row.runId = id;
    row.status = "solved";
    if (t.kind == TrialKind::FreeFlow) {
      row.runtime = 0.1;
      row.cost = row.makespan = 4.0;
    } else if (rrt && c.robots == 4 && t.seed == 3) {
      row.status = "timeout";
      row.runtime = 10.0;
    } else {
      row.runtime = (rrt ? 2.0 : 1.0) * t.seed;
      row.cost = (rrt ? 15.0 : 10.0) * c.robots;
      row.makespan = 6.0;
      row.conflicts = c.robots;
    }
    row.firstSolution = row.status == "solved" ? row.runtime : kNone;
    db.record(row);
  }
  db.exec("COMMIT");
  db.endRun(id, 0.5);
  return path;
}

std::string findChromium() {
  for (const char *p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (::access(p, X_OK) == 0)
      return p;
  return "";
}

TEST(Report, TablesHoldTheMediansRatiosAndReferences) {
  const fs::path dir = fs::temp_directory_path() / ("karc_report_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const Results r = readResults(syntheticDatabase(dir).string());
  const std::string page = renderReport({r});
  EXPECT_EQ(page, renderReport({r}));
  // One group, four charts; two series each; 2 robot counts x 2 planners points per chart.
  test::expectStandalonePage(page, 4);
  EXPECT_NE(page.find("Test CPU"), std::string::npos);
  EXPECT_NE(page.find("abc123"), std::string::npos);
  EXPECT_EQ(count(page, "<g class=\"series\""), 8u);
  EXPECT_EQ(count(page, "<circle"), 16u);
  // Table I row of rrt on 4 robots: 2/3 solved, runtime avg of 2, 4, 10, one timeout.
  EXPECT_NE(page.find("rrt</td><td>2/3</td><td>5.33 / 4.16</td>"), std::string::npos);
  EXPECT_NE(page.find("<td>1 timeout</td>"), std::string::npos);
  // Against free flow: karc on 4 robots costs 40 against 4 x 4 = 16 alone.
  EXPECT_NE(page.find("<td>2.50</td>"), std::string::npos);
  // Ratios of medians against karc: runtime 2.00 on both cases (4 robots: median of 2, 4, 10
  // over median of 1, 2, 3), cost 1.50.
  EXPECT_EQ(count(page, "<td>2.00</td><td>1.50</td>"), 3u);
  fs::remove_all(dir);
}

TEST(Report, KarcReportWritesThePageOrNothing) {
  const fs::path dir = fs::temp_directory_path() / ("karc_report_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path db = syntheticDatabase(dir);
  auto karc = [&](const std::string &args) {
    return WEXITSTATUS(std::system(
        (std::string(KARC_BINARY) + " report " + args + " >'" + (dir / "out.txt").string() + "' 2>&1").c_str()));
  };
  EXPECT_EQ(karc("'" + db.string() + "' -o '" + (dir / "r.html").string() + "'"), 0);
  EXPECT_NE(readAll(dir / "r.html").find("<h2>synthetic</h2>"), std::string::npos);
  std::ofstream(dir / "keep.html") << "old";
  EXPECT_EQ(karc("'" + (dir / "nope.db").string() + "' -o '" + (dir / "keep.html").string() + "'"), 2);
  EXPECT_EQ(readAll(dir / "out.txt"), "error: " + (dir / "nope.db").string() + ": no such database\n");
  EXPECT_EQ(readAll(dir / "keep.html"), "old");
  EXPECT_EQ(karc("'" + (dir / "keep.html").string() + "' -o '" + (dir / "x.html").string() + "'"), 2);
  EXPECT_FALSE(fs::exists(dir / "x.html"));
  fs::remove_all(dir);
}

TEST(Report, PageRendersInHeadlessChromium) {
  const std::string chromium = findChromium();
  if (chromium.empty())
    GTEST_SKIP() << "Chromium not found (/usr/bin/chromium): install Debian's chromium package "
                    "(scripts/install-deps.sh --test) to run the report's browser test";
  const fs::path dir = fs::temp_directory_path() / ("karc_report_browser_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path page = dir / "report.html";
  const std::string html = renderReport({readResults(syntheticDatabase(dir).string())});
  std::ofstream(page) << html;
  auto run = [&](const std::string &mode) {
    const std::string cmd = "'" + chromium +
                            "' --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking "
                            "--disable-component-update --disable-sync --user-data-dir='" +
                            (dir / "profile").string() + "' --window-size=1400,2000 " + mode + " 'file://" +
                            page.string() + "' >'" + (dir / "dom.html").string() + "' 2>'" +
                            (dir / "stderr.txt").string() + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << readAll(dir / "stderr.txt");
    return readAll(dir / "dom.html");
  };
  const std::string dom = run("--dump-dom");
  // The browser's parse keeps every chart, point and table row: the markup is well formed.
  EXPECT_EQ(count(dom, "<svg class=\"chart\""), count(html, "<svg class=\"chart\""));
  EXPECT_EQ(count(dom, "<circle"), count(html, "<circle"));
  EXPECT_EQ(count(dom, "<polyline"), count(html, "<polyline"));
  EXPECT_EQ(count(dom, "<tr>"), count(html, "<tr>"));
  EXPECT_EQ(count(dom, "<td"), count(html, "<td"));
  // The points sit inside their plot areas (the SVG coordinates the browser parsed).
  const std::regex circle("<circle cx=\"([0-9.]+)\" cy=\"([0-9.]+)\"");
  size_t points = 0;
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), circle); it != std::sregex_iterator(); ++it) {
    const double x = std::stod((*it)[1]), y = std::stod((*it)[2]);
    EXPECT_TRUE(x >= 54 && x <= 310 && y >= 26 && y <= 192) << x << ", " << y;
    ++points;
  }
  EXPECT_EQ(points, 16u);
  run("--screenshot='" + (dir / "shot.png").string() + "'");
  ASSERT_TRUE(fs::exists(dir / "shot.png"));
  EXPECT_GT(fs::file_size(dir / "shot.png"), 20000u);
  fs::remove_all(dir);
}

} // namespace
} // namespace karc::bench
