# The paper's comparison (its Table I and scaling figure) on one machine: K-ARC, K-CBS
# and CB-MPC on the open cross and the cluttered cross (both unicycles) and the quadrotor
# cross, 10 trials of at most 120 s, each planner up to the robot count where it fails
# (give_up: a planner that solves none of a size's first 3 seeds is not run further on
# that scenario and model). 1 h 30 min on 2 cores (docs/results.md); resumable:
#   build/karc bench bench/compare.yaml -o out/compare --jobs 2
#   build/karc report out/compare/results.db -o out/compare/report.html
name: compare
description: K-ARC, K-CBS and CB-MPC on the paper's scenarios (open and cluttered cross, both unicycles; quadrotor cross), 10 trials, 120 s, each planner given up where it solves none of the first 3 seeds
time_limit: 120
memory_limit: 8192
threads: 1
give_up: 3
seeds: 10
cases:
  - scenario: open-cross
    robots: [2, 4, 8, 16, 32]
    models: [unicycle1, unicycle2]
  - scenario: cluttered-cross
    robots: [2, 4, 8, 16]
    models: [unicycle1, unicycle2]
  - scenario: quadrotor-cross
    robots: [2, 4, 8, 16, 32]
planners:
  - planner: karc
  - planner: kcbs
  - planner: cbmpc
