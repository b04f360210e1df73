# expect: TODO
goal:
  position: [5, 5, 0]
robots:
  - pose: [0, 0, 0]
