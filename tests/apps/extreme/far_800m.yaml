# Issue 16 item 1: one unicycle going 800 m; with --segments 1 one optimisation of
# 16,000 steps, whose KKT analysis alone outlasted a 5 s limit.
environment:
  min: [0, 0]
  max: [802, 10]
robots:
  - type: unicycle1
    start: [1, 5, 0]
    goal: [801, 5, 0]
