# Issue 16 item 1: a goal 1e5 m away ran for ever in the KKT analysis; outside the range.
environment:
  min: [0, 0]
  max: [100002, 10]
robots:
  - type: unicycle1
    start: [1, 5, 0]
    goal: [100001, 5, 0]
