#include "karc/render/html.hpp"

#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"
#include "karc/io/solution.hpp"
#include "karc/render/palette.hpp"
#include "render/scenes.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace karc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace test;

/// The JSON embedded in the page.
json embedded(const std::string &html) {
  const std::string open = "<script type=\"application/json\" id=\"karc-data\">";
  const size_t a = html.find(open);
  EXPECT_NE(a, std::string::npos);
  const size_t b = html.find("</script>", a);
  return json::parse(html.substr(a + open.size(), b - a - open.size()));
}

/// Undo the page's delta encoding (docs/viewer.md).
std::vector<double> decode(const json &a, int dim, double scale) {
  std::vector<double> out;
  std::vector<long long> acc(static_cast<size_t>(dim), 0);
  for (size_t i = 0; i < a.size(); ++i) {
    acc[i % static_cast<size_t>(dim)] += a[i].get<long long>();
    out.push_back(static_cast<double>(acc[i % static_cast<size_t>(dim)]) / scale);
  }
  return out;
}

TEST(HtmlViewer, SelfContainedAndDeterministic) {
  const Lanes l = lanes();
  const CheckReport rep = checkSolution(l.inst, l.sol);
  ASSERT_TRUE(rep.valid());
  const std::string html = renderHtml(l.inst, l.sol, rep);
  EXPECT_EQ(html, renderHtml(l.inst, l.sol, rep));
  EXPECT_EQ(html.find("http:"), std::string::npos);
  EXPECT_EQ(html.find("https:"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  const json d = embedded(html);
  ASSERT_EQ(d["robots"].size(), 4u);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(d["robots"][static_cast<size_t>(i)]["color"], robotColor(i));
  EXPECT_TRUE(d["valid"].get<bool>());
  EXPECT_TRUE(d["violations"].empty());
}

TEST(HtmlViewer, EmbedsTheCheckersPositions) {
  Lanes l = lanes();
  // Uneven durations: the knot times must be the trajectory's, not a uniform grid.
  const Model &m = *l.inst.robots[1].model;
  Trajectory t;
  t.states.push_back(l.inst.robots[1].start);
  Vec u(2);
  u << 0.4, 0.3;
  for (int k = 0; k < 25; ++k)
    t.push(m, u, k % 2 ? 0.1 : 0.037);
  l.sol.result[1] = t;
  l.inst.robots[1].goal = t.states.back();
  const std::string html = renderHtml(l.inst, l.sol, checkSolution(l.inst, l.sol));
  const json d = embedded(html);
  const double scale = d["scale"];
  ASSERT_EQ(d["dim"], 2);
  for (size_t i = 0; i < 4; ++i) {
    const json &r = d["robots"][i];
    const Motion mo = motionOf(*l.inst.robots[i].model, l.sol.result[i], l.inst.robots[i].radius);
    ASSERT_EQ(r["n"].get<size_t>(), mo.times.size());
    const auto times = decode(r["t"], 1, scale), pos = decode(r["p"], 2, scale), yaw = decode(r["h"], 1, scale);
    const auto x = decode(r["x"], 3, scale), ctl = decode(r["u"], 2, scale);
    ASSERT_EQ(times.size(), mo.times.size());
    ASSERT_EQ(ctl.size(), 2 * l.sol.result[i].steps());
    for (size_t k = 0; k < mo.times.size(); ++k) {
      EXPECT_NEAR(times[k], mo.times[k], 0.6e-4);
      EXPECT_NEAR(pos[2 * k], mo.pos[k].x(), 0.6e-4);
      EXPECT_NEAR(pos[2 * k + 1], mo.pos[k].y(), 0.6e-4);
      EXPECT_NEAR(yaw[k], m.heading(l.sol.result[i].states[k]), 0.6e-4);
      EXPECT_NEAR(x[3 * k + 2], l.sol.result[i].states[k][2], 0.6e-4);
    }
  }
}

TEST(HtmlViewer, MarksViolationsWhereTheCheckerFindsThem) {
  Lanes l = lanes();
  // Robot 1 drives into robot 0's lane.
  const Model &m = *l.inst.robots[1].model;
  Trajectory t;
  t.states.push_back(m.restState(Eigen::Vector3d(0.8, 2.0, 0), -M_PI / 2));
  Vec u(2);
  u << 0.5, 0.0;
  for (int k = 0; k < 30; ++k)
    t.push(m, u, 0.1);
  l.sol.result[1] = t;
  const CheckReport rep = checkSolution(l.inst, l.sol);
  ASSERT_FALSE(rep.valid());
  const json d = embedded(renderHtml(l.inst, l.sol, rep));
  EXPECT_FALSE(d["valid"].get<bool>());
  ASSERT_EQ(d["violations"].size(), rep.violations.size());
  bool collision = false;
  for (size_t j = 0; j < rep.violations.size(); ++j) {
    const Violation &v = rep.violations[j];
    const json &w = d["violations"][j];
    EXPECT_EQ(w["kind"], kindName(v.kind));
    EXPECT_EQ(w["msg"], describe(v));
    if (v.kind != ViolationKind::Collision)
      continue;
    collision = true;
    const Motion a = motionOf(m, l.sol.result[static_cast<size_t>(v.robot)], 0.28);
    const Motion b = motionOf(m, l.sol.result[static_cast<size_t>(v.other)], 0.28);
    EXPECT_NEAR(w["a"][0].get<double>(), a.at(v.time).x(), 1e-4);
    EXPECT_NEAR(w["a"][1].get<double>(), a.at(v.time).y(), 1e-4);
    EXPECT_NEAR(w["o"][0].get<double>(), b.at(v.time).x(), 1e-4);
    EXPECT_NEAR(w["o"][1].get<double>(), b.at(v.time).y(), 1e-4);
  }
  EXPECT_TRUE(collision);
}

TEST(HtmlViewer, DrawsWhatIsDrawableOfABrokenSolution) {
  const Lanes l = brokenLanes();
  const CheckReport rep = checkSolution(l.inst, l.sol);
  ASSERT_FALSE(rep.valid());
  const json d = embedded(renderHtml(l.inst, l.sol, rep));
  EXPECT_EQ(d["robots"][0]["n"], 4);
  EXPECT_EQ(d["robots"][1]["n"], 5);
  EXPECT_EQ(d["robots"][2]["n"], 10);
  EXPECT_EQ(d["robots"][3]["n"], 1); // no trajectory: stays at its start
  EXPECT_EQ(d["violations"].size(), rep.violations.size());
}

TEST(HtmlViewer, EmbedsTheBoxFootprintsParts) {
  const Lanes l = boxes();
  ASSERT_TRUE(checkSolution(l.inst, l.sol).valid());
  const json d = embedded(renderHtml(l.inst, l.sol, checkSolution(l.inst, l.sol)));
  ASSERT_EQ(d["robots"].size(), 2u);
  const json &car = d["robots"][0]["parts"];
  ASSERT_EQ(car.size(), 2u);
  EXPECT_DOUBLE_EQ(car[0]["b"][0].get<double>(), 0.25);
  EXPECT_EQ(car[0]["a"].get<int>(), 2);
  EXPECT_EQ(car[1]["a"].get<int>(), 3);
  EXPECT_DOUBLE_EQ(car[1]["o"][0].get<double>(), -0.5);
  EXPECT_EQ(d["robots"][1]["parts"].size(), 1u);
  // The goal state, whose angles turn the goal footprint (the car's theta0 and theta1).
  const json &gs = d["robots"][0]["gs"];
  ASSERT_EQ(gs.size(), 4u);
  for (int c = 0; c < 4; ++c)
    EXPECT_NEAR(gs[static_cast<size_t>(c)].get<double>(), l.inst.robots[0].goal[c], 1e-4);
  // A disc footprint has no parts: the viewer draws its disc.
  const Lanes discs = lanes();
  EXPECT_FALSE(
      embedded(renderHtml(discs.inst, discs.sol, checkSolution(discs.inst, discs.sol)))["robots"][0].contains("parts"));
}

TEST(HtmlViewer, KarcRenderWritesThePage) {
  const Lanes l = lanes();
  const fs::path dir = fs::temp_directory_path() / ("karc_html_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "inst.yaml") << instanceToYaml(l.inst);
  saveSolution(l.sol, (dir / "sol.yaml").string());
  const auto karc = [&](const std::string &args) {
    const std::string cmd =
        "'" + std::string(KARC_BINARY) + "' render " + args + " >'" + (dir / "out.txt").string() + "' 2>&1";
    const int st = std::system(cmd.c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  };
  const std::string in = "'" + (dir / "inst.yaml").string() + "' ";
  EXPECT_EQ(karc(in + "'" + (dir / "sol.yaml").string() + "' -o '" + (dir / "page.HTML").string() + "'"), 0);
  const json d = embedded(readAll(dir / "page.HTML"));
  EXPECT_EQ(d["robots"].size(), 4u);
  EXPECT_TRUE(d["valid"].get<bool>());
  // Without a solution there is nothing to play.
  EXPECT_EQ(karc(in + "-o '" + (dir / "empty.html").string() + "'"), 2);
  EXPECT_FALSE(fs::exists(dir / "empty.html"));
  fs::remove_all(dir);
}

} // namespace
} // namespace karc
