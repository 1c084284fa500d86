# Issue 13's 128-robot target for K-ARC: the open cross 128 (unicycle1), with its free flow
# (every robot planned alone with the same options). 3 trials, 600 s, both cores per trial:
# about 32 minutes on 2 cores (docs/results.md, "Window ends braked, a horizon past the keep-outs").
#   build/karc bench bench/open-cross-128.yaml -o out/open-cross-128 --jobs 1
name: open-cross-128
description: K-ARC on the open cross 128 (unicycle1); 3 trials, 600 s, 2 threads a trial
time_limit: 600
memory_limit: 8192
threads: 2
seeds: 3
cases:
  - scenario: open-cross
    robots: [128]
    models: [unicycle1]
planners:
  - planner: karc
