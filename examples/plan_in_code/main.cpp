// Plans a problem built in code: two unicycles swapping ends of a 4 m square with a box in
// the middle, with K-ARC; prints its progress, the checker's verdict, the cost and the makespan.
#include <karc/karc.hpp>

#include <cstdio>

int main() {
  karc::Instance inst;
  inst.name = "swap";
  inst.env.dim = 2;
  inst.env.min = {0, 0, 0};
  inst.env.max = {4, 4, 0};
  karc::Obstacle box;
  box.center = {2, 2, 0};
  box.half = {0.3, 0.3, 0};
  inst.env.obstacles.push_back(box);
  const Eigen::Vector3d ends[2][2] = {{{0.5, 2.2, 0}, {3.5, 1.8, 0}}, {{3.5, 2.2, 0}, {0.5, 1.8, 0}}};
  for (const auto &[from, to] : ends) {
    karc::RobotSpec robot;
    robot.type = "unicycle1";
    robot.model = karc::makeModel(robot.type);
    robot.radius = robot.model->radius();
    const double yaw = to.x() > from.x() ? 0.0 : 3.14159265358979;
    robot.start = robot.model->restState(from, yaw);
    robot.goal = robot.model->restState(to, yaw);
    inst.robots.push_back(robot);
  }
  try {
    karc::validateInstance(inst);
    karc::PlanOptions options;
    options.timeLimit = 30;
    options.seed = 1;
    options.progress = [](const karc::PlanProgress &p) { std::printf("%6.2f s  %s\n", p.elapsed, p.message.c_str()); };
    const karc::PlanResult result = karc::makePlanner("karc")->solve(inst, options);
    const karc::CheckReport report = karc::checkSolution(inst, result.solution);
    std::printf("solved %s, valid %s, cost %.2f, makespan %.2f\n", result.solution.solved ? "yes" : "no",
                report.valid() ? "yes" : "no", result.solution.cost, result.solution.makespan);
    return result.solution.solved && report.valid() ? 0 : 1;
  } catch (const karc::InputError &e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
