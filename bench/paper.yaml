# The paper's protocol (docs/bench.md): open cross 2-32 and cluttered cross 2-16 with both
# unicycle models, quadrotor cross 2-32, quadrotor inlet; K-ARC, K-CBS (SIPP and RRT low levels), CB-MPC and the naive planners;
# 20 trials of at most 600 s each. Days of CPU: spread it over a cluster with
# bench/slurm.sh, or run parts of it with --shard I/N.
name: paper
description: the paper's experiments (scenarios x robot counts x models x planners, 20 trials, 600 s)
time_limit: 600
memory_limit: 8192
seeds: 20
cases:
  - scenario: open-cross
    robots: [2, 4, 8, 16, 32]
    models: [unicycle1, unicycle2]
  - scenario: cluttered-cross
    robots: [2, 4, 8, 16]
    models: [unicycle1, unicycle2]
  - scenario: quadrotor-cross
    robots: [2, 4, 8, 16, 32]
  - scenario: quadrotor-inlet
    robots: 2
planners:
  - planner: karc
  - planner: kcbs
  - planner: kcbs
    label: kcbs-rrt
    options: {kcbs-low-level: rrt}
  - planner: cbmpc
  - planner: prioritized-opt
  - planner: decoupled-rrt
  - planner: composite-rrt
