// The viewer's page in a real browser (headless Chromium): it plays, draws every view and
// lists violations without a script error; skipped where Chromium is not installed.
#include "karc/check/checker.hpp"
#include "karc/render/html.hpp"
#include "render/scenes.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

namespace karc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace test;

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
