# The paper gave each trial 600 s where another planner still succeeds: K-CBS (SIPP low
# level) at the first size of each scenario where bench/compare.yaml's 120 s solved none
# of the first 3 seeds (docs/results.md). 3 trials of 600 s; a size is given up after its
# first seed fails (give_up: 1). 25 to 60 minutes on 2 cores:
#   build/karc bench bench/compare-long-kcbs.yaml -o out/compare-long-kcbs --jobs 2
name: compare-long-kcbs
description: K-CBS at 600 s at the first size of each scenario it did not solve in 120 s (bench/compare.yaml), 3 trials, given up after a failed first seed
time_limit: 600
memory_limit: 8192
threads: 1
give_up: 1
seeds: 3
cases:
  - scenario: open-cross
    robots: [8]
    models: [unicycle2]
  - scenario: open-cross
    robots: [16]
    models: [unicycle1]
  - scenario: cluttered-cross
    robots: [16]
    models: [unicycle1]
  - scenario: cluttered-cross
    robots: [8]
    models: [unicycle2]
  - scenario: quadrotor-cross
    robots: [32]
planners:
  - planner: kcbs
