# db-CBS's protocol on its own instances (docs/bench.md): every instance of
# data/instances/dbcbs/ (those karc cannot load are listed as skipped), 10 trials, 5 min
# each. The report's planner table gives the success rate p, the median time to the first
# solution and the median cost (karc's planners stop at their first solution, so first
# and final cost are the same).
name: dbcbs
description: db-CBS instances, 10 trials, 300 s
time_limit: 300
memory_limit: 8192
seeds: 10
cases:
  - instances: ../data/instances/dbcbs/
planners:
  - planner: karc
  - planner: kcbs
  - planner: kcbs
    label: kcbs-rrt
    options: {kcbs-low-level: rrt}
  - planner: cbmpc
