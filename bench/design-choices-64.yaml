# The 64-robot open cross with K-ARC's defaults and with coordinated guides cut by time
# (the pairing bench/design-choices.yaml found fastest on the 32-robot cross; docs/results.md,
# "The paper's design choices"). 3 trials, 120 s, one thread a trial: about 15 minutes on
# 2 cores.
#   build/karc bench bench/design-choices-64.yaml -o out/design-64 --jobs 2
name: design-choices-64
description: K-ARC on the 64-robot open cross, defaults against coordinated guides by time; 3 trials, 120 s
time_limit: 120
memory_limit: 8192
threads: 1
seeds: 3
cases:
  - scenario: open-cross
    robots: [64]
    models: [unicycle1, unicycle2]
planners:
  - planner: karc
  - planner: karc
    label: karc-coordinated-by-time
    options: {guides: coordinated, segment-by: time}
