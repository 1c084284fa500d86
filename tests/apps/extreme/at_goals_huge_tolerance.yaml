# Issue 16 item 6: with a huge goal tolerance the corridor search overflowed ints and
# prioritized-opt failed although both robots start at their goals.
environment:
  min: [0, 0]
  max: [10, 10]
robots:
  - type: unicycle1
    start: [2, 5, 0]
    goal: [2, 5, 0]
  - type: unicycle1
    start: [8, 5, 3.14159]
    goal: [8, 5, 3.14159]
goal_tolerance: 10000
