# Issue 16 item 2 (with line.yaml): the checker read past a buffer on this state.
result:
  - states:
      - [1, 5, 0]
      - [1e308, -1e308, 0]
    actions:
      - [0.5, 0]
    durations: [0.1]
