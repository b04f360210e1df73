# expect: 2:37: goal.tolerance: 0 must be > 0
goal: {position: [5, 5], tolerance: 0}
robots:
  - pose: [0, 0, 0]
