# expect: 3:13: goal.position: expected a point [x, y]
goal:
  position: [5, 5, 0]
robots:
  - pose: [0, 0, 0]
