# Issue 16 item 2: decoupled-rrt and composite-rrt crashed in sampleTo on this workspace.
environment:
  min: [0, 0]
  max: [1e200, 1e200]
robots:
  - type: unicycle1
    start: [1, 5, 0]
    goal: [8, 5, 0]
  - type: unicycle1
    start: [8, 5, 3.14]
    goal: [1, 5, 3.14]
