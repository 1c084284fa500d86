# The 32-quadrotor cross with K-ARC's defaults and with coordinated guides cut by time
# (docs/results.md, "The paper's design choices"). 3 trials, 120 s, one thread a trial:
# about 5 minutes on 2 cores.
#   build/karc bench bench/design-choices-qc32.yaml -o out/design-qc32 --jobs 2
name: design-choices-qc32
description: K-ARC on the 32-quadrotor cross, defaults against coordinated guides by time; 3 trials, 120 s
time_limit: 120
memory_limit: 8192
threads: 1
seeds: 3
cases:
  - scenario: quadrotor-cross
    robots: [32]
planners:
  - planner: karc
  - planner: karc
    label: karc-coordinated-by-time
    options: {guides: coordinated, segment-by: time}
