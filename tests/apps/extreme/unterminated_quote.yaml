name: "swap
environment:
  min: [0, 0]
  max: [10, 10]
robots:
  - type: unicycle1
    start: [1, 5, 0]
    goal: [3, 5, 0]
