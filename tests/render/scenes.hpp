// Scenes shared by the viewer's tests (html_test.cpp, html_browser_test.cpp): solutions
// built by driving dynobench's models, valid and broken.
#pragma once

#include "karc/core/instance.hpp"
#include "karc/core/trajectory.hpp"
#include "karc/io/instance.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace karc::test {

inline std::string readAll(const std::filesystem::path &p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A scene: a problem and an answer driven in it.
struct Lanes {
  Instance inst;
  Solution sol;
};

/// Robot i of l.inst drives from its start with control u for `steps` steps of 0.1 s; its
/// goal is where it ends, and the trajectory is the solution's next one.
inline void drive(Lanes &l, int i, const Vec &u, int steps) {
  RobotSpec &r = l.inst.robots[static_cast<size_t>(i)];
  Trajectory t;
  t.states.push_back(r.start);
  for (int k = 0; k < steps; ++k)
    t.push(*r.model, u, 0.1);
  r.goal = t.states.back();
  l.sol.result.push_back(t);
}

/// The driven trajectories as a solved answer with its cost.
inline void finish(Lanes &l) {
  l.sol.planner = "test";
  l.sol.solved = true;
  l.sol.updateCost();
}

/// Four unicycles on separate lanes driving straight along +x; robot 0 is the slowest,
/// so at t = 0.5 it still covers its start and at t = 3 it has left it.
inline Lanes lanes() {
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
    l.inst.robots.push_back(r);
    drive(l, i, (Vec(2) << 0.2 + 0.1 * i, 0.0).finished(), 40);
  }
  finish(l);
  return l;
}

/// A car with its trailer turning left across the picture and a box unicycle driving along
/// +x (the real footprints of dynobench's models, drawn as boxes).
inline Lanes boxes() {
  Lanes l;
  l.inst = parseInstance("environment:\n  min: [0, 0]\n  max: [5, 5]\n  obstacles: []\nrobots:\n"
                         "  - {type: car_first_order_with_1_trailers_0, start: [1.5, 1, 0, 0], goal: [1.5, 1, 0, 0]}\n"
                         "  - {type: unicycle_first_order_0, start: [1, 3, 0], goal: [1, 3, 0]}\n",
                         "boxes.yaml");
  const Vec controls[2] = {(Vec(2) << 0.4, 0.3).finished(), (Vec(2) << 0.3, 0.0).finished()};
  for (int i = 0; i < 2; ++i)
    drive(l, i, controls[i], 30);
  finish(l);
  return l;
}

/// Lanes with every kind of damage the page must survive.
inline Lanes brokenLanes() {
  Lanes l = lanes();
  l.sol.result[2].states.resize(10); // too few states: the checker reports "length"
  l.sol.result[1].states[5][0] = std::nan("");
  l.sol.result[0].durations[3] = std::nan(""); // later times, the cost and the makespan are NaN too
  l.sol.result.pop_back();
  return l;
}

} // namespace karc::test
