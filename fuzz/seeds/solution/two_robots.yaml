planner: "karc"
solved: true
cost: 0.3
makespan: 0.2
result:
  - states:
      - [1, 5, 0]
      - [1.05, 5, 0]
      - [1.1, 5, 0]
    actions:
      - [0.5, 0]
      - [0.5, 0]
    durations: [0.1, 0.1]
  - states:
      - [8, 5, 3.14159]
      - [7.95, 5, 3.14159]
    actions:
      - [0.5, 0]
    durations: [0.1]
