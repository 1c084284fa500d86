#include "karc/render/html.hpp"

#include "karc/check/checker.hpp"
#include "karc/io/instance.hpp"
#include "karc/io/solution.hpp"
#include "karc/render/palette.hpp"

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

std::string readAll(const fs::path &p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Four unicycles on separate lanes driving straight along +x; robot 0 is the slowest,
/// so at t = 0.5 it still covers its start and at t = 3 it has left it.
struct Lanes {
  Instance inst;
  Solution sol;
};

Lanes lanes() {
  Lanes l;
  l.inst.name = "four lanes";
  l.inst.env.dim = 2;
  l.inst.env.max = Eigen::Vector3d(5, 5, 0);
  const ModelPtr m = makeModel("unicycle1");
  for (int i = 0; i < 4; ++i) {
    RobotSpec r;
    r.type = "unicycle1";
    r.model = m;
    r.radius = m->radius();
    r.start = m->restState(Eigen::Vector3d(0.8, 1.0 + i, 0), 0.0);
    Trajectory t;
    t.states.push_back(r.start);
    Vec u(2);
    u << 0.2 + 0.1 * i, 0.0;
    for (int k = 0; k < 40; ++k)
      t.push(*m, u, 0.1);
    r.goal = t.states.back();
    l.inst.robots.push_back(r);
    l.sol.result.push_back(t);
  }
  l.sol.planner = "test";
  l.sol.solved = true;
  l.sol.updateCost();
  return l;
}

/// The JSON embedded in the page.
/// A car with its trailer turning left across the picture and a box unicycle driving along
/// +x (the real footprints of dynobench's models, drawn as boxes).
Lanes boxes() {
  Lanes l;
  l.inst = parseInstance("environment:\n  min: [0, 0]\n  max: [5, 5]\n  obstacles: []\nrobots:\n"
                         "  - {type: car_first_order_with_1_trailers_0, start: [1.5, 1, 0, 0], goal: [1.5, 1, 0, 0]}\n"
                         "  - {type: unicycle_first_order_0, start: [1, 3, 0], goal: [1, 3, 0]}\n",
                         "boxes.yaml");
  const Vec controls[2] = {(Vec(2) << 0.4, 0.3).finished(), (Vec(2) << 0.3, 0.0).finished()};
  for (size_t i = 0; i < 2; ++i) {
    RobotSpec &r = l.inst.robots[i];
    Trajectory t;
    t.states.push_back(r.start);
    for (int k = 0; k < 30; ++k)
      t.push(*r.model, controls[i], 0.1);
    r.goal = t.states.back();
    l.sol.result.push_back(t);
  }
  l.sol.planner = "test";
  l.sol.solved = true;
  l.sol.updateCost();
  return l;
}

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

/// Lanes with every kind of damage the page must survive.
Lanes brokenLanes() {
  Lanes l = lanes();
  l.sol.result[2].states.resize(10); // too few states: the checker reports "length"
  l.sol.result[1].states[5][0] = std::nan("");
  l.sol.result[0].durations[3] = std::nan(""); // later times, the cost and the makespan are NaN too
  l.sol.result.pop_back();
  return l;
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

// ---- the page in a real browser ----

std::string findChromium() {
  if (const char *path = std::getenv("PATH")) {
    std::stringstream ss(path);
    std::string dir;
    while (std::getline(ss, dir, ':'))
      if (!dir.empty() && ::access((fs::path(dir) / "chromium").c_str(), X_OK) == 0)
        return (fs::path(dir) / "chromium").string();
  }
  return ::access("/usr/bin/chromium", X_OK) == 0 ? "/usr/bin/chromium" : "";
}

/// Text content of the first <pre id="ID"> in a dumped DOM.
std::string preText(const std::string &dom, const std::string &id) {
  const std::string open = "<pre id=\"" + id + "\">";
  const size_t a = dom.find(open);
  if (a == std::string::npos)
    return "<missing #" + id + ">";
  return dom.substr(a + open.size(), dom.find("</pre>", a) - a - open.size());
}

class Browser : public ::testing::Test {
protected:
  void SetUp() override {
    chromium_ = findChromium();
    if (chromium_.empty())
      GTEST_SKIP() << "Chromium not found (looked in PATH and /usr/bin/chromium): install Debian's chromium "
                      "package (scripts/install-deps.sh --test) to run the viewer's browser tests";
    dir_ = fs::temp_directory_path() / ("karc_html_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty())
      fs::remove_all(dir_);
  }

  /// Run headless Chromium on page#fragment with `mode` (--dump-dom or --screenshot=FILE); returns stdout.
  std::string run(const fs::path &page, const std::string &fragment, const std::string &mode) {
    const fs::path out = dir_ / "stdout.txt", profile = dir_ / "profile";
    const std::string cmd = "'" + chromium_ +
                            "' --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
                            "--disable-background-networking --disable-component-update --disable-sync "
                            "--user-data-dir='" +
                            profile.string() + "' --window-size=1200,800 --virtual-time-budget=2000 " + mode +
                            " 'file://" + page.string() + "#" + fragment + "' >'" + out.string() + "' 2>'" +
                            (dir_ / "stderr.txt").string() + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd << "\n" << readAll(dir_ / "stderr.txt");
    return readAll(out);
  }

  std::string chromium_;
  fs::path dir_;
};

TEST_F(Browser, PlanarPageAnimatesRobotsWithoutScriptErrors) {
  const Lanes l = lanes();
  const fs::path page = dir_ / "lanes.html";
  std::ofstream(page) << renderHtml(l.inst, l.sol, checkSolution(l.inst, l.sol));

  json probe[2];
  const char *instants[2] = {"t=0.5", "t=3"};
  for (int i = 0; i < 2; ++i) {
    const std::string dom = run(page, instants[i], "--dump-dom");
    EXPECT_EQ(preText(dom, "errors"), "") << instants[i];
    const std::string p = preText(dom, "probe");
    ASSERT_FALSE(p.empty()) << "no probe in the page at " << instants[i];
    probe[i] = json::parse(p);
    ASSERT_EQ(probe[i]["rgba"].size(), 4u);
  }
  EXPECT_DOUBLE_EQ(probe[0]["t"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(probe[1]["t"].get<double>(), 3.0);
  // Same pixel, both instants: robot 0's body colour (#1f77b4) at t = 0.5, something else at t = 3.
  EXPECT_EQ(probe[0]["x"], probe[1]["x"]);
  EXPECT_EQ(probe[0]["y"], probe[1]["y"]);
  const std::vector<int> body = {0x1f, 0x77, 0xb4, 255};
  for (size_t c = 0; c < 4; ++c)
    EXPECT_NEAR(probe[0]["rgba"][c].get<int>(), body[c], 2) << "channel " << c;
  EXPECT_NE(probe[0]["rgba"], probe[1]["rgba"]);

  const fs::path shot[2] = {dir_ / "a.png", dir_ / "b.png"};
  for (int i = 0; i < 2; ++i) {
    run(page, instants[i], "--screenshot='" + shot[i].string() + "'");
    ASSERT_TRUE(fs::exists(shot[i])) << shot[i];
    EXPECT_GT(fs::file_size(shot[i]), 1000u);
  }
  EXPECT_NE(readAll(shot[0]), readAll(shot[1]));
}

TEST_F(Browser, QuadrotorPageShowsTopAndSideViews) {
  Instance inst;
  inst.name = "two quadrotors";
  inst.env.dim = 3;
  inst.env.max = Eigen::Vector3d(4, 4, 2);
  Obstacle o;
  o.type = Obstacle::Type::Sphere;
  o.center = Eigen::Vector3d(2, 3, 1);
  o.radius = 0.4;
  inst.env.obstacles.push_back(o);
  const ModelPtr m = makeModel("quadrotor");
  Solution sol;
  for (int i = 0; i < 2; ++i) {
    RobotSpec r;
    r.type = "quadrotor";
    r.model = m;
    r.radius = m->radius();
    r.start = m->restState(Eigen::Vector3d(1 + 2 * i, 1, 1), 0.0);
    Trajectory t;
    t.states.push_back(r.start);
    Vec u(4);
    u << 9.81 + (i ? 0.3 : -0.3), 0, 0, 0; // one climbs, one sinks
    for (int k = 0; k < 20; ++k)
      t.push(*m, u, 0.1);
    r.goal = t.states.back();
    inst.robots.push_back(r);
    sol.result.push_back(t);
  }
  sol.updateCost();
  const CheckReport rep = checkSolution(inst, sol);
  const fs::path page = dir_ / "quad.html";
  std::ofstream(page) << renderHtml(inst, sol, rep);
  const std::string dom = run(page, "t=1", "--dump-dom");
  EXPECT_EQ(preText(dom, "errors"), "");
  EXPECT_NE(dom.find("top view (x, y)"), std::string::npos);
  EXPECT_NE(dom.find("side view (x, z)"), std::string::npos);
  EXPECT_NE(dom.find("t = 1.00 s"), std::string::npos);
}

TEST_F(Browser, BoxesAndTrailerPageAnimatesWithoutScriptErrors) {
  const Lanes l = boxes();
  const fs::path page = dir_ / "boxes.html";
  std::ofstream(page) << renderHtml(l.inst, l.sol, checkSolution(l.inst, l.sol));
  for (const char *instant : {"t=0", "t=1.5", "t=3"}) {
    const std::string dom = run(page, instant, "--dump-dom");
    EXPECT_EQ(preText(dom, "errors"), "") << instant;
    const std::string p = preText(dom, "probe");
    ASSERT_FALSE(p.empty()) << instant;
    if (std::string(instant) == "t=0") {
      // The car's box covers its start position: robot 0's colour (#1f77b4) there.
      const json probe = json::parse(p);
      const std::vector<int> body = {0x1f, 0x77, 0xb4, 255};
      for (size_t c = 0; c < 4; ++c)
        EXPECT_NEAR(probe["rgba"][c].get<int>(), body[c], 2) << "channel " << c;
    }
  }
}

TEST_F(Browser, BrokenSolutionPageListsViolationsWithoutScriptErrors) {
  const Lanes l = brokenLanes();
  const CheckReport rep = checkSolution(l.inst, l.sol);
  const fs::path page = dir_ / "broken.html";
  std::ofstream(page) << renderHtml(l.inst, l.sol, rep);
  const std::string dom = run(page, "t=1", "--dump-dom");
  EXPECT_EQ(preText(dom, "errors"), "");
  size_t items = 0;
  for (size_t at = dom.find("<li"); at != std::string::npos; at = dom.find("<li", at + 1))
    ++items;
  EXPECT_EQ(items, rep.violations.size());
  EXPECT_NE(dom.find("INVALID"), std::string::npos);
}

} // namespace
} // namespace karc
