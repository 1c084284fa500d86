# K-ARC alone on every db-CBS instance of data/instances/dbcbs/ (issue 14: each one valid
# under its real footprints solved within 60 s; issue 13: median cost against free flow),
# one trial of 60 s, one thread a trial, two side by side: about 15 minutes on 2 cores.
#   build/karc bench bench/dbcbs-karc.yaml -o out/dbcbs-karc --jobs 2
name: dbcbs-karc
description: K-ARC on the db-CBS instances, 1 trial, 60 s, each row with its free flow
time_limit: 60
memory_limit: 8192
threads: 1
seeds: 1
cases:
  - instances: ../data/instances/dbcbs/
planners:
  - planner: karc
