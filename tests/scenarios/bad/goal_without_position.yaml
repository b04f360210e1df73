# expect: 3:3: goal: needs a position
goal:
  tolerance: 0.2
robots:
  - pose: [0, 0, 0]
