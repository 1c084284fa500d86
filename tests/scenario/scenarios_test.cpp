// The benchmark scenarios: valid problem files with the documented geometry.
#include "karc/io/error.hpp"
#include "karc/scenario/scenarios.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

namespace karc {
namespace {

const std::vector<int> kTeams = {2, 4, 8, 16, 32, 64};

/// The instance as a planner gets it from the file karc scenario writes.
Instance roundTrip(const Instance &inst) { return parseInstance(instanceToYaml(inst), "scenario.yaml"); }

std::vector<double> sorted(std::set<double> s) { return {s.begin(), s.end()}; }

/// Checks shared by all cross scenarios: lanes, swaps, rest states.
void expectCross(const Instance &inst, int n, double z) {
  const int h = (n + 3) / 4, v = n / 4;
  const double side = std::max(6, h + 4);
  ASSERT_EQ(static_cast<int>(inst.robots.size()), n);
  EXPECT_EQ(inst.env.min.head(2), Eigen::Vector2d(0, 0));
  EXPECT_EQ(inst.env.max.head(2), Eigen::Vector2d(side, side));
  std::set<double> rows, cols;
  for (size_t i = 0; i < inst.robots.size(); ++i) {
    const RobotSpec &r = inst.robots[i];
    const Eigen::Vector3d s = r.model->position(r.start), g = r.model->position(r.goal);
    const double yaw = r.model->heading(r.start);
    EXPECT_EQ(r.model->heading(r.goal), yaw);
    EXPECT_EQ(r.start, r.model->restState(s, yaw)) << "robot " << i << " not at rest";
    EXPECT_EQ(r.goal, r.model->restState(g, yaw)) << "robot " << i << " not at rest at the goal";
    EXPECT_DOUBLE_EQ(s.z(), z);
    // Each robot drives along its lane towards the other end, where its partner starts:
    // planar robots facing that way, aerial ones at zero attitude.
    const Eigen::Vector3d dir = (g - s).normalized();
    if (r.model->workspaceDim() == 3)
      EXPECT_EQ(yaw, 0.0) << "robot " << i;
    else
      EXPECT_NEAR(dir.dot(Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0)), 1.0, 1e-12);
    EXPECT_DOUBLE_EQ((g - s).norm(), side - 2);
    const bool horizontal = std::abs(dir.y()) < 1e-12;
    (horizontal ? rows : cols).insert(horizontal ? s.y() : s.x());
    const double along = horizontal ? s.x() : s.y();
    EXPECT_TRUE(along == 1.0 || along == side - 1) << "robot " << i;
    const auto partner = std::count_if(inst.robots.begin(), inst.robots.end(), [&](const RobotSpec &q) {
      return q.model->position(q.start) == g && q.model->position(q.goal) == s;
    });
    EXPECT_EQ(partner, 1) << "robot " << i << " has no swap partner";
  }
  for (const auto &[lanes, count] : {std::pair{sorted(rows), h}, std::pair{sorted(cols), v}}) {
    ASSERT_EQ(static_cast<int>(lanes.size()), count);
    for (size_t k = 1; k < lanes.size(); ++k)
      EXPECT_DOUBLE_EQ(lanes[k] - lanes[k - 1], 1.0);
    if (!lanes.empty())
      EXPECT_DOUBLE_EQ(lanes.front() + lanes.back(), side);
  }
}

TEST(Scenario, OpenCrossIsValidForEveryTeamAndModel) {
  for (const std::string model : {"unicycle1", "unicycle2"})
    for (int n : kTeams) {
      SCOPED_TRACE(model + " " + std::to_string(n));
      const Instance inst = roundTrip(makeScenario("open-cross", n, model));
      expectCross(inst, n, 0.0);
      EXPECT_TRUE(inst.env.obstacles.empty());
      EXPECT_EQ(inst.env.dim, 2);
      EXPECT_EQ(inst.robots[0].model->name(), model);
      EXPECT_EQ(inst.name, "open_cross_" + std::to_string(n) + (model == "unicycle1" ? "" : "_unicycle2"));
    }
}

TEST(Scenario, ClutteredCrossBoxesSitBetweenAndBesideTheLanes) {
  for (const std::string model : {"unicycle1", "unicycle2"})
    for (int n : kTeams) {
      SCOPED_TRACE(model + " " + std::to_string(n));
      const Instance inst = roundTrip(makeScenario("cluttered-cross", n, model));
      expectCross(inst, n, 0.0);
      const int k = (n + 3) / 4;
      const double side = inst.env.max.x();
      ASSERT_EQ(static_cast<int>(inst.env.obstacles.size()), (k + 1) * (k + 1));
      std::set<double> xs, ys;
      for (const auto &o : inst.env.obstacles) {
        EXPECT_EQ(o.type, Obstacle::Type::Box);
        EXPECT_DOUBLE_EQ(2 * o.half.x(), 0.3);
        EXPECT_DOUBLE_EQ(2 * o.half.y(), 0.3);
        xs.insert(o.center.x());
        ys.insert(o.center.y());
      }
      for (const auto &c : {sorted(xs), sorted(ys)}) {
        ASSERT_EQ(static_cast<int>(c.size()), k + 1);
        for (int a = 0; a <= k; ++a)
          EXPECT_DOUBLE_EQ(c[a], side / 2 + a - k / 2.0);
      }
      // Every lane stays free: its robots' footprints pass every box along it.
      for (const auto &r : inst.robots) {
        const Eigen::Vector3d s = r.model->position(r.start), g = r.model->position(r.goal);
        EXPECT_LT(inst.env.collidingObstacle(s, g, r.radius), 0);
      }
    }
}

TEST(Scenario, ClutteredCrossKeepsVerticalLanesFreeWhenTheyAreFewer) {
  // N = 6: two horizontal lanes, one vertical; the box columns flank the vertical lane.
  const Instance inst = makeScenario("cluttered-cross", 6, "");
  EXPECT_EQ(inst.env.obstacles.size(), 6u);
  for (const auto &r : inst.robots)
    EXPECT_LT(inst.env.collidingObstacle(r.model->position(r.start), r.model->position(r.goal), r.radius), 0);
}

TEST(Scenario, QuadrotorCrossHoversAtOneHeight) {
  for (int n : kTeams) {
    SCOPED_TRACE(n);
    const Instance inst = roundTrip(makeScenario("quadrotor-cross", n, ""));
    expectCross(inst, n, 1.5);
    EXPECT_EQ(inst.env.dim, 3);
    EXPECT_EQ(inst.env.min.z(), 0.0);
    EXPECT_EQ(inst.env.max.z(), 3.0);
    EXPECT_EQ(inst.goalTolerance, 0.5);
    EXPECT_EQ(inst.robots[0].type, "quadrotor");
    EXPECT_EQ(inst.name, "quadrotor_cross_" + std::to_string(n));
    for (const auto &r : inst.robots)
      EXPECT_TRUE(r.model->holdControl(r.start).has_value());
  }
}

TEST(Scenario, QuadrotorInletFreeSpaceIsCorridorPlusPocket) {
  const Instance inst = roundTrip(makeScenario("quadrotor-inlet", 2, ""));
  ASSERT_EQ(inst.robots.size(), 2u);
  EXPECT_EQ(inst.env.max, Eigen::Vector3d(6, 2.5, 2));
  EXPECT_EQ(inst.env.obstacles.size(), 6u);
  EXPECT_EQ(inst.goalTolerance, 0.5);
  EXPECT_EQ(inst.robots[0].model->position(inst.robots[0].start), Eigen::Vector3d(0.5, 1, 1));
  EXPECT_EQ(inst.robots[1].model->position(inst.robots[1].start), Eigen::Vector3d(5.5, 1, 1));
  EXPECT_EQ(inst.robots[0].model->position(inst.robots[0].goal), Eigen::Vector3d(5.5, 1, 1));
  EXPECT_EQ(inst.robots[1].model->position(inst.robots[1].goal), Eigen::Vector3d(0.5, 1, 1));
  auto in = [](double v, double lo, double hi) { return v > lo && v < hi; };
  // Sample points off every boundary: free exactly inside the corridor or the pocket.
  for (double x = 0.0125; x < 6; x += 0.05)
    for (double y = 0.0125; y < 2.5; y += 0.05)
      for (double z = 0.0125; z < 2; z += 0.05) {
        const bool corridor = in(y, 0.65, 1.35) && in(z, 0.65, 1.35);
        const bool pocket = in(x, 2.6, 3.4) && in(y, 1.35, 2.15) && in(z, 0.65, 1.35);
        ASSERT_EQ(inst.env.obstacleDistance({x, y, z}) > 0, corridor || pocket) << x << " " << y << " " << z;
      }
  // Too narrow for two: a quadrotor's centre is confined to a 0.3 m square cross-section,
  // less than the 0.4 m two of them need side by side; the pocket lets one wait aside.
  const double r = inst.robots[0].radius;
  EXPECT_EQ(r, 0.2);
  for (const Eigen::Vector3d p : {Eigen::Vector3d(1, 0.84, 1), Eigen::Vector3d(1, 1.16, 1), Eigen::Vector3d(1, 1, 0.84),
                                  Eigen::Vector3d(1, 1, 1.16)})
    EXPECT_GE(inst.env.collidingObstacle(p, r), 0) << p.transpose();
  for (const Eigen::Vector3d p : {Eigen::Vector3d(1, 0.86, 1), Eigen::Vector3d(1, 1.14, 1), Eigen::Vector3d(1, 1, 0.86),
                                  Eigen::Vector3d(1, 1, 1.14)})
    EXPECT_LT(inst.env.collidingObstacle(p, r), 0) << p.transpose();
  const Eigen::Vector3d parked(3, 1.75, 1), passing(3, 1, 1);
  EXPECT_LT(inst.env.collidingObstacle(parked, r), 0);
  EXPECT_GT((parked - passing).norm(), 2 * r);
}

TEST(Scenario, PocketIsACorridorTooNarrowToPassWithSidePockets) {
  for (const int n : {2, 4, 10, 20}) {
    const Instance inst = roundTrip(makeScenario("pocket", n, ""));
    const int k = n / 2;
    const double length = 3 * k;
    ASSERT_EQ(static_cast<int>(inst.robots.size()), n);
    EXPECT_EQ(inst.name, "pocket_" + std::to_string(n));
    EXPECT_EQ(inst.env.max, Eigen::Vector3d(length, 3, 0));
    // Free exactly inside the corridor y in (1, 2) or a pocket: above for even j, below for odd.
    auto in = [](double v, double lo, double hi) { return v > lo && v < hi; };
    for (double x = 0.0125; x < length; x += 0.05)
      for (double y = 0.0125; y < 3; y += 0.05) {
        bool free = in(y, 1, 2);
        for (int j = 0; j < k; ++j)
          free = free || (in(x, k + j, k + j + 1) && (j % 2 == 0 ? in(y, 2, 3) : in(y, 0, 1)));
        ASSERT_EQ(inst.env.obstacleDistance({x, y, 0}) > 0, free) << n << ": " << x << " " << y;
      }
    // Too narrow for two 0.28 m robots side by side; one in a pocket lets the other pass.
    const double r = inst.robots[0].radius;
    EXPECT_GT(2 * (2 * r), 1.0);
    const Eigen::Vector3d parked(k + 0.5, 2.5, 0), passing(k + 0.5, 1.5, 0);
    EXPECT_LT(inst.env.collidingObstacle(parked, r), 0);
    EXPECT_GT((parked - passing).norm(), 2 * r);
    // Each queue of k robots moves to the other end in order: far goals.
    for (int i = 0; i < n; ++i) {
      const RobotSpec &rb = inst.robots[static_cast<size_t>(i)];
      const Eigen::Vector3d s = rb.model->position(rb.start), g = rb.model->position(rb.goal);
      EXPECT_DOUBLE_EQ(s.y(), 1.5);
      EXPECT_DOUBLE_EQ(std::abs(g.x() - s.x()), 2 * k);
      EXPECT_EQ(rb.model->heading(rb.start), i % 2 == 0 ? 0.0 : std::numbers::pi);
    }
  }
  EXPECT_EQ(makeScenario("pocket", 4, "unicycle2").name, "pocket_4_unicycle2");
  for (const int n : {0, 3, kMaxPocketRobots + 2})
    EXPECT_THROW(makeScenario("pocket", n, ""), InputError) << n;
  EXPECT_THROW(makeScenario("pocket", 4, "quadrotor"), InputError);
}

TEST(Scenario, MazeIsAConnectedMazeOfOneMetreCorridorsWithLoopsAndDeadEnds) {
  for (const int n : {2, 4, 10, 20}) {
    const Instance inst = roundTrip(makeScenario("maze", n, ""));
    const int k = n / 2, rows = std::max(3, k), cols = 2 * rows, h = 2 * rows + 1, w = 2 * cols + 1;
    ASSERT_EQ(static_cast<int>(inst.robots.size()), n);
    EXPECT_EQ(inst.name, "maze_" + std::to_string(n));
    EXPECT_EQ(inst.env.max, Eigen::Vector3d(w, h, 0));
    // A grid of 1 m squares, each wholly free or wholly solid; the border solid, cells free.
    std::vector<std::vector<int>> open(static_cast<size_t>(h), std::vector<int>(static_cast<size_t>(w)));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const bool free = inst.env.obstacleDistance({x + 0.5, y + 0.5, 0}) > 0;
        for (const double dx : {0.02, 0.98})
          for (const double dy : {0.02, 0.98})
            ASSERT_EQ(inst.env.obstacleDistance({x + dx, y + dy, 0}) > 0, free) << n << ": " << x << " " << y;
        if (x == 0 || y == 0 || x == w - 1 || y == h - 1 || (x % 2 == 0 && y % 2 == 0))
          ASSERT_FALSE(free) << n << ": " << x << " " << y;
        if (x % 2 == 1 && y % 2 == 1)
          ASSERT_TRUE(free) << n << ": " << x << " " << y;
        open[static_cast<size_t>(y)][static_cast<size_t>(x)] = free;
      }
    auto at = [&](int y, int x) { return open[static_cast<size_t>(y)][static_cast<size_t>(x)]; };
    // Every cell reachable from the first bay; the bays (first and last columns) open only sideways.
    std::vector<std::pair<int, int>> todo{{1, 1}};
    std::set<std::pair<int, int>> seen{{1, 1}};
    int openWalls = 0, deadEnds = 0;
    while (!todo.empty()) {
      const auto [y, x] = todo.back();
      todo.pop_back();
      for (const auto [dy, dx] : {std::pair{0, 1}, {1, 0}, {0, -1}, {-1, 0}})
        if (at(y + dy, x + dx) && seen.insert({y + 2 * dy, x + 2 * dx}).second)
          todo.emplace_back(y + 2 * dy, x + 2 * dx);
    }
    EXPECT_EQ(static_cast<int>(seen.size()), rows * cols) << n;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const int y = 2 * r + 1, x = 2 * c + 1;
        const int ways = at(y, x + 1) + at(y, x - 1) + at(y + 1, x) + at(y - 1, x);
        openWalls += at(y, x + 1) + at(y + 1, x);
        if (c == 0 || c == cols - 1)
          EXPECT_EQ(ways, 1) << n << ": bay " << r << " " << c;
        else
          deadEnds += ways == 1;
      }
    EXPECT_GT(openWalls, rows * cols - 1) << n << ": no loop";
    if (n >= 10) // the small mazes (3 x 6 cells) may have none
      EXPECT_GT(deadEnds, 0) << n << ": no side corridor";
    // Too narrow for two robots side by side; robots start in the left or right bays and cross.
    EXPECT_GT(4 * inst.robots[0].radius, 1.0);
    for (int i = 0; i < n; ++i) {
      const RobotSpec &rb = inst.robots[static_cast<size_t>(i)];
      const Eigen::Vector3d s = rb.model->position(rb.start), g = rb.model->position(rb.goal);
      EXPECT_DOUBLE_EQ(s.x(), i % 2 == 0 ? 1.5 : w - 1.5);
      EXPECT_DOUBLE_EQ(std::abs(g.x() - s.x()), w - 3);
      EXPECT_EQ(rb.model->heading(rb.start), i % 2 == 0 ? 0.0 : std::numbers::pi);
    }
  }
  // The same maze on every run and platform (std::mt19937's sequence is standard).
  EXPECT_EQ(instanceToYaml(makeScenario("maze", 10, "")), instanceToYaml(makeScenario("maze", 10, "")));
  EXPECT_EQ(makeScenario("maze", 10, "").env.obstacles.size(), 46u); // the maze of docs/scenarios.md
  EXPECT_EQ(makeScenario("maze", 10, "unicycle2").name, "maze_10_unicycle2");
  for (const int n : {0, 3, kMaxMazeRobots + 2})
    EXPECT_THROW(makeScenario("maze", n, ""), InputError) << n;
  EXPECT_THROW(makeScenario("maze", 4, "quadrotor"), InputError);
}

