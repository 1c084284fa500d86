# The K-ARC paper's two design choices (its Sec. V, "Design choices"; docs/karc.md,
# "Coordinated guides", "Segments by time") against K-ARC's defaults: guide paths planned
# alone or made kinematically conflict-free first (--guides), segments of equal length or
# of equal duration (--segment-by), alone and together, on the paper's scenarios and the
# db-CBS instances of 8 robots (guides of different lengths). 3 trials, 120 s, one thread a
# trial: about 30 minutes on 2 cores (docs/results.md, "The paper's design choices").
#   build/karc bench bench/design-choices.yaml -o out/design --jobs 2
name: design-choices
description: K-ARC with independent or coordinated guides, segments by count or by time; 3 trials, 120 s
time_limit: 120
memory_limit: 8192
threads: 1
seeds: 3
cases:
  - scenario: open-cross
    robots: [8, 16, 32]
    models: [unicycle1, unicycle2]
  - scenario: cluttered-cross
    robots: [8, 16]
    models: [unicycle1, unicycle2]
  - scenario: quadrotor-cross
    robots: [16]
  - instances: ../data/instances/dbcbs/gen_p10_n8_0_unicycle_sphere.yaml
  - instances: ../data/instances/dbcbs/gen_p10_n8_1_unicycle_sphere.yaml
  - instances: ../data/instances/dbcbs/gen_p10_n8_2_unicycle_sphere.yaml
  - instances: ../data/instances/dbcbs/gen_p10_n8_3_unicycle_sphere.yaml
  - instances: ../data/instances/dbcbs/gen_p10_n8_4_unicycle_sphere.yaml
planners:
  - planner: karc
  - planner: karc
    label: karc-coordinated
    options: {guides: coordinated}
  - planner: karc
    label: karc-by-time
    options: {segment-by: time}
  - planner: karc
    label: karc-coordinated-by-time
    options: {guides: coordinated, segment-by: time}
