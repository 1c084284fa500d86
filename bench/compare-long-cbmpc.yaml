# The paper gave each trial 600 s where another planner still succeeds: CB-MPC at the
# first size of each scenario where bench/compare.yaml's 120 s solved none of the first 3
# seeds (docs/results.md). One trial of 600 s each: CB-MPC's answers there did not depend
# on the seed (one cost over 10 seeds in every row it solved). At most 25 minutes on 2 cores:
#   build/karc bench bench/compare-long-cbmpc.yaml -o out/compare-long-cbmpc --jobs 2
name: compare-long-cbmpc
description: CB-MPC at 600 s at the first size of each scenario it did not solve in 120 s (bench/compare.yaml), seed 1 (its answers do not depend on the seed there)
time_limit: 600
memory_limit: 8192
threads: 1
seeds: 1
cases:
  - scenario: open-cross
    robots: [32]
    models: [unicycle1]
  - scenario: open-cross
    robots: [16]
    models: [unicycle2]
  - scenario: cluttered-cross
    robots: [8]
    models: [unicycle1, unicycle2]
  - scenario: quadrotor-cross
    robots: [32]
planners:
  - planner: cbmpc
