# Issue 13's targets for K-ARC (docs/results.md, "Safety passes from the warm start"):
# open cross 32 and cluttered cross 16 (both unicycles) and the quadrotor cross 32, each
# row with its free flow (every robot planned alone with the same options). 10 trials,
# 120 s, both cores per trial (the default threads): about 55 minutes on 2 cores.
#   build/karc bench bench/targets.yaml -o out/targets --jobs 1
name: targets
description: K-ARC on issue 13's target cases (open cross 32, cluttered cross 16, both unicycles; quadrotor cross 32); 10 trials, 120 s, 2 threads a trial
time_limit: 120
memory_limit: 8192
threads: 2
seeds: 10
cases:
  - scenario: open-cross
    robots: [32]
    models: [unicycle1, unicycle2]
  - scenario: cluttered-cross
    robots: [16]
    models: [unicycle1, unicycle2]
  - scenario: quadrotor-cross
    robots: [32]
planners:
  - planner: karc
