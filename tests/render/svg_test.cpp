// The SVG renderer: well-formed documents with one group per robot, trajectories,
// decimation and violation marks.
#include "karc/render/svg.hpp"

#include "karc/scenario/scenarios.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>

namespace karc {
namespace {

/// True when every tag is closed in order and no raw '<' or '&' hides in the text.
bool wellFormed(const std::string &svg) {
  std::vector<std::string> open;
  size_t i = 0;
  while ((i = svg.find('<', i)) != std::string::npos) {
    const size_t j = svg.find('>', i);
    if (j == std::string::npos)
      return false;
    const std::string tag = svg.substr(i + 1, j - i - 1);
    i = j + 1;
    if (tag.empty() || tag.find('<') != std::string::npos)
      return false;
    if (tag.front() == '?')
      continue;
    if (tag.front() == '/') {
      if (open.empty() || open.back() != tag.substr(1))
        return false;
      open.pop_back();
    } else if (tag.back() != '/') {
      open.push_back(tag.substr(0, tag.find_first_of(" \n")));
    }
    const size_t next = svg.find('<', i);
    const std::string text = svg.substr(i, next == std::string::npos ? std::string::npos : next - i);
    if (std::regex_search(text, std::regex("&(?!amp;|lt;|gt;|quot;)")))
      return false;
  }
  return open.empty() && svg.find("<svg") != std::string::npos;
}

size_t count(const std::string &s, const std::string &what) {
  size_t n = 0;
  for (size_t i = s.find(what); i != std::string::npos; i = s.find(what, i + 1))
    ++n;
  return n;
}

/// Each robot drives straight at 0.5 m/s along its lane for `steps` steps of 0.1 s.
Solution straightAhead(const Instance &inst, int steps) {
  Solution sol;
  sol.planner = "straight";
  for (const auto &r : inst.robots) {
    Trajectory t;
    t.states.push_back(r.start);
    for (int k = 0; k < steps; ++k)
      t.push(*r.model, (Vec(2) << 0.5, 0.0).finished(), 0.1);
    sol.result.push_back(t);
  }
  sol.updateCost();
  return sol;
}

TEST(Svg, InstanceHasOneGroupPerRobotAndItsObstacles) {
  const Instance inst = makeScenario("cluttered-cross", 8, "");
  const std::string svg = renderSvg(inst, nullptr, nullptr);
  EXPECT_TRUE(wellFormed(svg));
  EXPECT_EQ(count(svg, "<g class=\"robot\""), 8u);
  for (int i = 0; i < 8; ++i)
    EXPECT_NE(svg.find("id=\"robot-" + std::to_string(i) + "\""), std::string::npos);
  EXPECT_EQ(count(svg, "class=\"start\""), 8u);
  EXPECT_EQ(count(svg, "class=\"goal\""), 8u);
  EXPECT_EQ(count(svg, "fill=\"#8c8c8c\""), inst.env.obstacles.size());
  EXPECT_NE(svg.find("cluttered_cross_8"), std::string::npos);
  EXPECT_EQ(svg.find("<polyline"), std::string::npos);
  EXPECT_EQ(svg.find("class=\"violations\""), std::string::npos);
}

TEST(Svg, ThreeDimensionalInstanceGetsTopAndSideView) {
  const Instance inst = makeScenario("quadrotor-inlet", 2, "");
  const std::string svg = renderSvg(inst, nullptr, nullptr);
  EXPECT_TRUE(wellFormed(svg));
  EXPECT_EQ(count(svg, "<g class=\"robot\""), 2u);
  EXPECT_NE(svg.find("top view, section z = 1 m"), std::string::npos);
  EXPECT_NE(svg.find("side view, section y = 1 m"), std::string::npos);
  // Each robot has a start and a goal footprint in both views.
  EXPECT_EQ(count(svg, "class=\"start\""), 4u);
  EXPECT_EQ(count(svg, "class=\"goal\""), 4u);
}

TEST(Svg, SolutionShowsTrajectoriesVerdictAndCollisions) {
  // Two robots driving head-on along one lane collide halfway.
  const Instance inst = makeScenario("open-cross", 2, "");
  const Solution sol = straightAhead(inst, 80);
  const CheckReport rep = checkSolution(inst, sol);
  ASSERT_FALSE(rep.valid());
  const std::string svg = renderSvg(inst, &sol, &rep);
  EXPECT_TRUE(wellFormed(svg));
  EXPECT_EQ(count(svg, "<g class=\"robot\""), 2u);
  EXPECT_EQ(count(svg, "<polyline"), 2u);
  EXPECT_NE(svg.find("planner straight"), std::string::npos);
  EXPECT_NE(svg.find("INVALID: " + std::to_string(rep.violations.size()) + " violations"), std::string::npos);
  // One cross at each of the two robots at the collision instant.
  const size_t g = svg.find("class=\"violations\"");
  ASSERT_NE(g, std::string::npos);
  EXPECT_EQ(count(svg.substr(g), "<path"), 2u);
}

TEST(Svg, ValidSolutionSaysSo) {
  // One robot alone drives its lane to the goal: 4 m at 0.5 m/s.
  Instance inst = makeScenario("open-cross", 2, "");
  inst.robots.pop_back();
  const Solution sol = straightAhead(inst, 80);
  const CheckReport rep = checkSolution(inst, sol);
  ASSERT_TRUE(rep.valid()) << describe(rep.violations.front());
  const std::string svg = renderSvg(inst, &sol, &rep);
  EXPECT_TRUE(wellFormed(svg));
  EXPECT_NE(svg.find("· valid"), std::string::npos);
  EXPECT_EQ(svg.find("class=\"violations\""), std::string::npos);
}

TEST(Svg, LongTrajectoriesAreDecimated) {
  Instance inst = makeScenario("open-cross", 2, "");
  Solution sol;
  for (const auto &r : inst.robots) {
    Trajectory t;
    t.states.push_back(r.start);
    for (int k = 0; k < 3000; ++k)
      t.push(*r.model, (Vec(2) << 0.0, 0.5).finished(), 0.1); // turning on the spot
    sol.result.push_back(t);
  }
  const std::string svg = renderSvg(inst, &sol, nullptr);
  EXPECT_TRUE(wellFormed(svg));
  std::smatch m;
  std::string rest = svg;
  int polylines = 0;
  while (std::regex_search(rest, m, std::regex("points=\"([^\"]*)\""))) {
    EXPECT_LE(count(m[1].str(), ","), static_cast<size_t>(kSvgMaxPolylinePoints));
    ++polylines;
    rest = m.suffix();
  }
  EXPECT_EQ(polylines, 2);
}

TEST(Svg, TextIsEscapedAndBrokenTrajectoriesDoNotCrash) {
  Instance inst = makeScenario("open-cross", 2, "");
  inst.name = "a<b & \"c\"";
  Solution sol;
  sol.planner = "<planner>";
  Trajectory bad;
  bad.states = {inst.robots[0].start, Vec::Constant(3, std::nan(""))};
  sol.result = {bad}; // one trajectory for two robots, the second state not finite
  const CheckReport rep = checkSolution(inst, sol);
  const std::string svg = renderSvg(inst, &sol, &rep);
  EXPECT_TRUE(wellFormed(svg));
  EXPECT_NE(svg.find("a&lt;b &amp; &quot;c&quot;"), std::string::npos);
  EXPECT_NE(svg.find("&lt;planner&gt;"), std::string::npos);
  EXPECT_EQ(count(svg, "<g class=\"robot\""), 2u);
}

TEST(Svg, SixtyFourRobotsStaySmall) {
  const Instance inst = makeScenario("cluttered-cross", 64, "");
  const std::string svg = renderSvg(inst, nullptr, nullptr);
  EXPECT_TRUE(wellFormed(svg));
  EXPECT_EQ(count(svg, "<g class=\"robot\""), 64u);
  EXPECT_LT(svg.size(), 200000u);
}

} // namespace
} // namespace karc
