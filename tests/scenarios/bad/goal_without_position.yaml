# expect: TODO
goal:
  tolerance: 0.2
robots:
  - pose: [0, 0, 0]
