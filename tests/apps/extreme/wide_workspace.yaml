# Issue 16 items 2 and 3: the largest workspace karc accepts, two robots swapping.
environment:
  min: [-10000, -10000]
  max: [10000, 10000]
  obstacles:
    - {type: box, center: [0, 0], size: [0.5, 0.5]}
robots:
  - type: unicycle1
    start: [-2, 0, 0]
    goal: [2, 0, 0]
  - type: unicycle1
    start: [2, 0.1, 3.14159]
    goal: [-2, 0.1, 3.14159]
