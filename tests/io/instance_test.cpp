// Problem and solution files: every db-CBS instance, the expected rejections, and exact round trips.
#include "karc/io/error.hpp"
#include "karc/io/instance.hpp"
#include "karc/io/solution.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <unistd.h>

namespace karc {
namespace {

namespace fs = std::filesystem;

const fs::path kDbcbs = fs::path(KARC_DATA_DIR) / "instances" / "dbcbs";

std::vector<std::string> instanceFiles() {
  std::vector<std::string> names;
  for (const auto &e : fs::directory_iterator(kDbcbs))
    if (e.path().extension() == ".yaml")
      names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// The InputError message of loading `name`, or "" when it loads.
std::string loadError(const std::string &name) {
  try {
    loadInstance((kDbcbs / (name + ".yaml")).string());
    return "";
  } catch (const InputError &e) {
    return e.what();
  }
}

// Every file loads with its robots' real footprints (dynobench's boxes, the car's trailer)
// but one: a valid problem cannot ask two robots to end at the same place.
const std::map<std::string, std::pair<std::string, std::string>> kInvalid = {
    {"infeasible_0", {"infeasible_0.yaml:11: robots[1].goal: ", "robot 1 overlaps robot 0"}}};

TEST(Instance, EveryDbcbsFileLoadsOrIsRejectedForAKnownReason) {
  const auto names = instanceFiles();
  ASSERT_EQ(names.size(), 75u);
  int loaded = 0;
  for (const auto &name : names) {
    SCOPED_TRACE(name);
    const std::string err = loadError(name);
    if (auto it = kInvalid.find(name); it != kInvalid.end()) {
      EXPECT_NE(err.find(it->second.first + it->second.second), std::string::npos) << err;
    } else {
      EXPECT_EQ(err, "");
      ++loaded;
    }
  }
  EXPECT_EQ(loaded, 74);
}

TEST(Instance, LoadsTheDbcbsFieldsAndAliases) {
  const Instance inst = loadInstance((kDbcbs / "swap2_unicycle2.yaml").string());
  ASSERT_EQ(inst.robots.size(), 2u);
  EXPECT_EQ(inst.env.dim, 2);
  EXPECT_EQ(inst.robots[0].type, "unicycle_second_order_0");
  EXPECT_EQ(inst.robots[0].model->name(), "unicycle_second_order_0");
  EXPECT_EQ(inst.robots[0].start.size(), 5);
  // dynobench's 0.5 x 0.25 m box; planners keep clear the disc that covers it.
  ASSERT_EQ(inst.robots[0].footprint.parts.size(), 1u);
  EXPECT_EQ(inst.robots[0].footprint.parts[0].shape, FootprintPart::Shape::Box);
  EXPECT_DOUBLE_EQ(inst.robots[0].radius, std::hypot(0.25, 0.125));
  EXPECT_EQ(inst.goalTolerance, 0.2);
  EXPECT_GT(inst.robots[0].line, 0);
  const Instance sphere = loadInstance((kDbcbs / "swap1_unicycle_sphere.yaml").string());
  EXPECT_EQ(sphere.robots[0].radius, 0.4);
}

TEST(Instance, OptionalKeys) {
  const std::string text = R"(name: three-d demo
environment:
  min: [0, 0, 0]
  max: [4, 4, 3]
  obstacles:
    - {type: box, center: [1, 1, 1], size: [0.5, 0.5, 2]}
    - {type: sphere, center: [3, 3, 1.5], size: [0.4]}
goal_tolerance: 0.05
robots:
  - type: quadrotor
    start: [2, 0.5, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0]
    goal: [2, 3.5, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0]
    radius: 0.15
)";
  const Instance inst = parseInstance(text, "demo.yaml");
  EXPECT_EQ(inst.name, "three-d demo");
  EXPECT_EQ(inst.env.dim, 3);
  EXPECT_EQ(inst.goalTolerance, 0.05);
  EXPECT_EQ(inst.robots[0].radius, 0.15);
  ASSERT_EQ(inst.env.obstacles.size(), 2u);
  EXPECT_EQ(inst.env.obstacles[0].half, Eigen::Vector3d(0.25, 0.25, 1));
  EXPECT_EQ(inst.env.obstacles[0].line, 6);
  EXPECT_EQ(inst.env.obstacles[1].radius, 0.4);
  EXPECT_EQ(inst.robots[0].line, 10);
}

void expectSameInstance(const Instance &a, const Instance &b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.goalTolerance, b.goalTolerance);
  EXPECT_EQ(a.env.dim, b.env.dim);
  EXPECT_EQ(a.env.min, b.env.min);
  EXPECT_EQ(a.env.max, b.env.max);
  ASSERT_EQ(a.env.obstacles.size(), b.env.obstacles.size());
  for (size_t i = 0; i < a.env.obstacles.size(); ++i) {
    const auto &p = a.env.obstacles[i], &q = b.env.obstacles[i];
    EXPECT_EQ(p.type, q.type);
    EXPECT_EQ(p.center, q.center);
    EXPECT_EQ(p.half, q.half);
    EXPECT_EQ(p.radius, q.radius);
  }
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (size_t i = 0; i < a.robots.size(); ++i) {
    const auto &p = a.robots[i], &q = b.robots[i];
    EXPECT_EQ(p.type, q.type);
    EXPECT_EQ(p.model, q.model);
    EXPECT_EQ(p.start, q.start);
    EXPECT_EQ(p.goal, q.goal);
    EXPECT_EQ(p.radius, q.radius);
  }
}

TEST(Instance, RoundTripsThroughYaml) {
  for (const auto &name : instanceFiles()) {
    if (kInvalid.count(name))
      continue;
    SCOPED_TRACE(name);
    const Instance a = loadInstance((kDbcbs / (name + ".yaml")).string());
    const Instance b = parseInstance(instanceToYaml(a), "roundtrip.yaml");
    expectSameInstance(a, b);
  }
}

TEST(Instance, RoundTripsNamesAndOverrides) {
  Instance a = loadInstance((kDbcbs / "swap2_double_integrator.yaml").string());
  a.name = "odd: name # with \"quotes\", a \\ and\na newline";
  a.goalTolerance = 0.1 + 0.2;
  a.robots[1].radius = 1.0 / 3.0 * 0.3;
  const Instance b = parseInstance(instanceToYaml(a), "roundtrip.yaml");
  expectSameInstance(a, b);
}

TEST(Solution, RoundTripsBitForBit) {
  Solution s;
  s.planner = "k-arc: test";
  s.solved = true;
  const std::vector<double> odd = {0.1,
                                   1.0 / 3.0,
                                   -0.0,
                                   5e-324,
                                   std::numeric_limits<double>::min(),
                                   1e6, // the ends of the numeric range (docs/formats.md)
                                   -999999.99999999988,
                                   123456.789123456789,
                                   2.5e-17};
  for (int r = 0; r < 3; ++r) {
    Trajectory t;
    const int n = r == 2 ? 0 : 5;
    for (int k = 0; k <= n; ++k) {
      Vec x(3);
      for (int i = 0; i < 3; ++i)
        x[i] = odd[static_cast<size_t>(k + i + r) % odd.size()];
      t.states.push_back(x);
      if (k < n) {
        t.actions.push_back(x.head(2) * 0.7);
        t.durations.push_back(odd[static_cast<size_t>(k) % 2] / 7);
      }
    }
    s.result.push_back(t);
  }
  s.updateCost();
  const Solution b = parseSolution(solutionToYaml(s), "roundtrip.yaml");
  EXPECT_EQ(b.planner, s.planner);
  EXPECT_EQ(b.solved, s.solved);
  ASSERT_EQ(b.result.size(), s.result.size());
  // Bit for bit; memcmp must not see the null data() of an empty vector.
  auto sameBits = [](const double *p, const double *q, size_t n) {
    return n == 0 || std::memcmp(p, q, sizeof(double) * n) == 0;
  };
  auto same = [&](const Vec &p, const Vec &q) {
    return p.size() == q.size() && sameBits(p.data(), q.data(), static_cast<size_t>(p.size()));
  };
  for (size_t r = 0; r < s.result.size(); ++r) {
    const auto &p = s.result[r], &q = b.result[r];
    ASSERT_EQ(p.states.size(), q.states.size());
    ASSERT_EQ(p.actions.size(), q.actions.size());
    ASSERT_EQ(p.durations.size(), q.durations.size());
    for (size_t k = 0; k < p.states.size(); ++k)
      EXPECT_TRUE(same(p.states[k], q.states[k])) << r << " " << k;
    for (size_t k = 0; k < p.actions.size(); ++k)
      EXPECT_TRUE(same(p.actions[k], q.actions[k])) << r << " " << k;
    EXPECT_TRUE(sameBits(p.durations.data(), q.durations.data(), p.durations.size())) << r;
  }
  EXPECT_EQ(b.cost, s.cost);
  EXPECT_EQ(b.makespan, s.makespan);
}

TEST(Solution, DurationsDefaultToTheDbcbsStep) {
  const std::string text = R"(result:
  - states: [[1, 1, 0], [1.05, 1, 0], [1.1, 1, 0]]
    actions: [[0.5, 0], [0.5, 0]]
)";
  const Solution s = parseSolution(text, "dbcbs.yaml");
  ASSERT_EQ(s.result.size(), 1u);
  EXPECT_EQ(s.result[0].durations, std::vector<double>(2, kMaxStepDuration));
  EXPECT_FALSE(s.solved);
  EXPECT_NEAR(s.cost, 0.2, 1e-15);
}

TEST(Solution, SaveWritesTheWholeFile) {
  const fs::path dir = fs::temp_directory_path() / ("karc_io_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  Solution s;
  s.planner = "test";
  Trajectory t;
  t.states = {Vec::Zero(3)};
  s.result = {t};
  saveSolution(s, (dir / "out.yaml").string());
  std::ifstream in(dir / "out.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), solutionToYaml(s));
  // Nothing but the file itself is left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

} // namespace
} // namespace karc
