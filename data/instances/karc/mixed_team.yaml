# A mixed team (issue 14): a car with a trailer, dynobench's box unicycles (first and
# second order) and a double integrator, around one box.
environment:
  min: [0, 0]
  max: [6, 6]
  obstacles:
    - {type: box, center: [3, 3], size: [0.6, 0.6]}
robots:
  - type: car_first_order_with_1_trailers_0
    start: [1.2, 1, 0, 0]
    goal: [5, 1.5, 0, 0]
  - type: unicycle_first_order_0
    start: [5, 5, 3.14159]
    goal: [1, 5, 3.14159]
  - type: double_integrator_0
    start: [1, 5, 0, 0]
    goal: [5, 3, 0, 0]
  - type: unicycle_second_order_0
    start: [3, 1.2, 1.5708, 0, 0]
    goal: [3, 5, 1.5708, 0, 0]
