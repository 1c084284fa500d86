# K-ARC on the large teams (docs/results.md, "K-ARC at scale"): open cross 32 and 64,
# cluttered cross 16, quadrotor cross 32, each row with its free flow (every robot planned
# alone with the same options). 3 trials, 120 s, both cores per trial: about 20 minutes on 2 cores.
#   build/karc bench bench/scale.yaml -o out/scale --jobs 1
name: scale
description: K-ARC at scale (open cross 32/64, cluttered cross 16, quadrotor cross 32; 3 trials, 120 s)
time_limit: 120
memory_limit: 8192
threads: 2
seeds: 3
cases:
  - scenario: open-cross
    robots: [32]
    models: [unicycle1, unicycle2]
  - scenario: cluttered-cross
    robots: [16]
    models: [unicycle1, unicycle2]
  - scenario: open-cross
    robots: [64]
    models: [unicycle1]
  - scenario: quadrotor-cross
    robots: [32]
planners:
  - planner: karc