TEST(Scenario, DynobenchBoxUnicyclesAreNotThePapersDiscs) {
  // The paper's scenarios are defined for karc's disc unicycles; dynobench's names are box models.
  EXPECT_THROW(makeScenario("open-cross", 4, "unicycle_second_order_0"), InputError);
  EXPECT_EQ(makeScenario("open-cross", 4, "unicycle2").robots[0].type, "unicycle2");
}

TEST(Scenario, BadRequestsAreInputErrors) {
  EXPECT_THROW(makeScenario("closed-cross", 4, ""), InputError);
  for (int n : {-2, 0, 1, 3, 7, kMaxScenarioRobots + 2})
    for (const std::string name : {"open-cross", "cluttered-cross", "quadrotor-cross"})
      EXPECT_THROW(makeScenario(name, n, ""), InputError) << name << " " << n;
  EXPECT_THROW(makeScenario("quadrotor-inlet", 4, ""), InputError);
  EXPECT_THROW(makeScenario("open-cross", 4, "quadrotor"), InputError);
  EXPECT_THROW(makeScenario("open-cross", 4, "double_integrator"), InputError);
  EXPECT_THROW(makeScenario("open-cross", 4, "no-such-model"), InputError);
  EXPECT_THROW(makeScenario("quadrotor-cross", 4, "unicycle1"), InputError);
  EXPECT_THROW(makeScenario("quadrotor-inlet", 2, "unicycle2"), InputError);
  try {
    makeScenario("open-cross", 5, "");
    FAIL();
  } catch (const InputError &e) {
    EXPECT_NE(std::string(e.what()).find("robots"), std::string::npos) << e.what();
  }
}

TEST(Scenario, NamesAreThePapersFourPocketAndMaze) {
  EXPECT_EQ(scenarioNames(), (std::vector<std::string>{"open-cross", "cluttered-cross", "quadrotor-cross",
                                                       "quadrotor-inlet", "pocket", "maze"}));
  for (const auto &name : scenarioNames())
    EXPECT_NO_THROW(makeScenario(name, 2, ""));
}

} // namespace
} // namespace karc
