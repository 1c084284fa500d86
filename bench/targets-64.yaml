# Issue 13's 64-robot target for K-ARC: the open cross 64, both unicycles, each row with its
# free flow (every robot planned alone with the same options). 10 trials, 120 s, both
# cores per trial: about 45 minutes on 2 cores (docs/results.md, "Dense traffic").
#   build/karc bench bench/targets-64.yaml -o out/targets-64 --jobs 1
name: targets-64
description: K-ARC on the open cross 64 (both unicycles); 10 trials, 120 s, 2 threads a trial
time_limit: 120
memory_limit: 8192
threads: 2
seeds: 10
cases:
  - scenario: open-cross
    robots: [64]
    models: [unicycle1, unicycle2]
planners:
  - planner: karc
