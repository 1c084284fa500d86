# Issue 13's tight spaces for K-ARC (docs/scenarios.md): the pocket (one 1 m corridor with
# side pockets) and the maze of 1 m corridors, ten robots each, both unicycles, each row
# with its free flow. 3 trials, 120 s, both cores per trial: up to 25 minutes on 2 cores.
#   build/karc bench bench/tight.yaml -o out/tight --jobs 1
name: tight
description: K-ARC in tight spaces (pocket 10, maze 10, both unicycles); 3 trials, 120 s, 2 threads a trial
time_limit: 120
memory_limit: 8192
threads: 2
seeds: 3
cases:
  - scenario: pocket
    robots: [10]
    models: [unicycle1, unicycle2]
  - scenario: maze
    robots: [10]
    models: [unicycle1, unicycle2]
planners:
  - planner: karc
