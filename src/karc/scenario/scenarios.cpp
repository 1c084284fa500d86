// Scenario generator: exact geometry of the paper's four benchmark scenarios and of the
// tight-space `pocket` and `maze` scenarios (docs/scenarios.md).
#include "karc/scenario/scenarios.hpp"

#include "karc/io/error.hpp"

#include <algorithm>
#include <array>
#include <numbers>
#include <random>

namespace karc {
namespace {

constexpr double kPi = std::numbers::pi;

std::string joined(const std::vector<std::string> &v) {
  std::string s;
  for (const auto &x : v)
    s += (s.empty() ? "" : ", ") + x;
  return s;
}

/// The instance name's model part: none for unicycle1 (the scenarios' default), else "_" and
/// the name. Appended rather than `"_" + name`, which GCC 12's -Wrestrict misreads (its bug 105329).
std::string modelSuffix(const Model &m) {
  if (m.name() == "unicycle1")
    return {};
  std::string s(1, '_');
  return s.append(m.name());
}

/// The canonical model for `requested` ("" = the first allowed one), if the scenario supports it.
ModelPtr resolveModel(const std::string &scenario, const std::string &requested,
                      const std::vector<std::string> &allowed) {
  ModelPtr m = makeModel(requested.empty() ? allowed.front() : requested);
  if (!m || std::find(allowed.begin(), allowed.end(), m->name()) == allowed.end())
    inputError("scenario " + scenario, 0, "model",
               "unsupported model '" + requested + "' (supported: " + joined(allowed) + ")");
  return m;
}

void addRobot(Instance &inst, const ModelPtr &m, const Eigen::Vector3d &from, const Eigen::Vector3d &to, double yaw) {
  RobotSpec r;
  r.type = m->name();
  r.model = m;
  r.start = m->restState(from, yaw);
  r.goal = m->restState(to, yaw);
  r.radius = m->radius();
  r.footprint = m->footprint();
  inst.robots.push_back(std::move(r));
}

struct CrossLayout {
  int horizontal, vertical; ///< lane counts
  double side;              ///< workspace side S
  /// Coordinate of lane i of n lanes, 1 m apart and centred on S/2.
  double lane(int i, int n) const { return side / 2 + (i - (n - 1) / 2.0); }
};

CrossLayout crossLayout(int n) {
  const int h = (n + 3) / 4, v = n / 4;
  return {h, v, static_cast<double>(std::max(6, h + 4))};
}

/// The swapping pairs of every lane at height z (ignored by planar models). Planar robots
/// face along their lane; aerial ones start and end at zero attitude (yaw included), as the
/// foundation spec asks: a quadrotor flies its lane whatever its yaw.
void addCrossRobots(Instance &inst, const ModelPtr &m, const CrossLayout &c, double z) {
  const double lo = 1.0, hi = c.side - 1.0;
  auto yaw = [&](double heading) { return m->workspaceDim() == 3 ? 0.0 : heading; };
  for (int i = 0; i < c.horizontal; ++i) {
    const double y = c.lane(i, c.horizontal);
    addRobot(inst, m, {lo, y, z}, {hi, y, z}, yaw(0.0));
    addRobot(inst, m, {hi, y, z}, {lo, y, z}, yaw(kPi));
  }
  for (int i = 0; i < c.vertical; ++i) {
    const double x = c.lane(i, c.vertical);
    addRobot(inst, m, {x, lo, z}, {x, hi, z}, yaw(kPi / 2));
    addRobot(inst, m, {x, hi, z}, {x, lo, z}, yaw(-kPi / 2));
  }
}

/// A box as the problem files give it, so that a written and re-read instance is identical.
Obstacle box(const Eigen::Vector3d &center, const Eigen::Vector3d &size) {
  Obstacle o;
  o.type = Obstacle::Type::Box;
  o.center = center;
  o.half = size / 2;
  return o;
}

void requireEvenTeam(const std::string &scenario, int n, int most = kMaxScenarioRobots) {
  if (n < 2 || n % 2 != 0 || n > most)
    inputError("scenario " + scenario, 0, "robots",
               "needs an even number of robots from 2 to " + std::to_string(most) + ", got " + std::to_string(n));
}

Instance crossScenario(const std::string &scenario, int n, const std::string &model, bool cluttered) {
  requireEvenTeam(scenario, n);
  const ModelPtr m = resolveModel(scenario, model, {"unicycle1", "unicycle2"});
  const CrossLayout c = crossLayout(n);
  Instance inst;
  inst.source = "scenario " + scenario;
  inst.name = std::string(cluttered ? "cluttered" : "open") + "_cross_" + std::to_string(n) + modelSuffix(*m);
  inst.env.dim = 2;
  inst.env.max = {c.side, c.side, 0.0};
  addCrossRobots(inst, m, c, 0.0);
  if (cluttered) {
    // Box centres midway between neighbouring lanes and half a lane outside the
    // outermost ones. Without vertical lanes (N = 2) the columns flank the centre line.
    const int rows = c.horizontal, cols = std::max(c.vertical, 1);
    for (int a = 0; a <= cols; ++a)
      for (int b = 0; b <= rows; ++b)
        inst.env.obstacles.push_back(
            box({c.side / 2 + a - cols / 2.0, c.side / 2 + b - rows / 2.0, 0.0}, {0.3, 0.3, 0.0}));
  }
  validateInstance(inst);
  return inst;
}

Instance quadrotorCross(int n, const std::string &model) {
  const std::string scenario = "quadrotor-cross";
  requireEvenTeam(scenario, n);
  const ModelPtr m = resolveModel(scenario, model, {"quadrotor"});
  const CrossLayout c = crossLayout(n);
  Instance inst;
  inst.source = "scenario " + scenario;
  inst.name = "quadrotor_cross_" + std::to_string(n);
  inst.env.dim = 3;
  inst.env.max = {c.side, c.side, 3.0};
  inst.goalTolerance = 0.5;
  addCrossRobots(inst, m, c, 1.5);
  validateInstance(inst);
  return inst;
}

Instance quadrotorInlet(int n, const std::string &model) {
  const std::string scenario = "quadrotor-inlet";
  if (n != 2)
    inputError("scenario " + scenario, 0, "robots", "is defined for 2 robots only, got " + std::to_string(n));
  const ModelPtr m = resolveModel(scenario, model, {"quadrotor"});
  Instance inst;
  inst.source = "scenario " + scenario;
  inst.name = "quadrotor_inlet_2";
  inst.env.dim = 3;
  inst.env.max = {6.0, 2.5, 2.0};
  inst.goalTolerance = 0.5;
  // Free space: the corridor x in [0, 6], y, z in [0.65, 1.35] and the inlet pocket
  // x in [2.6, 3.4], y in [1.35, 2.15] at the same height. Six boxes fill the rest.
  auto &obs = inst.env.obstacles;
  obs.push_back(box({3, 1.25, 0.325}, {6, 2.5, 0.65}));  // floor
  obs.push_back(box({3, 1.25, 1.675}, {6, 2.5, 0.65}));  // ceiling
  obs.push_back(box({3, 0.325, 1}, {6, 0.65, 0.7}));     // closed side wall
  obs.push_back(box({1.3, 1.925, 1}, {2.6, 1.15, 0.7})); // wall before the inlet
  obs.push_back(box({4.7, 1.925, 1}, {2.6, 1.15, 0.7})); // wall after the inlet
  obs.push_back(box({3, 2.325, 1}, {0.8, 0.35, 0.7}));   // back of the inlet
  addRobot(inst, m, {0.5, 1, 1}, {5.5, 1, 1}, 0.0);
  addRobot(inst, m, {5.5, 1, 1}, {0.5, 1, 1}, 0.0); // zero attitude, like the cross
  validateInstance(inst);
  return inst;
}

/// A 1 m corridor with 1 m square side pockets (docs/scenarios.md): N/2 robots queued at
/// each end swap ends. Two robots cannot pass in the corridor, so one of every meeting
/// pair must back or turn into a pocket.
Instance pocketScenario(int n, const std::string &model) {
  const std::string scenario = "pocket";
  requireEvenTeam(scenario, n, kMaxPocketRobots);
  const ModelPtr m = resolveModel(scenario, model, {"unicycle1", "unicycle2"});
  const int k = n / 2, pockets = k;
  const double length = 2 * k + pockets;
  Instance inst;
  inst.source = "scenario " + scenario;
  inst.name = "pocket_" + std::to_string(n) + modelSuffix(*m);
  inst.env.dim = 2;
  inst.env.max = {length, 3.0, 0.0};
  // Walls above (y in [2, 3]) and below (y in [0, 1]) the corridor, except at the pockets:
  // pocket j spans x in [k + j, k + j + 1], above for even j, below for odd j.
  for (const bool above : {true, false}) {
    const double y = above ? 2.5 : 0.5;
    double from = 0.0;
    for (int j = 0; j < pockets; ++j) {
      if ((j % 2 == 0) != above)
        continue;
      const double x0 = k + j;
      if (x0 > from)
        inst.env.obstacles.push_back(box({(from + x0) / 2, y, 0.0}, {x0 - from, 1.0, 0.0}));
      from = x0 + 1.0;
    }
    inst.env.obstacles.push_back(box({(from + length) / 2, y, 0.0}, {length - from, 1.0, 0.0}));
  }
  for (int i = 0; i < k; ++i) {
    addRobot(inst, m, {0.5 + i, 1.5, 0.0}, {0.5 + i + k + pockets, 1.5, 0.0}, 0.0);
    addRobot(inst, m, {0.5 + i + k + pockets, 1.5, 0.0}, {0.5 + i, 1.5, 0.0}, kPi);
  }
  validateInstance(inst);
  return inst;
}

/// A maze of 1 m corridors (docs/scenarios.md): R rows of 2R cells, R = max(3, N/2). Between
/// the first and last columns, bays where the robots start and end, a fixed maze is dug by a
/// depth-first search with a few extra openings, so that it has loops and dead ends. N/2
/// robots start in the left bays and N/2 in the right ones, and each crosses to a bay on the
/// far side: the teams meet head-on in corridors too narrow to pass in, and one of each
/// meeting pair must back into a side corridor or go round a loop.
Instance mazeScenario(int n, const std::string &model) {
  const std::string scenario = "maze";
  requireEvenTeam(scenario, n, kMaxMazeRobots);
  const ModelPtr m = resolveModel(scenario, model, {"unicycle1", "unicycle2"});
  const int k = n / 2, rows = std::max(3, k), cols = 2 * rows;
  // Squares of 1 m: cell (r, c) is square (2r + 1, 2c + 1); the squares between two cells
  // are their wall, the others pillars or the border. Solid until dug.
  const int h = 2 * rows + 1, w = 2 * cols + 1;
  std::vector<std::vector<char>> solid(static_cast<size_t>(h), std::vector<char>(static_cast<size_t>(w), 1));
  auto at = [&](int y, int x) -> char & { return solid[static_cast<size_t>(y)][static_cast<size_t>(x)]; };
  auto inner = [&](int r, int c) { return r >= 0 && r < rows && c >= 1 && c < cols - 1; };
  // mt19937's sequence is fixed by the standard (its distributions are not): the same maze everywhere.
  std::mt19937 gen(20261224U + static_cast<unsigned>(rows));
  constexpr std::array<int, 4> dr = {0, 1, 0, -1}, dc = {1, 0, -1, 0};
  std::vector<std::pair<int, int>> stack{{0, 1}};
  at(1, 3) = 0;
  while (!stack.empty()) {
    const auto [r, c] = stack.back();
    std::vector<size_t> options;
    for (size_t d = 0; d < 4; ++d)
      if (inner(r + dr[d], c + dc[d]) && at(2 * (r + dr[d]) + 1, 2 * (c + dc[d]) + 1))
        options.push_back(d);
    if (options.empty()) {
      stack.pop_back();
      continue;
    }
    const size_t d = options[gen() % options.size()];
    at(2 * r + 1 + dr[d], 2 * c + 1 + dc[d]) = 0;
    at(2 * (r + dr[d]) + 1, 2 * (c + dc[d]) + 1) = 0;
    stack.emplace_back(r + dr[d], c + dc[d]);
  }
  // Open one in six of the remaining walls between inner cells that are no dead end: loops,
  // and every dead end the search dug stays.
  auto ways = [&](int y, int x) { return !at(y, x + 1) + !at(y, x - 1) + !at(y + 1, x) + !at(y - 1, x); };
  for (int y = 1; y < h - 1; ++y)
    for (int x = 3; x < w - 3; ++x) {
      if ((x + y) % 2 == 0 || !at(y, x))
        continue;
      const int ax = x % 2 == 0 ? x - 1 : x, ay = x % 2 == 0 ? y : y - 1; // the cells it parts
      const int bx = x % 2 == 0 ? x + 1 : x, by = x % 2 == 0 ? y : y + 1;
      if (ways(ay, ax) > 1 && ways(by, bx) > 1 && gen() % 6 == 0)
        at(y, x) = 0;
    }
  // The bays: each opens only into the maze beside it.
  for (int r = 0; r < rows; ++r)
    for (const int x : {1, 2, w - 3, w - 2})
      at(2 * r + 1, x) = 0;
  Instance inst;
  inst.source = "scenario " + scenario;
  inst.name = "maze_" + std::to_string(n) + modelSuffix(*m);
  inst.env.dim = 2;
  inst.env.max = {static_cast<double>(w), static_cast<double>(h), 0.0};
  // One box per run of solid squares in a row of squares.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w;) {
      if (!at(y, x)) {
        ++x;
        continue;
      }
      const int from = x;
      while (x < w && at(y, x))
        ++x;
      inst.env.obstacles.push_back(box({(from + x) / 2.0, y + 0.5, 0.0}, {static_cast<double>(x - from), 1.0, 0.0}));
    }
  auto centre = [](int r, int c) { return Eigen::Vector3d(2 * c + 1.5, 2 * r + 1.5, 0.0); };
  for (int i = 0; i < k; ++i) {
    addRobot(inst, m, centre(i, 0), centre(rows - 1 - i, cols - 1), 0.0);
    addRobot(inst, m, centre(i, cols - 1), centre(rows - 1 - i, 0), kPi);
  }
  validateInstance(inst);
  return inst;
}

} // namespace

std::vector<std::string> scenarioNames() {
  return {"open-cross", "cluttered-cross", "quadrotor-cross", "quadrotor-inlet", "pocket", "maze"};
}

Instance makeScenario(const std::string &name, int robots, const std::string &model) {
  if (name == "open-cross" || name == "cluttered-cross")
    return crossScenario(name, robots, model, name == "cluttered-cross");
  if (name == "quadrotor-cross")
    return quadrotorCross(robots, model);
  if (name == "quadrotor-inlet")
    return quadrotorInlet(robots, model);
  if (name == "pocket")
    return pocketScenario(robots, model);
  if (name == "maze")
    return mazeScenario(robots, model);
  inputError("scenario", 0, "name", "unknown scenario '" + name + "' (known: " + joined(scenarioNames()) + ")");
}

} // namespace karc
