# Issue 16 item 1: two unicycles 19,998 m apart, at the edge of the numeric range.
environment:
  min: [-10000, -10]
  max: [10000, 10]
robots:
  - type: unicycle1
    start: [-9999, 0, 0]
    goal: [9999, 0, 0]
  - type: unicycle1
    start: [9999, 1, 3.14159]
    goal: [-9999, 1, 3.14159]
