// The SVG renderer: well-formed documents with one group per robot, trajectories,
// decimation and violation marks.
#include "karc/render/svg.hpp"

#include "karc/io/instance.hpp"
#include "karc/scenario/scenarios.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <regex>
#include <sstream>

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

/// The points of every polygon of class `cls` in the SVG, in order.
std::vector<std::vector<double>> polygons(const std::string &svg, const std::string &cls) {
  std::vector<std::vector<double>> out;
  const std::regex re("<polygon class=\"" + cls + "\" points=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), re); it != std::sregex_iterator(); ++it) {
    std::vector<double> pts;
    std::string text = (*it)[1].str();
    std::replace(text.begin(), text.end(), ',', ' ');
    std::istringstream in(text);
    for (double d; in >> d;)
      pts.push_back(d);
    out.push_back(pts);
  }
  return out;
}

TEST(Svg, BoxRobotsGoalIsItsFootprintAtTheGoalAngles) {
  // A car whose trailer is folded at the goal (theta0 = pi/2, theta1 = pi/4) and a box unicycle
  // facing -y: their goals are drawn as their boxes at the goal angles, dashed, not as rings.
  const Instance inst = parseInstance(
      "environment:\n  min: [0, 0]\n  max: [4, 4]\n  obstacles: []\nrobots:\n"
      "  - {type: car_first_order_with_1_trailers_0, start: [1, 1, 0, 0], goal: [3, 3, 1.5707963267948966, "
      "0.7853981633974483]}\n"
      "  - {type: unicycle_first_order_0, start: [1, 3, 0], goal: [3, 1, -1.5707963267948966]}\n",
      "boxes.yaml");
  const std::string svg = renderSvg(inst, nullptr, nullptr);
  EXPECT_TRUE(wellFormed(svg));
  EXPECT_EQ(count(svg, "<circle class=\"goal\""), 0u);
  EXPECT_EQ(count(svg, "class=\"goal-mark\""), 2u);
  EXPECT_NE(svg.find("dashed footprint: goal"), std::string::npos);
  EXPECT_EQ(svg.find("dashed ring"), std::string::npos);
  const auto goals = polygons(svg, "goal");
  ASSERT_EQ(goals.size(), 3u); // the car, its trailer, the unicycle
  // Side lengths in pixels against the boxes' metres (the picture's scale from the car's box).
  auto side = [](const std::vector<double> &p, size_t a, size_t b) {
    return std::hypot(p[2 * b] - p[2 * a], p[2 * b + 1] - p[2 * a + 1]);
  };
  for (const auto &g : goals)
    ASSERT_EQ(g.size(), 8u);
  const double scale = side(goals[0], 0, 1) / 0.5;
  EXPECT_NEAR(side(goals[0], 1, 2), 0.25 * scale, 1e-6 * scale + 0.2);
  EXPECT_NEAR(side(goals[1], 0, 1), 0.3 * scale, 0.2);
  EXPECT_NEAR(side(goals[2], 0, 1), 0.5 * scale, 0.2);
  // The car's long side is vertical (theta0 = pi/2), the trailer's at 45 degrees, the
  // unicycle's vertical; the trailer's centre 0.5 m behind the hitch along theta1.
  auto direction = [](const std::vector<double> &p) { return std::atan2(-(p[3] - p[1]), p[2] - p[0]); };
  auto near = [](double a, double b) { return std::abs(std::remainder(a - b, std::numbers::pi)) < 0.01; };
  EXPECT_TRUE(near(direction(goals[0]), std::numbers::pi / 2));
  EXPECT_TRUE(near(direction(goals[1]), std::numbers::pi / 4));
  EXPECT_TRUE(near(direction(goals[2]), std::numbers::pi / 2));
  auto centre = [](const std::vector<double> &p, int c) { return (p[c] + p[c + 2] + p[c + 4] + p[c + 6]) / 4; };
  const double back = 0.5 * scale / std::sqrt(2.0);
  EXPECT_NEAR(centre(goals[1], 0) - centre(goals[0], 0), -back, 0.3);
  EXPECT_NEAR(centre(goals[1], 1) - centre(goals[0], 1), back, 0.3); // SVG y points down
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
