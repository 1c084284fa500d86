# The Slurm test's experiment (tests/cluster/slurm_test.sh): 12 trials of a few tenths
# of a second each.
name: cluster-tiny
time_limit: 30
threads: 1
seeds: 2
cases:
  - scenario: open-cross
    robots: 2
planners:
  - planner: karc
  - planner: decoupled-rrt
