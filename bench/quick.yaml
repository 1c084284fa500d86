# The paper's comparison in miniature (docs/bench.md): the same scenarios and planners as
# bench/paper.yaml with fewer robot counts, 3 trials and a 10 s limit; at most about 20
# minutes on 2 cores. Run it with
#   build/karc bench bench/quick.yaml -o out/quick && build/karc report out/quick/results.db -o out/quick/report.html
name: quick
description: paper protocol in miniature (open and cluttered cross 2-8 / 2-4, quadrotor cross 2-4, inlet; 3 trials, 10 s)
time_limit: 10
memory_limit: 4096
threads: 1
seeds: 3
cases:
  - scenario: open-cross
    robots: [2, 4, 8]
    models: [unicycle1, unicycle2]
  - scenario: cluttered-cross
    robots: [2, 4]
    models: [unicycle1, unicycle2]
  - scenario: quadrotor-cross
    robots: [2, 4]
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
